#include "dwa3d/global/global_planner.h"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "clearance_grid.h"
#include "grid_nearest.h"
#include "length_height_objective.h"

namespace dwa3d {
namespace ob = ompl::base;
namespace og = ompl::geometric;

const char* ToString(GlobalVariant v) {
  switch (v) {
    case GlobalVariant::kNaive:
      return "naive";
    case GlobalVariant::kRrtStar:
      return "rrt_star";
    case GlobalVariant::kRrtStarSizeAware:
      return "rrt_star_size_aware";
  }
  return "?";
}

bool ParseGlobalVariant(const std::string& text, GlobalVariant* out) {
  for (GlobalVariant v :
       {GlobalVariant::kNaive, GlobalVariant::kRrtStar, GlobalVariant::kRrtStarSizeAware}) {
    if (text == ToString(v)) {
      *out = v;
      return true;
    }
  }
  return false;
}

const char* ToString(NearestNeighbors n) {
  switch (n) {
    case NearestNeighbors::kGrid:
      return "grid";
    case NearestNeighbors::kGnat:
      return "gnat";
  }
  return "?";
}

const char* ToString(Termination t) {
  switch (t) {
    case Termination::kNone:
      return "none";
    case Termination::kIterations:
      return "iterations";
    case Termination::kFirstSolution:
      return "first_solution";
    case Termination::kTimeLimit:
      return "time_limit";
    case Termination::kDeadline:
      return "deadline";
    case Termination::kCancelled:
      return "cancelled";
  }
  return "?";
}

ValidationReport GlobalPlannerParams::Validate() const {
  ValidationReport e;
  auto check = [&e](bool ok, const char* field, const char* reason) {
    if (!ok) e.Error(field, reason);
  };
  // range_m first: its rule is not one range.
  check(std::isfinite(range_m) && (range_m == 0.0 || (range_m >= 0.01 && range_m <= 1e4)),
        "range_m", "must be 0 (OMPL's choice) or in [0.01, 1e4] m");
  // The ranges (Serialize) are choices (docs/hardening.md, "Global plans"): far beyond any
  // flight, short of what would hang the search or overflow its arithmetic.
  e.Merge("", RangeReport(*this));
  check(k_length > 0.0 || k_height > 0.0, "k_length", "k_length and k_height cannot both be 0");
  check(bounds_W.min().allFinite() && bounds_W.max().allFinite(), "bounds", "must be finite");
  check((bounds_W.max().array() > bounds_W.min().array()).all(), "bounds",
        "max must exceed min on every axis");
  for (int i = 0; i < 3; ++i) {
    check(std::abs(bounds_W.min()[i]) <= 1e4 && std::abs(bounds_W.max()[i]) <= 1e4, "bounds",
          "must lie within +-1e4 m");
  }
  return e;
}

double GridCells(const GlobalPlannerParams& p, double resolution_m) {
  const double pad = (p.variant == GlobalVariant::kRrtStarSizeAware ? p.safety_distance_m : 0.0) +
                     2.0 * resolution_m;
  double cells = 1.0;
  for (int i = 0; i < 3; ++i) {
    cells *= std::max(1.0, std::ceil((p.bounds_W.max()[i] + pad) / resolution_m) -
                               std::floor((p.bounds_W.min()[i] - pad) / resolution_m));
  }
  return cells;  // NaN or inf for non-finite bounds
}

ValidationReport CheckGridSize(const GlobalPlannerParams& p, double resolution_m) {
  ValidationReport r;
  if (p.variant == GlobalVariant::kNaive) return r;
  const double cells = GridCells(p, resolution_m);
  if (cells <= kMaxGridCells) return r;
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "the planning grid would have %.3g cells at resolution %g m, more than 2e7 "
                "(shrink the bounds or coarsen the map)",
                cells, resolution_m);
  r.Error("bounds", buf);
  return r;
}

double PathLength(const std::vector<Eigen::Vector3d>& w) {
  double len = 0.0;
  for (std::size_t i = 1; i < w.size(); ++i) len += (w[i] - w[i - 1]).norm();
  return len;
}

double PathCost(const std::vector<Eigen::Vector3d>& w, double k_length, double k_height) {
  if (w.empty()) return 0.0;
  double height = 0.0;
  for (const Eigen::Vector3d& p : w) height += std::abs(w.back().z() - p.z());
  return k_length * PathLength(w) + k_height * height;
}

