// Global planners: the naive straight segment and OMPL RRT* (not size-aware, size-aware), behind
// one interface. OMPL stays inside the .cc files.
//
// Frames: W (world, z up). Units: metres, seconds.
// Thread safety: a planner instance is used by one thread at a time. OMPL's random seed is
// process-wide: SeedOmpl() (called by MakeGlobalPlanner) sets it once, before any OMPL object.
#pragma once

#include <Eigen/Geometry>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dwa3d/map/occupancy_map.h"
#include "dwa3d/param_info.h"
#include "dwa3d/validation.h"

namespace dwa3d {

enum class GlobalVariant { kNaive, kRrtStar, kRrtStarSizeAware };

// "naive", "rrt_star", "rrt_star_size_aware"; ParseGlobalVariant returns false for other text.
const char* ToString(GlobalVariant v);
bool ParseGlobalVariant(const std::string& text, GlobalVariant* out);

// Not in the paper: how RRT* finds a state's nearest tree vertices (the same answers, different
// speed; tests/planner/test_global_planner.cc).
enum class NearestNeighbors {
  kGrid,  // exact, on a uniform grid of buckets over bounds_W: the fast path
  kGnat,  // OMPL's default for RRT* (NearestNeighborsGNATNoThreadSafety): the reference
};
const char* ToString(NearestNeighbors n);  // "grid", "gnat"

struct GlobalPlannerParams {
  GlobalVariant variant = GlobalVariant::kRrtStarSizeAware;
  std::uint32_t seed = 1;
  // Termination: after max_iterations RRT* iterations (reproducible) when > 0, and in any case
  // after time_limit_s of wall-clock time (not reproducible when it is what stops the search:
  // GlobalPath::ended_by says which did; with an iteration budget, make the time limit a safety
  // net, as the scenarios' 30 s).
  int max_iterations = 0;
  double time_limit_s = 1.0;
  bool stop_at_first_solution = false;  // end the search as soon as any path is found
  // Size-aware only: the free sphere every waypoint needs and every segment sweeps. The paper's
  // value is 0.5 m ("Rings": "reduced to 0.2 m instead of 0.5 m").
  double safety_distance_m = 0.5;
  // Objective: k_length * sum of segment lengths + k_height * sum over waypoints |z_goal - z_i|.
  double k_length = 1.0;
  double k_height = 0.0;
  // The planning volume in W. Start and goal must lie inside it.
  Eigen::AlignedBox3d bounds_W{Eigen::Vector3d(-3, -3, 0), Eigen::Vector3d(3, 3, 3)};
  // Unknown voxels are traversable for planning (the map is built online).
  bool unknown_traversable = true;
  // RRT* step (OMPL's range); 0 lets OMPL choose (a fifth of the volume's diagonal).
  double range_m = 0.0;
  double goal_tolerance_m = 0.05;
  // Shortcut RRT*'s path afterwards (OMPL's PathSimplifier, objective-aware, step-bounded): fewer
  // and better-placed waypoints, never a worse cost. Off gives RRT*'s own tree path.
  bool simplify = true;
  NearestNeighbors nearest_neighbors = NearestNeighbors::kGrid;
  // Not in the paper: OMPL RRT*'s delayCC, how a new vertex's parent is found among its near
  // vertices. true (OMPL's default, the reference): all of them sorted by cost, then motions
  // checked in that order up to the first valid one; false (the fast path): in distance order,
  // each checked only where it would lower the best cost so far. Both give the least-cost valid
  // parent, hence the same tree (motion checks are symmetric; tests/planner).
  bool delay_collision_checks = false;

  ValidationReport Validate() const;

