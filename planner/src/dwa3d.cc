#include "dwa3d/local/dwa3d.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "beam_cast.h"
#include "cpu.h"
#include "dwa3d/map/blocked_grid.h"
#include "nearest_occupied.h"

namespace dwa3d {
namespace {

bool Finite(const Twist& v);

bool InputsFinite(const Pose& pose, const Twist& current, const Eigen::Vector3d& subgoal_W) {
  return pose.p_W.allFinite() && std::isfinite(pose.yaw_rad) && Finite(current) &&
         subgoal_W.allFinite();
}

bool Finite(const Twist& v) {
  return std::isfinite(v.vx_mps) && std::isfinite(v.vz_mps) && std::isfinite(v.wz_radps);
}

// The length a ray of length len from o is cast for under the horizon (the navigator's rule).
double Limited(const RayHorizon* h, const Eigen::Vector3d& o, double len) {
  return h ? std::min(len, (h->goal_W - o).norm() + h->margin_m) : len;
}

RayCastFn OctomapCast(const OccupancyMap& map, bool unknown_blocks, const RayHorizon* horizon) {
  const std::optional<RayHorizon> h = horizon ? std::optional<RayHorizon>(*horizon) : std::nullopt;
  return [&map, unknown_blocks, h](const Eigen::Vector3d& o, const Eigen::Vector3d& d, double len) {
    const RayHit hit = map.CastRay(o, d, Limited(h ? &*h : nullptr, o, len), unknown_blocks);
    return hit.hit() ? hit.distance_m : -1.0;
  };
}

// A candidate after pass 1: predicted pose, beam and admissibility.
struct Scored {
  Twist v;
  Pose predicted;
  double dist_min_m;
  bool admissible;
  // Dwa3dParams::predict_motion: whether the candidate is admissible but for the moving
  // obstacles, and then its least clearance from them flying on (the escape's measure).
  double moving_clearance_m = std::numeric_limits<double>::infinity();
  bool clear_but_moving = false;
};

// The moving obstacles a plan takes into account: none unless predict_motion.
const std::vector<MovingObstacle>* Predicted(const std::vector<MovingObstacle>* movers,
                                             const Dwa3dParams& p) {
  return p.predict_motion && movers != nullptr && !movers->empty() ? movers : nullptr;
}

// How far d_col's closest obstacle is looked for: DColReach, but never beyond r_search, which
// the beam's hit (and so d_col) never exceeds.
double DColQueryReach(const Twist& v, const Dwa3dParams& p) {
  return std::min(DColReach(v, p), p.r_search_m);
}

// The occupied voxels every candidate's d_col may need (Dwa3dParams::d_col_nearest): within
// DColQueryReach of its predicted position, which lies |v| Delta t from the pose (PredictPose's
// chord; a micrometre more for its rounding).
internal::NearestOccupied NearestFor(const OccupancyMap& map, const Pose& pose,
                                     const std::vector<Twist>& candidates, const Dwa3dParams& p) {
  double radius = 0.0;
  for (const Twist& v : candidates) {
    const double chord = std::hypot(v.vx_mps, v.vz_mps) * p.prediction_dt_s + 1e-6;
    radius = std::max(radius, chord + DColQueryReach(v, p));
  }
  return internal::NearestOccupied(map, pose.p_W, radius);
}

// Its distance query, empty without one.
NearestFn Closest(const std::optional<internal::NearestOccupied>& occupied) {
  if (!occupied) return {};
  return [&occupied](const Eigen::Vector3d& p_W, double max_m) {
    return occupied->Distance(p_W, max_m);
  };
}

// V_a's d_col from the predicted position o: the beam's closest hit, or the nearest obstacle in
// any direction when nearer (`nearest` may be empty: the beam's only).
double DCol(const Eigen::Vector3d& o, const Twist& v, double beam_dist_m, const NearestFn& nearest,
            const Dwa3dParams& p) {
  if (!p.d_col_nearest || !nearest) return beam_dist_m;
  return std::min(beam_dist_m, nearest(o, DColQueryReach(v, p)));
}

// A candidate's admissibility from its d_col and the moving obstacles (`movers`, may be null);
// `sweep_clear` is asked only when d_col allows it. Sets s's fields (dist_min_m: the beam's).
template <class SweepClear>
void Judge(const Pose& pose, double beam_dist_m, double d_col_m,
           const std::vector<MovingObstacle>* movers, const Dwa3dParams& p,
           SweepClear&& sweep_clear, Scored* s) {
  s->dist_min_m = beam_dist_m;
  bool clear = Admissible(s->v, d_col_m, p);
  if (clear && p.swept_check) clear = sweep_clear();
  // Moving obstacles: it must still be able to stop clear of them (the paper's V_a, braking
  // before the obstacle, with the obstacle moving on); how far it keeps from them flying on
  // picks the escape when no command can.
  bool can_stop = true;
  if (clear && movers) {
    can_stop = StoppingClearance(pose, s->v, *movers, p) > 0.0;
    if (!can_stop) s->moving_clearance_m = MovingClearance(pose, s->v, *movers, p);
  }
  s->admissible = clear && can_stop;
  s->clear_but_moving = clear && !can_stop;
}

// Pass 2: objective and selection. max_dz: the admissible set's max |z_g - z'| (for Head_z).
// movers (may be null): for the chosen command's clearance from them.
Decision Select(const std::vector<Scored>& scored, double max_dz, const Eigen::Vector3d& subgoal_W,
                const Pose& pose, const std::vector<MovingObstacle>* movers, const Dwa3dParams& p,
                Evaluation* evaluation, Decision decision) {
  const Scored* best = nullptr;
  Terms best_terms;
  double best_g = 0.0;
  if (evaluation) evaluation->candidates.reserve(scored.size());
  for (const Scored& s : scored) {
    Terms t;
    t.head_psi = HeadingYaw(s.predicted, subgoal_W);
    t.head_z = HeadingZ(std::abs(subgoal_W.z() - s.predicted.p_W.z()), max_dz);
    t.dist = DistanceTerm(s.dist_min_m, p);
    t.vel = VelocityTerm(s.v, t.head_psi, p);
    const double g = Objective(t.head_psi, t.head_z, t.dist, t.vel, p);
    if (evaluation) evaluation->candidates.push_back({s.v, s.admissible, t, s.dist_min_m, g});
    if (!s.admissible) continue;
    ++decision.admissible;
    const bool wins = best == nullptr || g > best_g + kScoreTieTolerance ||
                      (g >= best_g - kScoreTieTolerance && PreferOnTie(s.v, best->v));
    if (wins) {
      best = &s;
      best_g = g;
      best_terms = t;
    }
  }

  if (best == nullptr) {
    // Admissible but for the moving obstacles: the one that keeps farthest from them.
    for (const Scored& s : scored) {
      if (!s.clear_but_moving) continue;
      if (best == nullptr || s.moving_clearance_m > best->moving_clearance_m ||
          (s.moving_clearance_m == best->moving_clearance_m && PreferOnTie(s.v, best->v))) {
        best = &s;
      }
    }
    if (best != nullptr) {
      decision.evading = true;
      decision.command = best->v;
      decision.dist_min_m = best->dist_min_m;
      decision.predicted = best->predicted;
      decision.moving_clearance_m = best->moving_clearance_m;
      return decision;
    }
    decision.emergency_brake = true;  // command: a stop (brake_to_stop)
    if (!p.brake_to_stop && !scored.empty()) {
      // The window's command nearest a stop: the candidates are a grid, so the component-wise
      // nearest is one of them.
      Twist near = scored.front().v;
      for (const Scored& s : scored) {
        if (std::abs(s.v.vx_mps) < std::abs(near.vx_mps)) near.vx_mps = s.v.vx_mps;
        if (std::abs(s.v.vz_mps) < std::abs(near.vz_mps)) near.vz_mps = s.v.vz_mps;
        if (std::abs(s.v.wz_radps) < std::abs(near.wz_radps)) near.wz_radps = s.v.wz_radps;
      }
      decision.command = near;
    }
    return decision;
  }
  decision.command = best->v;
  decision.score = best_g;
  decision.terms = best_terms;
  decision.dist_min_m = best->dist_min_m;
  decision.predicted = best->predicted;
  if (movers) decision.moving_clearance_m = MovingClearance(pose, best->v, *movers, p);
  return decision;
}

}  // namespace

void DenseCastBox(const Pose& pose, const Twist& current, const Dwa3dParams& p, double resolution_m,
                  Eigen::Vector3d* lo_W, Eigen::Vector3d* hi_W) {
  // Beams around the predicted poses, sweeps around the arcs flown from the pose.
  Eigen::Array3d lo = pose.p_W.array(), hi = pose.p_W.array();
  double speed_max = 0.0;
  for (const Twist& v : CandidateVelocities(current, p)) {
    const Pose predicted = PredictPose(pose, v, p.prediction_dt_s);
    lo = lo.min(predicted.p_W.array());
    hi = hi.max(predicted.p_W.array());
    speed_max = std::max(speed_max, std::hypot(v.vx_mps, v.vz_mps));
  }
  lo -= p.r_search_m + 2.0 * resolution_m;
  hi += p.r_search_m + 2.0 * resolution_m;
  if (p.swept_check) {
    const double body = speed_max * (p.prediction_dt_s + kSweepChord_s) +
                        std::hypot(p.r_drone_m, 0.5 * p.h_drone_m) + 2.0 * resolution_m;
    lo = lo.min(pose.p_W.array() - body);
    hi = hi.max(pose.p_W.array() + body);
  }
  *lo_W = lo.matrix();
  *hi_W = hi.matrix();
}

bool PreferOnTie(const Twist& a, const Twist& b) {
  const double aw = std::abs(a.wz_radps), bw = std::abs(b.wz_radps);
  if (aw != bw) return aw < bw;
  const double az = std::abs(a.vz_mps), bz = std::abs(b.vz_mps);
  if (az != bz) return az < bz;
  if (a.vx_mps != b.vx_mps) return a.vx_mps > b.vx_mps;
  if (a.wz_radps != b.wz_radps) return a.wz_radps > b.wz_radps;
  return a.vz_mps > b.vz_mps;
}

Dwa3dPlanner::Dwa3dPlanner(const Dwa3dParams& params) : params_(params) {
  const ValidationReport report = Validate(params_);
  if (!report.ok()) throw std::invalid_argument(report.Summary("invalid Dwa3dParams"));
}

Decision Dwa3dPlanner::Plan(const Pose& pose, const Twist& current,
                            const Eigen::Vector3d& subgoal_W, const OccupancyMap& map,
                            Evaluation* evaluation, const RayHorizon* horizon,
                            const std::vector<MovingObstacle>* movers) const {
  if (params_.cast_backend == CastBackend::kDense) {
    return PlanDense(pose, current, subgoal_W, map, evaluation, horizon, movers);
  }
  std::optional<internal::NearestOccupied> occupied;
  if (params_.d_col_nearest && InputsFinite(pose, current, subgoal_W)) {
    occupied.emplace(NearestFor(map, pose, CandidateVelocities(current, params_), params_));
  }
  return Plan(pose, current, subgoal_W, OctomapCast(map, params_.unknown_is_obstacle, horizon),
              evaluation, movers, Closest(occupied));
}

std::vector<BeamRay> Dwa3dPlanner::BeamRays(const Pose& predicted, const Twist& v,
                                            const OccupancyMap& map,
                                            const RayHorizon* horizon) const {
  const Dwa3dParams& p = params_;
  if (p.cast_backend == CastBackend::kOctomap) {
    return dwa3d::BeamRays(predicted, v, p, OctomapCast(map, p.unknown_is_obstacle, horizon));
  }
  BlockedGrid grid;
  const double reach = p.r_search_m + 2.0 * map.resolution();
  grid.Refresh(map, predicted.p_W.array() - reach, predicted.p_W.array() + reach,
               p.unknown_is_obstacle);
  return dwa3d::BeamRays(
      predicted, v, p,
      [&grid, horizon](const Eigen::Vector3d& o, const Eigen::Vector3d& d, double len) {
        return grid.CastRay(o, d, Limited(horizon, o, len));
      });
}

Decision Dwa3dPlanner::PlanDense(const Pose& pose, const Twist& current,
                                 const Eigen::Vector3d& subgoal_W, const OccupancyMap& map,
                                 Evaluation* evaluation, const RayHorizon* horizon,
                                 const std::vector<MovingObstacle>* movers) const {
  const Dwa3dParams& p = params_;
  movers = Predicted(movers, p);
  Decision decision;
  if (evaluation) evaluation->candidates.clear();
  if (!InputsFinite(pose, current, subgoal_W)) {
    decision.emergency_brake = true;  // command: a stop
    return decision;
  }
  const std::vector<Twist> candidates = CandidateVelocities(current, p);
  std::vector<Scored> scored;
  scored.reserve(candidates.size());

  for (const Twist& v : candidates) {
    scored.push_back({v, PredictPose(pose, v, p.prediction_dt_s), p.r_search_m, false});
  }
  std::optional<internal::NearestOccupied> occupied;
  if (p.d_col_nearest) occupied.emplace(NearestFor(map, pose, candidates, p));
  const NearestFn closest = Closest(occupied);  // V_a's closest obstacle (empty: the beam's hit)
  Eigen::Vector3d lo, hi;
  DenseCastBox(pose, current, p, map.resolution(), &lo, &hi);
  BlockedGrid grid;
  grid.Refresh(map, lo, hi, p.unknown_is_obstacle);

  // Pass 1. The beam's dist_min is a minimum over its rays, so their order does not change it:
  // the ray that met the nearest obstacle in the previous candidate goes first, and every ray
  // stops where it can no longer lower the running minimum (BlockedGrid::CastRayBelow).
  const internal::BeamLayout layout = internal::MakeBeamLayout(p);
  const std::size_t n_rays = layout.rays();
  std::vector<Eigen::Vector3d> dirs(n_rays);
  std::vector<double> limited(horizon ? n_rays : 0);  // the lengths under the goal's horizon
  // Without AVX-512F the proofs one at a time would only repeat CastRayPairBelow's own.
  const bool wide = internal::Avx512fSupported();
  std::vector<std::uint64_t> proven((n_rays + 63) / 64, 0);  // without it, none
  // The rays to cast, in order, a chunk at a time under the minimum so far.
  std::vector<std::uint32_t> cast;
  cast.reserve(n_rays);
  constexpr std::size_t kCastChunk = 32;
  double results[kCastChunk];
  // A sweep chord's lines: origins, clearances (BlockedGrid::Origin) and lengths.
  std::vector<Eigen::Vector3d> line_origins;
  std::vector<double> line_clear, line_lengths;
  std::size_t first = n_rays / 2;  // straight ahead
  // Free space around the pose: rays too short to leave it need no walk (BlockedGrid::Origin).
  const BlockedGrid::ClearCube clear_cube = grid.ClearCubeAround(pose.p_W, p.r_search_m + 1.0);
  const double clear_m = grid.clearance(clear_cube);
  double max_dz = 0.0;
  internal::BeamTrig trig;  // the candidates' shared elevations and headings
  for (Scored& s : scored) {
    const Eigen::Vector3d& o = s.predicted.p_W;
    internal::ForEachBeamRay(
        s.predicted, s.v, layout,
        [&dirs](std::size_t k, const Eigen::Vector3d& dir, double) { dirs[k] = dir; }, &trig);
    const double horizon_m = horizon ? (horizon->goal_W - o).norm() + horizon->margin_m
                                     : std::numeric_limits<double>::infinity();
    double dist_min = p.r_search_m;
    std::size_t nearest = first;
    const double* lengths = layout.lengths.data();
    if (horizon) {
      for (std::size_t k = 0; k < n_rays; ++k) {
        limited[k] = std::min(layout.lengths[k], horizon_m);
      }
      lengths = limited.data();
    }
    const auto length_of = [lengths](std::size_t k) { return lengths[k]; };
    const auto take = [&](std::size_t k, double d) {
      if (d >= 0.0 && d < dist_min) {
        dist_min = d;
        nearest = k;
      }
    };
    const BlockedGrid::Origin origin = grid.origin(o, clear_m - (o - pose.p_W).norm());
    take(first, grid.CastRayBelow(origin, dirs[first], length_of(first), dist_min));
    // The rest: those proven to meet nothing below the minimum so far are skipped (most of a
    // beam's rays; eight proofs at once where the CPU has AVX-512F), the others cast in order a
    // chunk at a time, each chunk cut at the minimum so far. A ray skipped or cut returns what
    // cannot lower the minimum, so the minimum and the first ray to reach it are the same.
    if (wide) grid.ProvenMisses(origin, dirs.data(), lengths, n_rays, dist_min, proven.data());
    cast.clear();
    for (std::size_t word = 0; word < proven.size(); ++word) {
      for (std::uint64_t left = ~proven[word]; left != 0; left &= left - 1) {
        const std::size_t k = 64 * word + static_cast<std::size_t>(std::countr_zero(left));
        if (k >= n_rays) break;
        if (k != first) cast.push_back(static_cast<std::uint32_t>(k));
      }
    }
    for (std::size_t c0 = 0; c0 < cast.size(); c0 += kCastChunk) {
      const std::size_t m = std::min(kCastChunk, cast.size() - c0);
      grid.CastRaysBelow(origin, dirs.data(), lengths, cast.data() + c0, m, dist_min, results);
      for (std::size_t i = 0; i < m; ++i) take(cast[c0 + i], results[i]);
    }
    first = nearest;
    decision.rays_cast += n_rays;
    Judge(
        pose, dist_min, DCol(o, s.v, dist_min, closest, p), movers, p,
        [&] {
          const SweepResult sweep = internal::SweepChords(
              pose, s.v, p,
              [&](const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double yaw_rad,
                  std::size_t* rays_cast) {
                // The chord's lines in order, then the first that meets a blocked voxel.
                line_origins.clear();
                Eigen::Vector3d dir = Eigen::Vector3d::Zero();
                double length = 0.0;
                internal::ForEachSweepLine(
                    a_W, b_W, yaw_rad, p,
                    [&](const Eigen::Vector3d& ro, const Eigen::Vector3d& d, double len) {
                      line_origins.push_back(ro);
                      dir = d;
                      length = len;
                      return true;
                    });
                const std::size_t n = line_origins.size();
                line_clear.resize(n);
                line_lengths.resize(n);
                for (std::size_t i = 0; i < n; ++i) {
                  const Eigen::Vector3d& ro = line_origins[i];
                  line_clear[i] = clear_m - (ro - pose.p_W).norm();
                  line_lengths[i] = Limited(horizon, ro, length);
                }
                const std::size_t hit = grid.FirstLineHit(line_origins.data(), line_clear.data(),
                                                          line_lengths.data(), n, dir);
                *rays_cast += hit < n ? hit + 1 : n;
                return hit == n;
              },
              [&grid, &clear_cube](const Eigen::Vector3d& lo_W, const Eigen::Vector3d& hi_W) {
                return grid.AnyBlocked(lo_W, hi_W, clear_cube);
              },
              map.resolution());
          decision.rays_cast += sweep.rays_cast;
          return sweep.clear;
        },
        &s);
    if (s.admissible) max_dz = std::max(max_dz, std::abs(subgoal_W.z() - s.predicted.p_W.z()));
  }
  decision.candidates = candidates.size();
  return Select(scored, max_dz, subgoal_W, pose, movers, p, evaluation, decision);
}

Decision Dwa3dPlanner::Plan(const Pose& pose, const Twist& current,
                            const Eigen::Vector3d& subgoal_W, const RayCastFn& cast,
                            Evaluation* evaluation, const std::vector<MovingObstacle>* movers,
                            const NearestFn& nearest) const {
  const Dwa3dParams& p = params_;
  movers = Predicted(movers, p);
  Decision decision;
  if (evaluation) evaluation->candidates.clear();
  if (!InputsFinite(pose, current, subgoal_W)) {
    decision.emergency_brake = true;  // command: a stop
    return decision;
  }

  // Pass 1: predicted poses, beams and admissibility (Head_z needs the admissible set's max).
  const std::vector<Twist> candidates = CandidateVelocities(current, p);
  std::vector<Scored> scored;
  scored.reserve(candidates.size());
  double max_dz = 0.0;
  for (const Twist& v : candidates) {
    const Pose predicted = PredictPose(pose, v, p.prediction_dt_s);
    const BeamResult beam = CastBeam(predicted, v, p, cast);
    decision.rays_cast += beam.rays_cast;
    Scored s{v, predicted, beam.dist_min_m, false};
    Judge(
        pose, beam.dist_min_m, DCol(predicted.p_W, v, beam.dist_min_m, nearest, p), movers, p,
        [&] {
          const SweepResult sweep = CastSweep(pose, v, p, cast);
          decision.rays_cast += sweep.rays_cast;
          return sweep.clear;
        },
        &s);
    if (s.admissible) max_dz = std::max(max_dz, std::abs(subgoal_W.z() - predicted.p_W.z()));
    scored.push_back(s);
  }
  decision.candidates = candidates.size();
  return Select(scored, max_dz, subgoal_W, pose, movers, p, evaluation, decision);
}

}  // namespace dwa3d