std::uint32_t SeedOmpl(std::uint32_t seed) {
  static std::once_flag once;
  std::call_once(once, [seed] {
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    ompl::RNG::setSeed(seed);
  });
  return static_cast<std::uint32_t>(ompl::RNG::getSeed());
}

namespace {

void CheckEndpoint(const GlobalPlannerParams& p, const Eigen::Vector3d& x, const char* what) {
  if (!x.allFinite()) throw std::invalid_argument(std::string(what) + " is not finite");
  if (!p.bounds_W.contains(x)) {
    std::ostringstream s;
    s << what << " (" << x.x() << ", " << x.y() << ", " << x.z()
      << ") is outside the planning bounds [" << p.bounds_W.min().transpose() << "] .. ["
      << p.bounds_W.max().transpose() << "]";
    throw std::invalid_argument(s.str());
  }
}

// The validity rules of both RRT* variants, on one grid.
//
// A drone replanning mid-flight may be closer to an obstacle than safety_distance_m (DWA-3D only
// keeps R_drone). Such a start, when free, is valid, and a motion leaving it needs line of sight
// only for its first safety_distance_m; every other state and motion, and the rest of that one,
// keep the full safety sphere. (Relaxing the whole motion let a replanned path run straight to
// the goal 0.41 m from a column, and the validity checks that start from that path's first
// waypoint kept it: faster_hall seed 2.)
struct Validity {
  const internal::ClearanceGrid& grid;
  bool size_aware;
  double radius_m;
  Eigen::Vector3d start;
  bool relax_start = false;

  Validity(const internal::ClearanceGrid& g, bool aware, double r, const Eigen::Vector3d& s)
      : Validity(g, aware, r, s, aware && !g.blocked(s) && !g.SphereClear(s, r)) {}
  // With the start's relaxation decided already (on another grid that holds the start).
  Validity(const internal::ClearanceGrid& g, bool aware, double r, const Eigen::Vector3d& s,
           bool relax)
      : grid(g), size_aware(aware), radius_m(r), start(s), relax_start(relax) {}
  bool IsRelaxed(const Eigen::Vector3d& p) const { return relax_start && p == start; }
  bool state(const Eigen::Vector3d& p) const {
    if (!size_aware || IsRelaxed(p)) return !grid.blocked(p);
    return grid.SphereClear(p, radius_m);
  }
  // Symmetric by construction: the checks run from the lexicographically smaller end, so a motion
  // has one answer whichever way it is asked (RRT* asks the parent search's motions one way and
  // the rewiring's the other, and with delayed checks reuses one for the other).
  bool motion(const Eigen::Vector3d& p, const Eigen::Vector3d& q) const {
    const bool swap = std::lexicographical_compare(q.data(), q.data() + 3, p.data(), p.data() + 3);
    const Eigen::Vector3d& a = swap ? q : p;
    const Eigen::Vector3d& b = swap ? p : q;
    if (!size_aware) return grid.LineOfSight(a, b);
    if (!IsRelaxed(a) && !IsRelaxed(b)) return grid.SweptSphereClear(a, b, radius_m);
    const Eigen::Vector3d& s = IsRelaxed(a) ? a : b;
    const Eigen::Vector3d& o = IsRelaxed(a) ? b : a;
    const double length_m = (o - s).norm();
    if (length_m <= radius_m) return grid.LineOfSight(s, o);
    const Eigen::Vector3d m = s + (o - s) * (radius_m / length_m);
    return grid.LineOfSight(s, m) && grid.SweptSphereClear(m, o, radius_m);
  }
};

Eigen::Vector3d ToEigen(const ob::State* s) {
  const auto* r = s->as<ob::RealVectorStateSpace::StateType>();
  return {r->values[0], r->values[1], r->values[2]};
}

class GridMotionValidator : public ob::MotionValidator {
 public:
  GridMotionValidator(const ob::SpaceInformationPtr& si, const Validity& v)
      : ob::MotionValidator(si), v_(v) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = v_.state(ToEigen(s2)) && v_.motion(ToEigen(s1), ToEigen(s2));
    ok ? ++valid_ : ++invalid_;
    return ok;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    // Bisect for the last valid fraction (RRT* does not use it; OMPL's contract asks for it).
    if (checkMotion(s1, s2)) return true;
    double lo = 0.0, hi = 1.0;
    const Eigen::Vector3d a = ToEigen(s1), b = ToEigen(s2);
    for (int i = 0; i < 20; ++i) {
      const double mid = 0.5 * (lo + hi);
      (v_.motion(a, a + (b - a) * mid) ? lo : hi) = mid;
    }
    if (last_valid.first) si_->getStateSpace()->interpolate(s1, s2, lo, last_valid.first);
    last_valid.second = lo;
    return false;
  }