  // The search's fields once (param_info.h); seed and bounds_W come from the caller's context
  // (the scenario's seed and arena, a case's own keys). Validate() checks these ranges,
  // that k_length and k_height are not both 0, and range_m's gap (0 or at least 0.01 m).
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit({.name = "variant",
              .unit = "",
              .doc = "naive (a straight segment) or RRT*, not "
                     "size-aware or size-aware"},
             &variant);
    a->Visit({.name = "max_iterations",
              .unit = "",
              .doc = "RRT* iterations (reproducible); 0: "
                     "none, the time limit ends the search",
              .min = 0,
              .max = 1e6},
             &max_iterations);
    a->Visit({.name = "time_limit_s",
              .unit = "s",
              .doc = "wall-clock limit of a search (a "
                     "safety net beside max_iterations)",
              .min = 0,
              .max = 3600,
              .min_exclusive = true},
             &time_limit_s);
    a->Visit({.name = "stop_at_first_solution",
              .unit = "",
              .doc = "end the search at the first "
                     "path found"},
             &stop_at_first_solution);
    a->Visit({.name = "safety_distance_m",
              .unit = "m",
              .doc = "size-aware: the free sphere "
                     "every waypoint needs (the paper's 0.5 m)",
              .min = 0,
              .max = 10},
             &safety_distance_m);
    a->Visit({.name = "k_length",
              .unit = "",
              .doc = "objective weight of the path length",
              .min = 0,
              .max = 1e6},
             &k_length);
    a->Visit({.name = "k_height",
              .unit = "",
              .doc = "objective weight of the waypoints' height "
                     "change from the goal's",
              .min = 0,
              .max = 1e6},
             &k_height);
    a->Visit({.name = "unknown_traversable",
              .unit = "",
              .doc = "unknown voxels may be planned "
                     "through (the map is built online)"},
             &unknown_traversable);
    a->Visit({.name = "range_m",
              .unit = "m",
              .doc = "RRT*'s step; 0: OMPL's choice (a fifth "
                     "of the volume's diagonal), else at least 0.01 m",
              .min = 0,
              .max = 1e4},
             &range_m);
    a->Visit({.name = "goal_tolerance_m",
              .unit = "m",
              .doc = "RRT* ends this close to the goal",
              .min = 0,
              .max = 100,
              .min_exclusive = true},
             &goal_tolerance_m);
    a->Visit({.name = "simplify",
              .unit = "",
              .doc = "shortcut RRT*'s path (OMPL's "
                     "PathSimplifier, never a worse cost)"},
             &simplify);
    a->Visit(
        {.name = "nearest_neighbors",
         .unit = "",
         .doc = "not in the paper: how RRT* finds near "
                "vertices (grid: the fast path; gnat: OMPL's, the reference; the same results)"},
        &nearest_neighbors);
    a->Visit({.name = "delay_collision_checks",
              .unit = "",
              .doc = "not in the paper: OMPL RRT*'s delayCC (true: near vertices sorted by cost "
                     "first, OMPL's default, the reference; false: the fast path; the same "
                     "results)"},
             &delay_collision_checks);
  }
};

template <>
struct EnumValues<NearestNeighbors> {
  static constexpr NearestNeighbors kAll[] = {NearestNeighbors::kGrid, NearestNeighbors::kGnat};
};

template <>
struct EnumValues<GlobalVariant> {
  static constexpr GlobalVariant kAll[] = {GlobalVariant::kNaive, GlobalVariant::kRrtStar,
                                           GlobalVariant::kRrtStarSizeAware};
};

// RRT* plans on a clearance grid over bounds_W (padded by the safety distance and two voxels) at
// the map's resolution, 9 bytes a cell: at most kMaxGridCells cells (about 180 MB), a choice
// (docs/hardening.md, "Global plans").
inline constexpr double kMaxGridCells = 2e7;
// The number of cells of that grid (as a double: it may not fit an integer).
double GridCells(const GlobalPlannerParams& p, double resolution_m);
// An error at "bounds" when the RRT* variants' grid at resolution_m has more than kMaxGridCells
// cells; none when it fits or for the naive planner (no grid).
ValidationReport CheckGridSize(const GlobalPlannerParams& p, double resolution_m);

