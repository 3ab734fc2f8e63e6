#include "dwa3d/local/dwa3d.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace dwa3d {
namespace {

bool Finite(const Twist& v) {
  return std::isfinite(v.vx_mps) && std::isfinite(v.vz_mps) && std::isfinite(v.wz_radps);
}

}  // namespace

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
  if (!report.ok()) {
    std::ostringstream msg;
    msg << "invalid Dwa3dParams:";
    for (const auto& e : report.errors) msg << " " << e << ";";
    throw std::invalid_argument(msg.str());
  }
}

Decision Dwa3dPlanner::plan(const Pose& pose, const Twist& current,
                            const Eigen::Vector3d& subgoal_W, const OccupancyMap& map,
                            Evaluation* evaluation) const {
  const bool unknown_blocks = params_.unknown_is_obstacle;
  const RayCastFn cast = [&map, unknown_blocks](const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                                double len) {
    const RayHit hit = map.castRay(o, d, len, unknown_blocks);
    return hit.hit() ? hit.distance_m : -1.0;
  };
  return plan(pose, current, subgoal_W, cast, evaluation);
}

Decision Dwa3dPlanner::plan(const Pose& pose, const Twist& current,
                            const Eigen::Vector3d& subgoal_W, const RayCastFn& cast,
                            Evaluation* evaluation) const {
  const Dwa3dParams& p = params_;
  Decision decision;
  if (evaluation) evaluation->candidates.clear();
  if (!pose.p_W.allFinite() || !std::isfinite(pose.yaw_rad) || !Finite(current) ||
      !subgoal_W.allFinite()) {
    decision.emergency_brake = true;  // command: a stop
    return decision;
  }

  // Pass 1: predicted poses, beams and admissibility (Head_z needs the admissible set's max).
  struct Scored {
    Twist v;
    Pose predicted;
    double dist_min_m;
    bool admissible;
  };
  const std::vector<Twist> candidates = CandidateVelocities(current, p);
  std::vector<Scored> scored;
  scored.reserve(candidates.size());
  double max_dz = 0.0;
  for (const Twist& v : candidates) {
    const Pose predicted = PredictPose(pose, v, p.prediction_dt_s);
    const BeamResult beam = CastBeam(predicted, v, p, cast);
    decision.rays_cast += beam.rays_cast;
    bool ok = Admissible(v, beam.dist_min_m, p);
    if (ok && p.swept_check) {
      const SweepResult sweep = CastSweep(pose, v, p, cast);
      decision.rays_cast += sweep.rays_cast;
      ok = sweep.clear;
    }
    if (ok) max_dz = std::max(max_dz, std::abs(subgoal_W.z() - predicted.p_W.z()));
    scored.push_back({v, predicted, beam.dist_min_m, ok});
  }
  decision.candidates = candidates.size();

  // Pass 2: objective and selection.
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
    decision.emergency_brake = true;  // command: a stop
    return decision;
  }
  decision.command = best->v;
  decision.score = best_g;
  decision.terms = best_terms;
  decision.dist_min_m = best->dist_min_m;
  decision.predicted = best->predicted;
  return decision;
}

}  // namespace dwa3d