 private:
  Validity v_;
};

// One stream per RNG (the sampler takes the seed itself): the plan's seed mixed with the index
// (splitmix32), so that no two draw the same sequence.
std::uint32_t StreamSeed(std::uint32_t seed, std::uint32_t stream) {
  std::uint32_t z = seed + 0x9E3779B9u * (stream + 1);
  z = (z ^ (z >> 16)) * 0x85EBCA6Bu;
  z = (z ^ (z >> 13)) * 0xC2B2AE35u;
  return z ^ (z >> 16);
}

// RRT* (its goal bias) and the path simplifier each draw from an RNG that OMPL seeds from a
// process-wide sequence; seeded from the plan's own seed instead, a plan does not depend on the
// plans made before it in the process.
// With the grid, its nearest-neighbour structure replaces OMPL's default before setup() would
// make that.
class SeededRrtStar : public og::RRTstar {
 public:
  SeededRrtStar(const ob::SpaceInformationPtr& si, std::uint32_t seed, NearestNeighbors nn,
                bool delay_collision_checks, const Eigen::AlignedBox3d& bounds_W)
      : og::RRTstar(si) {
    rng_.setLocalSeed(seed);
    setDelayCC(delay_collision_checks);
    if (nn == NearestNeighbors::kGrid) {
      nn_ = std::make_shared<internal::GridNearestNeighbors<Motion*>>(bounds_W);
    }
  }
};

class SeededPathSimplifier : public og::PathSimplifier {
 public:
  SeededPathSimplifier(const ob::SpaceInformationPtr& si, const ob::GoalPtr& goal,
                       const ob::OptimizationObjectivePtr& objective, std::uint32_t seed)
      : og::PathSimplifier(si, goal, objective) {
    rng_.setLocalSeed(seed);
  }
};

// RRT*'s sampler, seeded from the plan's own seed so that a plan does not depend on earlier
// OMPL use. With k_height > 0 the objective rewards waypoints at the goal's height, which uniform
// 3D samples almost never hit: half the samples then lie on that plane (x, y still uniform).
// Uniform samples keep RRT*'s completeness and asymptotic optimality.
class SeededSampler : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint32_t seed, double plane_z,
                double plane_probability)
      : ob::RealVectorStateSampler(space),
        plane_z_(plane_z),
        plane_probability_(plane_probability) {
    rng_.setLocalSeed(seed);
  }
  void sampleUniform(ob::State* state) override {
    ob::RealVectorStateSampler::sampleUniform(state);
    if (plane_probability_ > 0.0 && rng_.uniform01() < plane_probability_) {
      state->as<ob::RealVectorStateSpace::StateType>()->values[2] = plane_z_;
    }
  }

 private:
  double plane_z_;
  double plane_probability_;
};

// Marks `path` found along `waypoints_W` and fills its length and cost.
void Finish(std::vector<Eigen::Vector3d> waypoints_W, const GlobalPlannerParams& p,
            GlobalPath* path) {
  path->status = GlobalPath::Status::kOk;
  path->waypoints_W = std::move(waypoints_W);
  path->length_m = PathLength(path->waypoints_W);
  path->cost = PathCost(path->waypoints_W, p.k_length, p.k_height);
}

class NaivePlanner final : public GlobalPlanner {
 public:
  explicit NaivePlanner(const GlobalPlannerParams& p) : GlobalPlanner(p) {}
  using GlobalPlanner::Plan;
  GlobalPath Plan(const OccupancyMap& map, const Eigen::Vector3d& start_W,
                  const Eigen::Vector3d& goal_W, const PlanStop&) override {
    CheckEndpoint(params_, start_W, "start");
    CheckEndpoint(params_, goal_W, "goal");
    GlobalPath path;
    if (map.occupancy(goal_W) == Occupancy::kOccupied) {
      path.reason = "goal is inside an occupied voxel";
      return path;
    }
    Finish({start_W, goal_W}, params_, &path);
    return path;
  }
  bool PathValid(const OccupancyMap&, const std::vector<Eigen::Vector3d>&) const override {
    return true;
  }
  void Clear() override {}
};

class RrtStarPlanner final : public GlobalPlanner {
 public:
  explicit RrtStarPlanner(const GlobalPlannerParams& p) : GlobalPlanner(p) {}