// Which condition ended a search. kTimeLimit and kDeadline depend on the wall clock, kCancelled
// on the caller's timing: with those the path depends on the machine's speed.
enum class Termination {
  kNone,           // no search ran (the naive planner, or an endpoint refused before it)
  kIterations,     // max_iterations reached
  kFirstSolution,  // stop_at_first_solution and a path was found
  kTimeLimit,      // time_limit_s of wall-clock time
  kDeadline,       // the caller's PlanStop::deadline
  kCancelled,      // the caller's PlanStop::cancel
};
// "none", "iterations", "first_solution", "time_limit", "deadline", "cancelled"
const char* ToString(Termination t);

// A caller's own end to one search, on top of the parameters' (max_iterations, time_limit_s):
// a deadline on the steady clock and a flag that another thread may set to cancel. The search
// checks both before it starts and at every RRT* iteration; when one of them ends it, Plan()
// returns the best path found so far (kOk) or kNoPath, with ended_by saying which.
struct PlanStop {
  std::optional<std::chrono::steady_clock::time_point> deadline;
  const std::atomic<bool>* cancel = nullptr;  // not owned; outlives the Plan() call
};

struct GlobalPath {
  enum class Status { kOk, kNoPath } status = Status::kNoPath;
  std::string reason;                        // why there is no path (empty when kOk)
  std::vector<Eigen::Vector3d> waypoints_W;  // start first, goal last
  double cost = 0.0;                         // the objective, over all waypoints
  double length_m = 0.0;
  double planning_time_s = 0.0;  // wall-clock, for reporting only
  unsigned iterations = 0;       // RRT* iterations run
  Termination ended_by = Termination::kNone;
  bool ok() const { return status == Status::kOk; }
};

// k_length * length + k_height * sum_i |z_goal - z_i| of a polyline.
double PathCost(const std::vector<Eigen::Vector3d>& waypoints_W, double k_length, double k_height);
double PathLength(const std::vector<Eigen::Vector3d>& waypoints_W);

class GlobalPlanner {
 public:
  virtual ~GlobalPlanner() = default;
  GlobalPlanner(const GlobalPlanner&) = delete;
  GlobalPlanner& operator=(const GlobalPlanner&) = delete;

  // Plans from start to goal in `map` as it is now. Throws std::invalid_argument when start or
  // goal is non-finite or outside the bounds; an unreachable goal (inside an obstacle, no
  // connection found) is a kNoPath result, not an exception. Size-aware: a start closer than
  // safety_distance_m to an obstacle (a drone replanning mid-flight) is accepted, and the
  // segments leaving it need line of sight only; every other waypoint and segment keeps it.
  // `stop`: the caller's deadline or cancel flag (none by default).
  virtual GlobalPath Plan(const OccupancyMap& map, const Eigen::Vector3d& start_W,
                          const Eigen::Vector3d& goal_W, const PlanStop& stop) = 0;
  GlobalPath Plan(const OccupancyMap& map, const Eigen::Vector3d& start_W,
                  const Eigen::Vector3d& goal_W) {
    return Plan(map, start_W, goal_W, PlanStop{});
  }

  // Whether every segment of `waypoints_W` is still valid for this planner in `map` (used for
  // replanning when the map changes). The naive planner's path is always valid. As in Plan(),
  // a first waypoint closer than safety_distance_m to an obstacle needs only line of sight out.
  virtual bool PathValid(const OccupancyMap& map,
                         const std::vector<Eigen::Vector3d>& waypoints_W) const = 0;

  // Forgets every search structure (OMPL's Planner::clear); the next plan starts afresh.
  virtual void Clear() = 0;

  const GlobalPlannerParams& params() const { return params_; }

 protected:
  explicit GlobalPlanner(const GlobalPlannerParams& params) : params_(params) {}
  GlobalPlannerParams params_;
};

// Throws std::invalid_argument when params.Validate() fails.
std::unique_ptr<GlobalPlanner> MakeGlobalPlanner(const GlobalPlannerParams& params);

// Sets OMPL's process-wide seed the first time it is called; later calls do nothing (OMPL cannot
// reseed deterministically once it has made random generators). Returns the seed in force.
std::uint32_t SeedOmpl(std::uint32_t seed);

}  // namespace dwa3d