  using GlobalPlanner::Plan;
  GlobalPath Plan(const OccupancyMap& map, const Eigen::Vector3d& start_W,
                  const Eigen::Vector3d& goal_W, const PlanStop& stop) override {
    CheckEndpoint(params_, start_W, "start");
    CheckEndpoint(params_, goal_W, "goal");
    const auto t0 = std::chrono::steady_clock::now();
    auto elapsed = [&t0] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    GlobalPath path;
    // The caller's stop, when it holds: kCancelled / kDeadline, else kNone.
    auto stopped = [&stop] {
      if (stop.cancel && stop.cancel->load(std::memory_order_relaxed))
        return Termination::kCancelled;
      if (stop.deadline && std::chrono::steady_clock::now() >= *stop.deadline) {
        return Termination::kDeadline;
      }
      return Termination::kNone;
    };
    if (const Termination t = stopped(); t != Termination::kNone) {
      path.ended_by = t;
      path.reason = "stopped by the caller before the search";
      return path;
    }
    const internal::ClearanceGrid grid = MakeGrid(map);
    const Validity validity(grid, SizeAware(), params_.safety_distance_m, start_W);
    if (!validity.state(goal_W)) {
      path.reason = SizeAware() ? "goal has no free sphere of safety_distance_m"
                                : "goal is inside an obstacle";
      path.planning_time_s = elapsed();
      return path;
    }
    if (!validity.state(start_W)) {
      path.reason = "start is inside an obstacle";
      path.planning_time_s = elapsed();
      return path;
    }

    auto space = std::make_shared<ob::RealVectorStateSpace>(3);
    ob::RealVectorBounds b(3);
    for (int i = 0; i < 3; ++i) {
      b.setLow(static_cast<unsigned>(i), params_.bounds_W.min()[i]);
      b.setHigh(static_cast<unsigned>(i), params_.bounds_W.max()[i]);
    }
    space->setBounds(b);
    const std::uint32_t seed = params_.seed;
    const double plane_z = goal_W.z();
    const double plane_probability = params_.k_height > 0.0 ? 0.5 : 0.0;
    space->setStateSamplerAllocator(
        [seed, plane_z, plane_probability](const ob::StateSpace* s) -> ob::StateSamplerPtr {
          return std::make_shared<SeededSampler>(s, seed, plane_z, plane_probability);
        });
    auto si = std::make_shared<ob::SpaceInformation>(space);
    si->setStateValidityChecker(
        [validity](const ob::State* s) { return validity.state(ToEigen(s)); });
    si->setMotionValidator(std::make_shared<GridMotionValidator>(si, validity));
    si->setup();

    ob::ScopedState<ob::RealVectorStateSpace> start(space), goal(space);
    for (int i = 0; i < 3; ++i) {
      start[static_cast<unsigned>(i)] = start_W[i];
      goal[static_cast<unsigned>(i)] = goal_W[i];
    }
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    pdef->setStartAndGoalStates(start, goal, params_.goal_tolerance_m);
    pdef->setOptimizationObjective(std::make_shared<internal::LengthHeightObjective>(
        si, params_.k_length, params_.k_height, goal_W.z()));

    planner_ = std::make_shared<SeededRrtStar>(si, StreamSeed(seed, 1), params_.nearest_neighbors,
                                               params_.delay_collision_checks, params_.bounds_W);
    if (params_.range_m > 0.0) planner_->setRange(params_.range_m);
    planner_->setProblemDefinition(pdef);
    planner_->setup();

    const int max_it = params_.max_iterations;
    const auto planner = planner_;
    ob::PlannerTerminationCondition by_iterations([planner, max_it] {
      return max_it > 0 && planner->numIterations() >= static_cast<unsigned>(max_it);
    });
    ob::PlannerTerminationCondition ptc = ob::plannerOrTerminationCondition(
        by_iterations, ob::timedPlannerTerminationCondition(params_.time_limit_s));
    if (params_.stop_at_first_solution) {
      // RRT* hands its path to the problem definition only when solve() returns; its best cost
      // turns finite as soon as a path exists.
      ptc = ob::plannerOrTerminationCondition(ptc, ob::PlannerTerminationCondition([planner] {
                                                return std::isfinite(planner->bestCost().value());
                                              }));
    }
    if (stop.cancel || stop.deadline) {
      ptc = ob::plannerOrTerminationCondition(ptc, ob::PlannerTerminationCondition([&stopped] {
                                                return stopped() != Termination::kNone;
                                              }));
    }
    const ob::PlannerStatus status = planner_->solve(ptc);
    path.iterations = planner_->numIterations();
    // solve() returns only once ptc holds; the reproducible conditions are named first.
    if (max_it > 0 && path.iterations >= static_cast<unsigned>(max_it)) {
      path.ended_by = Termination::kIterations;
    } else if (params_.stop_at_first_solution && std::isfinite(planner_->bestCost().value())) {
      path.ended_by = Termination::kFirstSolution;
    } else if (const Termination t = stopped(); t != Termination::kNone) {
      path.ended_by = t;
    } else {
      path.ended_by = Termination::kTimeLimit;
    }
    path.planning_time_s = elapsed();
    if (status != ob::PlannerStatus::EXACT_SOLUTION) {
      path.reason = "no connection found within the budget";
      return path;
    }
    auto* geometric = pdef->getSolutionPath()->as<og::PathGeometric>();
    if (params_.simplify) {
      // Step-bounded (so reproducible) shortcutting that keeps only cost-improving changes.
      SeededPathSimplifier simplifier(si, pdef->getGoal(), pdef->getOptimizationObjective(),
                                      StreamSeed(seed, 2));
      simplifier.reduceVertices(*geometric);
      simplifier.shortcutPath(*geometric);
    }
    for (std::size_t i = 0; i < geometric->getStateCount(); ++i) {
      path.waypoints_W.push_back(ToEigen(geometric->getState(i)));
    }
    // RRT* ends within goal_tolerance_m of the goal; end exactly there. The goal replaces that
    // end state when the step to it from the vertex before is valid: a waypoint centimetres
    // before the goal is one the drone can orbit without coming within acceptance_radius_m.
    auto& w = path.waypoints_W;
    if (w.back() != goal_W) {
      if (w.size() >= 2 && validity.motion(w[w.size() - 2], goal_W)) {
        w.back() = goal_W;
      } else if (validity.motion(w.back(), goal_W)) {
        w.push_back(goal_W);
      }
    }
    Finish(std::move(path.waypoints_W), params_, &path);
    return path;
  }

  // Each motion on the grid's cells around it only (ClearanceGrid's window): every obstacle within
  // reach of the motion's checks, so each answers as on the whole grid, at a fraction of its
  // distance transform. The start's relaxation is decided on the first motion's window.
  bool PathValid(const OccupancyMap& map, const std::vector<Eigen::Vector3d>& w) const override {
    if (w.empty()) return false;
    const double reach = (SizeAware() ? params_.safety_distance_m : 0.0) + 4.0 * map.resolution();
    bool relax_start = false;
    for (std::size_t i = 1; i < w.size(); ++i) {
      Eigen::AlignedBox3d window(w[i - 1].cwiseMin(w[i]), w[i - 1].cwiseMax(w[i]));
      window.min().array() -= reach;
      window.max().array() += reach;
      const internal::ClearanceGrid grid = MakeGrid(map, &window);
      const Validity validity =
          i == 1 ? Validity(grid, SizeAware(), params_.safety_distance_m, w.front())
                 : Validity(grid, SizeAware(), params_.safety_distance_m, w.front(), relax_start);
      relax_start = validity.relax_start;
      if (!validity.motion(w[i - 1], w[i])) return false;
    }
    return true;
  }

  void Clear() override {
    if (planner_) planner_->clear();
    planner_.reset();
  }

 private:
  bool SizeAware() const { return params_.variant == GlobalVariant::kRrtStarSizeAware; }
  internal::ClearanceGrid MakeGrid(const OccupancyMap& map,
                                   const Eigen::AlignedBox3d* window_W = nullptr) const {
    const double pad = (SizeAware() ? params_.safety_distance_m : 0.0) + 2.0 * map.resolution();
    return internal::ClearanceGrid(map, params_.bounds_W, pad, !params_.unknown_traversable,
                                   window_W);
  }

  std::shared_ptr<og::RRTstar> planner_;
};

}  // namespace

std::unique_ptr<GlobalPlanner> MakeGlobalPlanner(const GlobalPlannerParams& params) {
  const ValidationReport report = params.Validate();
  if (!report.ok()) throw std::invalid_argument(report.Summary("invalid GlobalPlannerParams"));
  SeedOmpl(params.seed);
  if (params.variant == GlobalVariant::kNaive) return std::make_unique<NaivePlanner>(params);
  return std::make_unique<RrtStarPlanner>(params);
}

}  // namespace dwa3d
