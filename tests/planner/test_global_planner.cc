// Global planners on small maps: wall, narrow gap, ring, unreachable goal, bounds, safety, the
// height term, and OMPL-style conformance (solve, clear, solve again; time budget).
#include <gtest/gtest.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/datastructures/NearestNeighborsGNATNoThreadSafety.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <random>
#include <thread>

#include "case_io.h"
#include "dwa3d/global/global_planner.h"
#include "dwa3d/map/octree_access.h"
#include "dwa3d/navigator.h"
#include "global/grid_nearest.h"
#include "global/length_height_objective.h"

namespace dwa3d {
namespace {

namespace fs = std::filesystem;
const fs::path kCases = fs::path(DWA3D_SOURCE_DIR) / "tests" / "data" / "global";

struct Loaded {
  io::GlobalCase c;
  OccupancyMap map;
};

Loaded Load(const std::string& name, GlobalVariant v) {
  io::GlobalCase c = io::LoadGlobalCase(kCases / name);
  c.planner.variant = v;
  OccupancyMap map = io::BuildCaseMap(c.map);
  return {std::move(c), std::move(map)};
}

std::vector<Eigen::Vector3d> OccupiedCentres(const OccupancyMap& map) {
  std::vector<Eigen::Vector3d> out;
  const auto& tree = internal::SyncedTree(map);
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (tree.isNodeOccupied(*it)) out.emplace_back(it.getX(), it.getY(), it.getZ());
  }
  return out;
}

// Samples every segment 1 cm apart.
template <typename F>
void ForEachSample(const std::vector<Eigen::Vector3d>& w, F f) {
  for (std::size_t i = 1; i < w.size(); ++i) {
    const int n = std::max(1, static_cast<int>(std::ceil((w[i] - w[i - 1]).norm() / 0.01)));
    for (int k = 0; k <= n; ++k) f(w[i - 1] + (w[i] - w[i - 1]) * (static_cast<double>(k) / n));
  }
}

double MinClearance(const std::vector<Eigen::Vector3d>& w,
                    const std::vector<Eigen::Vector3d>& occ) {
  double best = 1e9;
  ForEachSample(w, [&](const Eigen::Vector3d& p) {
    for (const auto& o : occ) best = std::min(best, (p - o).norm());
  });
  return best;
}

bool CrossesOccupied(const std::vector<Eigen::Vector3d>& w, const OccupancyMap& map) {
  bool hit = false;
  ForEachSample(
      w, [&](const Eigen::Vector3d& p) { hit = hit || map.occupancy(p) == Occupancy::kOccupied; });
  return hit;
}

void ExpectEndpoints(const GlobalPath& path, const io::GlobalCase& c) {
  ASSERT_GE(path.waypoints_W.size(), 2u);
  EXPECT_EQ(path.waypoints_W.front(), c.start_W);
  EXPECT_EQ(path.waypoints_W.back(), c.goal_W);
  EXPECT_NEAR(path.length_m, PathLength(path.waypoints_W), 1e-9);
  EXPECT_NEAR(path.cost, PathCost(path.waypoints_W, c.planner.k_length, c.planner.k_height), 1e-9);
}

TEST(GlobalPlanner, VariantNames) {
  GlobalVariant v;
  EXPECT_TRUE(ParseGlobalVariant("rrt_star_size_aware", &v));
  EXPECT_EQ(v, GlobalVariant::kRrtStarSizeAware);
  EXPECT_FALSE(ParseGlobalVariant("rrt", &v));
  EXPECT_STREQ(ToString(GlobalVariant::kNaive), "naive");
}

TEST(GlobalPlanner, PathCostFormula) {
  const std::vector<Eigen::Vector3d> w = {{0, 0, 0}, {1, 0, 1}, {2, 0, 2}};
  EXPECT_NEAR(PathLength(w), 2 * std::sqrt(2.0), 1e-12);
  // 2 * 2 sqrt 2 + 3 * (|2 - 0| + |2 - 1| + 0)
  EXPECT_NEAR(PathCost(w, 2.0, 3.0), 4 * std::sqrt(2.0) + 9.0, 1e-12);
}

// The objective RRT* minimizes, on random states: k_length times the space's own distance() plus
// k_height |z_goal - z| of the end state, bit for bit (its distance skips the virtual calls).
TEST(GlobalPlanner, ObjectiveIsLengthAndHeightBitForBit) {
  namespace ob = ompl::base;
  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  space->setBounds(-50.0, 50.0);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  std::mt19937_64 rng(2512);
  std::uniform_real_distribution<double> u(-50.0, 50.0), k(0.0, 10.0);
  ob::State* a = space->allocState();
  ob::State* b = space->allocState();
  for (int trial = 0; trial < 20000; ++trial) {
    const double k_length = k(rng), k_height = trial % 4 == 0 ? 0.0 : k(rng), z_goal = u(rng);
    const internal::LengthHeightObjective objective(si, k_length, k_height, z_goal);
    for (ob::State* s : {a, b}) {
      double* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
      for (int i = 0; i < 3; ++i) v[i] = trial % 5 == 0 ? std::round(u(rng)) : u(rng);
    }
    const double z_b = b->as<ob::RealVectorStateSpace::StateType>()->values[2];
    const double height = k_height * std::abs(z_goal - z_b);
    ASSERT_EQ(objective.motionCost(a, b).value(), k_length * si->distance(a, b) + height)
        << "trial " << trial;
    ASSERT_EQ(objective.motionCostHeuristic(a, b).value(), k_length * si->distance(a, b));
    ASSERT_EQ(objective.stateCost(b).value(), height);
  }
  space->freeState(a);
  space->freeState(b);
}

TEST(GlobalPlanner, NaiveIsTheStraightSegment) {
  auto [c, map] = Load("wall.json", GlobalVariant::kNaive);
  const auto planner = MakeGlobalPlanner(c.planner);
  const GlobalPath path = planner->Plan(map, c.start_W, c.goal_W);
  ASSERT_TRUE(path.ok());
  ASSERT_EQ(path.waypoints_W.size(), 2u);
  ExpectEndpoints(path, c);
  EXPECT_TRUE(CrossesOccupied(path.waypoints_W, map));  // straight through the wall: DWA's job
  EXPECT_TRUE(planner->PathValid(map, path.waypoints_W));
}

TEST(GlobalPlanner, RrtStarAvoidsTheWall) {
  for (GlobalVariant v : {GlobalVariant::kRrtStar, GlobalVariant::kRrtStarSizeAware}) {
    auto [c, map] = Load("wall.json", v);
    const auto planner = MakeGlobalPlanner(c.planner);
    const GlobalPath path = planner->Plan(map, c.start_W, c.goal_W);
    ASSERT_TRUE(path.ok()) << ToString(v) << ": " << path.reason;
    ExpectEndpoints(path, c);
    EXPECT_FALSE(CrossesOccupied(path.waypoints_W, map)) << ToString(v);
    EXPECT_TRUE(planner->PathValid(map, path.waypoints_W)) << ToString(v);
    EXPECT_EQ(path.iterations, 3000u);
  }
}

// A plan depends on its seed only, not on the plans made before it in the process: every RNG
// the search and the simplifier draw from is seeded from the plan's seed (a batch of runs in one
// process, bench_loop's two modes).
TEST(GlobalPlanner, APlanDoesNotDependOnEarlierPlansInTheProcess) {
  for (GlobalVariant v : {GlobalVariant::kRrtStar, GlobalVariant::kRrtStarSizeAware}) {
    auto [c, map] = Load("wall.json", v);
    c.planner.seed = 11;
    const GlobalPath first = MakeGlobalPlanner(c.planner)->Plan(map, c.start_W, c.goal_W);
    ASSERT_TRUE(first.ok()) << first.reason;
    for (std::uint32_t other : {12u, 13u}) {
      GlobalPlannerParams q = c.planner;
      q.seed = other;
      ASSERT_TRUE(MakeGlobalPlanner(q)->Plan(map, c.start_W, c.goal_W).ok());
    }
    const GlobalPath again = MakeGlobalPlanner(c.planner)->Plan(map, c.start_W, c.goal_W);
    EXPECT_EQ(again.waypoints_W, first.waypoints_W) << ToString(v);
    EXPECT_EQ(again.iterations, first.iterations) << ToString(v);
  }
}

// RRT* ends within goal_tolerance_m of the goal; the path ends at the goal itself, and that end
// state is replaced, not kept as a waypoint a few centimetres before the goal. A drone flying at
// 0.3 m/s turns on a 0.38 m circle and orbited such a waypoint (3.6 cm before the goal, seed 5 of
// the moving-obstacle scenes) without ever coming within the navigator's 0.3 m of it.
TEST(GlobalPlanner, NoWaypointWithinTheGoalToleranceBeforeTheGoal) {
  for (GlobalVariant v : {GlobalVariant::kRrtStar, GlobalVariant::kRrtStarSizeAware}) {
    for (std::uint32_t seed = 1; seed <= 10; ++seed) {  // size-aware seed 9 kept one
      auto [c, map] = Load("wall.json", v);
      c.planner.seed = seed;
      const GlobalPath path = MakeGlobalPlanner(c.planner)->Plan(map, c.start_W, c.goal_W);
      ASSERT_TRUE(path.ok()) << path.reason;
      ExpectEndpoints(path, c);
      const auto& w = path.waypoints_W;
      for (std::size_t i = 0; i + 1 < w.size(); ++i) {
        EXPECT_GT((w[i] - c.goal_W).norm(), c.planner.goal_tolerance_m)
            << ToString(v) << " seed " << seed << " waypoint " << i << " of " << w.size();
      }
    }
  }
}

TEST(GlobalPlanner, SizeAwareKeepsSafetyDistanceAlongEverySegment) {
  for (const char* name : {"wall.json", "narrow_gap.json", "narrow_gaps.json"}) {
    for (std::uint32_t seed : {1u, 2u, 3u}) {
      auto [c, map] = Load(name, GlobalVariant::kRrtStarSizeAware);
      c.planner.seed = seed;
      const GlobalPath path = MakeGlobalPlanner(c.planner)->Plan(map, c.start_W, c.goal_W);
      ASSERT_TRUE(path.ok()) << name << " seed " << seed << ": " << path.reason;
      EXPECT_GE(MinClearance(path.waypoints_W, OccupiedCentres(map)), c.planner.safety_distance_m)
          << name << " seed " << seed;
    }
  }
}

// A start closer to an obstacle than the safety distance (a drone replanning mid-flight) is valid,
// and a motion leaving it is relaxed to line of sight for its first safety_distance_m only: the
// rest keeps the safety sphere, in plans and in validity checks (whose start is the path's first
// waypoint). Relaxing the whole motion let faster_hall seed 2 fly a straight path 0.41 m from a
// column with a 0.5 m safety distance.
TEST(GlobalPlanner, OnlyTheFirstSafetyDistanceLeavingACloseStartIsRelaxed) {
  auto [c, map] = Load("wall.json", GlobalVariant::kRrtStarSizeAware);  // safety 0.3 m
  const Eigen::Vector3d close(-0.4, 0.0, 0.5);  // 0.2 m from the wall's face at x = -0.2
  const auto planner = MakeGlobalPlanner(c.planner);
  EXPECT_FALSE(planner->PathValid(map, {close, Eigen::Vector3d(-0.4, 1.5, 0.5)}))
      << "along the wall at 0.2 m";
  EXPECT_TRUE(planner->PathValid(map, {close, Eigen::Vector3d(-1.5, 0.0, 0.5)})) << "away from it";
  const GlobalPath path = planner->Plan(map, close, c.goal_W);
  ASSERT_TRUE(path.ok()) << path.reason;
  const std::vector<Eigen::Vector3d> occupied = OccupiedCentres(map);
  ForEachSample(path.waypoints_W, [&](const Eigen::Vector3d& p) {
    if ((p - close).norm() < c.planner.safety_distance_m) return;
    double clearance = 1e9;
    for (const auto& o : occupied) clearance = std::min(clearance, (p - o).norm());
    EXPECT_GE(clearance, c.planner.safety_distance_m) << p.transpose();
  });
}

TEST(GlobalPlanner, SizeAwareNeverCrossesAGapNarrowerThanTwiceTheSafetyDistance) {
  // The slot at y in [-0.2, 0.2] is 0.4 m wide < 2 x 0.3 m; the other opening is 1.2 m wide.
  int not_aware_through_slot = 0;
  for (std::uint32_t seed : {1u, 2u, 3u, 4u}) {
    auto [c, map] = Load("narrow_gap.json", GlobalVariant::kRrtStarSizeAware);
    c.planner.seed = seed;
    GlobalPath path = MakeGlobalPlanner(c.planner)->Plan(map, c.start_W, c.goal_W);
    ASSERT_TRUE(path.ok()) << path.reason;
    ForEachSample(path.waypoints_W, [&](const Eigen::Vector3d& p) {
      if (std::abs(p.x()) <= 0.1) {
        EXPECT_GT(p.y(), 1.8) << "seed " << seed;
      }
    });
    c.planner.variant = GlobalVariant::kRrtStar;
    path = MakeGlobalPlanner(c.planner)->Plan(map, c.start_W, c.goal_W);
    ASSERT_TRUE(path.ok()) << path.reason;
    EXPECT_FALSE(CrossesOccupied(path.waypoints_W, map));
    bool through_slot = false;
    ForEachSample(path.waypoints_W, [&](const Eigen::Vector3d& p) {
      through_slot = through_slot || (std::abs(p.x()) <= 0.1 && std::abs(p.y()) < 0.2);
    });
    not_aware_through_slot += through_slot ? 1 : 0;
  }
  // The not-size-aware planner may take the slot: the shortest way, and it does here.
  EXPECT_GT(not_aware_through_slot, 0);
}

TEST(GlobalPlanner, ThroughTheRing) {
  auto [c, map] = Load("ring.json", GlobalVariant::kRrtStarSizeAware);
  c.planner.max_iterations = 10000;
  const GlobalPath path = MakeGlobalPlanner(c.planner)->Plan(map, c.start_W, c.goal_W);
  ASSERT_TRUE(path.ok()) << path.reason;
  ExpectEndpoints(path, c);
  EXPECT_GE(MinClearance(path.waypoints_W, OccupiedCentres(map)), 0.2);
  ForEachSample(path.waypoints_W, [&](const Eigen::Vector3d& p) {
    if (std::abs(p.x()) <= 0.1) {
      EXPECT_LT(std::hypot(p.y(), p.z() - 1.5), 0.5 - 0.2 + 0.05);
    }
  });
}

TEST(GlobalPlanner, GoalInsideAnObstacleIsNoPathPromptly) {
  for (GlobalVariant v :
       {GlobalVariant::kNaive, GlobalVariant::kRrtStar, GlobalVariant::kRrtStarSizeAware}) {
    auto [c, map] = Load("wall.json", v);
    const GlobalPath path = MakeGlobalPlanner(c.planner)->Plan(map, c.start_W, {-0.05, 0.05, 0.5});
    EXPECT_FALSE(path.ok()) << ToString(v);
    EXPECT_TRUE(path.waypoints_W.empty());
    EXPECT_FALSE(path.reason.empty());
    EXPECT_EQ(path.iterations, 0u) << "no search is run for an unreachable goal";
  }
}

TEST(GlobalPlanner, StartOutsideTheBoundsIsAClearError) {
  for (GlobalVariant v :
       {GlobalVariant::kNaive, GlobalVariant::kRrtStar, GlobalVariant::kRrtStarSizeAware}) {
    auto [c, map] = Load("wall.json", v);
    const auto planner = MakeGlobalPlanner(c.planner);
    try {
      planner->Plan(map, {-5.0, 0.0, 1.0}, c.goal_W);
      FAIL() << "expected std::invalid_argument";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("start (-5, 0, 1) is outside the planning bounds"),
                std::string::npos)
          << e.what();
    }
    EXPECT_THROW(planner->Plan(map, c.start_W, {0, 0, std::nan("")}), std::invalid_argument);
  }
}

TEST(GlobalPlanner, InvalidParamsAreRejected) {
  GlobalPlannerParams p;
  p.bounds_W = Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, -1, 1));
  EXPECT_THROW(MakeGlobalPlanner(p), std::invalid_argument);
  p = {};
  p.time_limit_s = 0;
  EXPECT_THROW(MakeGlobalPlanner(p), std::invalid_argument);
  p = {};
  p.k_length = p.k_height = 0;
  EXPECT_THROW(MakeGlobalPlanner(p), std::invalid_argument);
}

double MaxHeightDeviation(const GlobalPath& path, double z_goal) {
  double worst = 0;
  ForEachSample(path.waypoints_W, [&](const Eigen::Vector3d& p) {
    worst = std::max(worst, std::abs(p.z() - z_goal));
  });
  return worst;
}

TEST(GlobalPlanner, HeightTermKeepsThePathNearTheGoalHeight) {
  // The wall is 1 m high between start and goal at 0.7 m: going over is as short as going round.
  int over_without = 0;
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    auto [c, map] = Load("wall.json", GlobalVariant::kRrtStar);
    c.planner.seed = seed;
    c.planner.k_height = 0.0;
    const GlobalPath free_height = MakeGlobalPlanner(c.planner)->Plan(map, c.start_W, c.goal_W);
    c.planner.k_height = 20.0;
    const GlobalPath held = MakeGlobalPlanner(c.planner)->Plan(map, c.start_W, c.goal_W);
    ASSERT_TRUE(free_height.ok() && held.ok());
    EXPECT_LT(MaxHeightDeviation(held, c.goal_W.z()), 0.15) << "seed " << seed;
    over_without += MaxHeightDeviation(free_height, c.goal_W.z()) > 0.3 ? 1 : 0;
  }
  EXPECT_GT(over_without, 0) << "with k_height 0 the height is free to change";
}

TEST(GlobalPlanner, SolveClearSolveAgain) {
  for (GlobalVariant v :
       {GlobalVariant::kNaive, GlobalVariant::kRrtStar, GlobalVariant::kRrtStarSizeAware}) {
    auto [c, map] = Load("narrow_gaps.json", v);
    c.planner.max_iterations = 1500;
    const auto planner = MakeGlobalPlanner(c.planner);
    const GlobalPath first = planner->Plan(map, c.start_W, c.goal_W);
    planner->Clear();
    const GlobalPath second = planner->Plan(map, c.start_W, c.goal_W);
    ASSERT_TRUE(first.ok() && second.ok()) << ToString(v);
    ExpectEndpoints(second, c);
    EXPECT_TRUE(planner->PathValid(map, second.waypoints_W));
    // Solving again without clear also works (it starts afresh for the map as it is now).
    EXPECT_TRUE(planner->Plan(map, c.goal_W, c.start_W).ok()) << ToString(v);
  }
}

TEST(GlobalPlanner, TinyTimeBudgetIsHonoured) {
  for (GlobalVariant v : {GlobalVariant::kRrtStar, GlobalVariant::kRrtStarSizeAware}) {
    auto [c, map] = Load("narrow_gaps.json", v);
    c.planner.max_iterations = 0;  // time only
    c.planner.time_limit_s = 0.02;
    const auto planner = MakeGlobalPlanner(c.planner);
    const auto t0 = std::chrono::steady_clock::now();
    const GlobalPath path = planner->Plan(map, c.start_W, c.goal_W);
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // Without the budget nothing would end this search (no iteration limit); the slack is for a
    // loaded machine (a sanitized build, a busy CI runner), not for the planner.
    EXPECT_LT(elapsed, c.planner.time_limit_s + 1.0) << ToString(v);
    EXPECT_LT(path.planning_time_s, c.planner.time_limit_s + 1.0) << ToString(v);
    EXPECT_EQ(path.ended_by, Termination::kTimeLimit) << ToString(v);
  }
}

TEST(GlobalPlanner, SaysWhichConditionEndedTheSearch) {
  for (GlobalVariant v : {GlobalVariant::kRrtStar, GlobalVariant::kRrtStarSizeAware}) {
    auto [c, map] = Load("narrow_gaps.json", v);
    c.planner.max_iterations = 300;
    c.planner.time_limit_s = 600;  // a safety net only
    GlobalPath path = MakeGlobalPlanner(c.planner)->Plan(map, c.start_W, c.goal_W);
    EXPECT_EQ(path.ended_by, Termination::kIterations) << ToString(v);
    EXPECT_EQ(path.iterations, 300u);
    c.planner.max_iterations = 100000;
    c.planner.stop_at_first_solution = true;
    path = MakeGlobalPlanner(c.planner)->Plan(map, c.start_W, c.goal_W);
    ASSERT_TRUE(path.ok()) << ToString(v);
    EXPECT_EQ(path.ended_by, Termination::kFirstSolution) << ToString(v);
    EXPECT_LT(path.iterations, 100000u);
  }
  auto [c, map] = Load("narrow_gaps.json", GlobalVariant::kNaive);
  EXPECT_EQ(MakeGlobalPlanner(c.planner)->Plan(map, c.start_W, c.goal_W).ended_by,
            Termination::kNone);
  EXPECT_STREQ(ToString(Termination::kTimeLimit), "time_limit");
}

// PlanStop: the caller's deadline and cancel flag end the search and say so.
TEST(GlobalPlanner, TheCallerCanEndASearch) {
  for (GlobalVariant v : {GlobalVariant::kRrtStar, GlobalVariant::kRrtStarSizeAware}) {
    SCOPED_TRACE(ToString(v));
    auto [c, map] = Load("narrow_gaps.json", v);
    c.planner.max_iterations = 0;  // nothing of its own ends the search before the safety net
    c.planner.time_limit_s = 600;
    const auto planner = MakeGlobalPlanner(c.planner);
    std::atomic<bool> cancel{true};
    PlanStop stop;
    stop.cancel = &cancel;
    GlobalPath path = planner->Plan(map, c.start_W, c.goal_W, stop);
    EXPECT_EQ(path.ended_by, Termination::kCancelled);
    EXPECT_FALSE(path.ok());
    EXPECT_EQ(path.iterations, 0u);

    cancel = false;  // cancelled from another thread mid-search
    auto t0 = std::chrono::steady_clock::now();
    std::thread canceller([&cancel] {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      cancel = true;
    });
    path = planner->Plan(map, c.start_W, c.goal_W, stop);
    canceller.join();
    double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(path.ended_by, Termination::kCancelled);
    EXPECT_GT(path.iterations, 0u);
    EXPECT_LT(elapsed, 0.05 + 5.0);  // slack for a loaded machine, not for the planner

    PlanStop by_deadline;
    t0 = std::chrono::steady_clock::now();
    by_deadline.deadline = t0 + std::chrono::milliseconds(50);
    path = planner->Plan(map, c.start_W, c.goal_W, by_deadline);
    elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(path.ended_by, Termination::kDeadline);
    EXPECT_GT(path.iterations, 0u);
    EXPECT_LT(elapsed, 0.05 + 5.0);

    // A stop that never fires leaves the iteration budget in charge. (Two searches in one process
    // draw different OMPL random streams, so their paths cannot be compared here.)
    c.planner.max_iterations = 300;
    std::atomic<bool> never{false};
    PlanStop idle;
    idle.cancel = &never;
    idle.deadline = std::chrono::steady_clock::now() + std::chrono::hours(1);
    path = MakeGlobalPlanner(c.planner)->Plan(map, c.start_W, c.goal_W, idle);
    EXPECT_EQ(path.ended_by, Termination::kIterations);
    EXPECT_EQ(path.iterations, 300u);
  }
  EXPECT_STREQ(ToString(Termination::kDeadline), "deadline");
  EXPECT_STREQ(ToString(Termination::kCancelled), "cancelled");
}

TEST(GlobalPlanner, RefusesPlanningVolumesItCannotHold) {
  GlobalPlannerParams p;
  p.bounds_W = Eigen::AlignedBox3d(Eigen::Vector3d(-3, -3, 0), Eigen::Vector3d(1e308, 3, 3));
  ASSERT_FALSE(p.Validate().ok());
  EXPECT_EQ(p.Validate().errors[0].key, "bounds");
  EXPECT_THROW(MakeGlobalPlanner(p), std::invalid_argument);
  // Within +-1e4 m but 1000 x 1000 x 50 m at 0.1 m: 5e9 cells.
  p.bounds_W = Eigen::AlignedBox3d(Eigen::Vector3d(-500, -500, 0), Eigen::Vector3d(500, 500, 50));
  EXPECT_TRUE(p.Validate().ok());
  EXPECT_GT(GridCells(p, 0.1), 4e9);
  ASSERT_EQ(CheckGridSize(p, 0.1).errors.size(), 1u);
  EXPECT_EQ(CheckGridSize(p, 0.1).errors[0].key, "bounds");
  EXPECT_NE(CheckGridSize(p, 0.1).errors[0].reason.find("the planning grid would have"),
            std::string::npos);
  // The grid itself refuses it too (it used to overflow a float-to-int cast into one cell).
  OccupancyMap map;
  EXPECT_THROW(MakeGlobalPlanner(p)->Plan(map, {0, 0, 1}, {1, 0, 1}), std::invalid_argument);
  p.variant = GlobalVariant::kNaive;  // no grid
  EXPECT_TRUE(CheckGridSize(p, 0.1).ok());
  // The navigator refuses it at construction.
  NavigatorParams n;
  n.global.bounds_W = p.bounds_W;
  n.global.variant = GlobalVariant::kRrtStar;
  ASSERT_FALSE(n.Validate().ok());
  EXPECT_EQ(n.Validate().errors[0].key, "global.bounds");  // the member's key, nested
  for (const auto& [field, value] : {std::pair{"range_m", 1e-9}, std::pair{"time_limit_s", 1e300},
                                     std::pair{"safety_distance_m", 1e300}}) {
    GlobalPlannerParams q;
    if (std::string(field) == "range_m") q.range_m = value;
    if (std::string(field) == "time_limit_s") q.time_limit_s = value;
    if (std::string(field) == "safety_distance_m") q.safety_distance_m = value;
    const ValidationReport e = q.Validate();
    ASSERT_FALSE(e.ok()) << field;
    EXPECT_EQ(e.errors.front().key, field) << e.errors.front().ToString();
  }
}

TEST(GlobalPlanner, UnknownSpaceSwitch) {
  // Only a corridor is known free; with unknown not traversable the plan must stay inside it.
  io::CaseMap m;
  m.free_box_W =
      Eigen::AlignedBox3d(Eigen::Vector3d(-2.5, -0.5, 0.5), Eigen::Vector3d(2.5, 0.5, 1.5));
  const OccupancyMap map = io::BuildCaseMap(m);
  GlobalPlannerParams p;
  p.variant = GlobalVariant::kRrtStar;
  p.max_iterations = 2000;
  p.unknown_traversable = false;
  const GlobalPath inside = MakeGlobalPlanner(p)->Plan(map, {-2, 0, 1}, {2, 0, 1});
  ASSERT_TRUE(inside.ok()) << inside.reason;
  ForEachSample(inside.waypoints_W,
                [&](const Eigen::Vector3d& q) { EXPECT_EQ(map.occupancy(q), Occupancy::kFree); });
  EXPECT_FALSE(MakeGlobalPlanner(p)->Plan(map, {-2, 0, 1}, {2, 2, 1}).ok());  // goal unknown
  p.unknown_traversable = true;
  EXPECT_TRUE(MakeGlobalPlanner(p)->Plan(map, {-2, 0, 1}, {2, 2, 1}).ok());
}

// What GridNearestNeighbors needs of RRT*'s Motion: a `state`.
struct Item {
  ompl::base::State* state = nullptr;
};

// States of a RealVectorStateSpace(3) for Items, freed with it.
struct States {
  std::shared_ptr<ompl::base::RealVectorStateSpace> space =
      std::make_shared<ompl::base::RealVectorStateSpace>(3);
  std::vector<ompl::base::State*> made;
  States() = default;
  States(const States&) = delete;
  States& operator=(const States&) = delete;
  ~States() {
    for (ompl::base::State* s : made) space->freeState(s);
  }
  Item Make(const Eigen::Vector3d& p) {
    ompl::base::State* s = space->allocState();
    auto* values = s->as<ompl::base::RealVectorStateSpace::StateType>()->values;
    for (int i = 0; i < 3; ++i) values[i] = p[i];
    made.push_back(s);
    return Item{s};
  }
};

// The grid's answers against OMPL's GNAT, the structure RRT* uses by default, on random point
// sets: uniform in the bounds, on a plane (RRT*'s height samples), clustered, a few outside the
// bounds; queries anywhere, members included; k from 1 past the set's size.
TEST(GridNearestNeighbors, AnswersAreGnatsOnRandomSets) {
  namespace ob = ompl::base;
  States states;
  const auto& space = states.space;
  auto dist = [&space](Item* const& a, Item* const& b) {
    return space->distance(a->state, b->state);
  };
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  auto make = [&](const Eigen::Vector3d& p) { return states.Make(p); };
  // GNAT orders equal distances (points on earlier points) by where its tree stores them,
  // the grid by insertion: the same distances in the same order, and the same neighbours
  // but for the order within a tie and, where k cuts a tie (`cut`), which of it are kept.
  auto same = [&](Item query, const std::vector<Item*>& x, const std::vector<Item*>& y, bool cut) {
    if (x.size() != y.size()) return false;
    for (std::size_t i = 0; i < x.size();) {
      const double di = dist(&query, x[i]);
      std::size_t j = i;
      std::vector<Item*> tx, ty;
      for (; j < x.size() && dist(&query, x[j]) == di; ++j) {
        if (dist(&query, y[j]) != di) return false;
        tx.push_back(x[j]);
        ty.push_back(y[j]);
      }
      std::sort(tx.begin(), tx.end());
      std::sort(ty.begin(), ty.end());
      if (tx != ty && !(cut && j == x.size())) return false;
      i = j;
    }
    return true;
  };
  long compared = 0, ties = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Eigen::Vector3d lo(-10 * u01(rng), -5 * u01(rng), -u01(rng));
    const Eigen::Vector3d size(0.5 + 20 * u01(rng), 0.5 + 10 * u01(rng), 0.2 + 4 * u01(rng));
    const Eigen::AlignedBox3d bounds(lo, lo + size);
    auto in_bounds = [&] {
      return Eigen::Vector3d(lo + size.cwiseProduct(Eigen::Vector3d(u01(rng), u01(rng), u01(rng))));
    };
    const int n = 1 + static_cast<int>(u01(rng) * (trial % 3 == 0 ? 40 : 3000));
    const double plane_z = lo.z() + size.z() * u01(rng);
    std::vector<Item> items;
    items.reserve(static_cast<std::size_t>(n) + 200);
    for (int i = 0; i < n; ++i) {
      Eigen::Vector3d p = in_bounds();
      const double kind = u01(rng);
      if (kind < 0.4) p.z() = plane_z;
      if (kind > 0.95) p += (u01(rng) - 0.5) * 4.0 * size;  // some outside the bounds
      if (kind > 0.75 && kind <= 0.8 && !items.empty()) {   // on an earlier point: equal distances
        const double* q = items[static_cast<std::size_t>(u01(rng) * items.size())]
                              .state->as<ob::RealVectorStateSpace::StateType>()
                              ->values;
        p = Eigen::Vector3d(q[0], q[1], q[2]);
      }
      if (kind > 0.8 && kind <= 0.95 && !items.empty()) {  // near an earlier point
        const double* q = items[static_cast<std::size_t>(u01(rng) * items.size())]
                              .state->as<ob::RealVectorStateSpace::StateType>()
                              ->values;
        p = Eigen::Vector3d(q[0], q[1], q[2]) + 1e-3 * Eigen::Vector3d(u01(rng), u01(rng), 0);
      }
      items.push_back(make(p));
    }
    internal::GridNearestNeighbors<Item*> grid(bounds);
    ompl::NearestNeighborsGNATNoThreadSafety<Item*> gnat;
    grid.setDistanceFunction(dist);
    gnat.setDistanceFunction(dist);
    std::vector<Item*> a, b;
    for (int i = 0; i < n; ++i) {
      grid.add(&items[static_cast<std::size_t>(i)]);
      gnat.add(&items[static_cast<std::size_t>(i)]);
      if (i % 7 != 0 && i + 1 != n) continue;  // query as the set grows, as RRT* does
      for (int q = 0; q < 4; ++q) {
        Item query = q == 0 ? items[static_cast<std::size_t>(u01(rng) * (i + 1))]
                            : make(q == 3 ? Eigen::Vector3d(in_bounds() + (u01(rng) - 0.5) * size)
                                          : in_bounds());
        const std::size_t k = 1 + static_cast<std::size_t>(u01(rng) * (q == 2 ? i + 3 : 40));
        grid.nearestK(&query, k, a);
        gnat.nearestK(&query, k, b);
        ASSERT_TRUE(same(query, a, b, true))
            << "trial " << trial << " size " << i + 1 << " k " << k;
        ties += a != b;
        ASSERT_EQ(dist(&query, grid.nearest(&query)), dist(&query, gnat.nearest(&query)))
            << "trial " << trial;
        const double r = u01(rng) * 0.3 * size.norm();
        grid.nearestR(&query, r, a);
        gnat.nearestR(&query, r, b);
        ASSERT_TRUE(same(query, a, b, false)) << "trial " << trial << " radius " << r;
        ++compared;
      }
    }
    ASSERT_EQ(grid.size(), gnat.size());
    // Removal, as RRT*'s tree pruning does it.
    for (int i = 0; i < n; i += 5) {
      ASSERT_EQ(grid.remove(&items[static_cast<std::size_t>(i)]),
                gnat.remove(&items[static_cast<std::size_t>(i)]));
    }
    Item query = make(in_bounds());
    grid.nearestK(&query, 10, a);
    gnat.nearestK(&query, 10, b);
    ASSERT_TRUE(same(query, a, b, true)) << "trial " << trial << " after removals";
    grid.list(a);
    gnat.list(b);
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    EXPECT_EQ(a, b);
  }
  EXPECT_GT(compared, 10000);
  EXPECT_GT(ties, 0);  // the order within a tie was exercised
}

// The neighbours' sort is std::sort's, ties (equal distances) by index, on random lists of
// every size around the radix sort's threshold, with many equal distances and bytes in common.
// The k-nearest search over every point at once (RRT*'s large k; eight points at a time in AVX-512
// registers and two at a time) against the shells' search: the same neighbours in the same order,
// ties by insertion too, on random sets with points on points, near points, points outside the
// bounds or far away, queries on points, sets in a sliver.
TEST(GridNearestNeighbors, SearchOverAllPointsIsTheShellsSearch) {
  namespace ob = ompl::base;
  States states;
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  auto make = [&](const Eigen::Vector3d& p) { return states.Make(p); };
  long compared = 0;
  for (int trial = 0; trial < 80; ++trial) {
    const Eigen::Vector3d lo(-10 * u01(rng), -5 * u01(rng), -u01(rng));
    // Every fifth set in a sliver (distances a few micrometres apart), else a few metres.
    const double extent = trial % 5 == 4 ? 1e-5 : 1.0;
    const Eigen::Vector3d size =
        extent * Eigen::Vector3d(0.5 + 20 * u01(rng), 0.5 + 10 * u01(rng), 0.2 + 4 * u01(rng));
    const Eigen::AlignedBox3d bounds(lo, lo + size);
    auto in_bounds = [&] {
      return Eigen::Vector3d(lo + size.cwiseProduct(Eigen::Vector3d(u01(rng), u01(rng), u01(rng))));
    };
    const int n = 1 + static_cast<int>(u01(rng) * (trial % 4 == 0 ? 60 : 2500));
    std::vector<Item> items;
    items.reserve(static_cast<std::size_t>(n) + 100);
    for (int i = 0; i < n; ++i) {
      Eigen::Vector3d p = in_bounds();
      const double kind = u01(rng);
      if (kind > 0.95) p += (u01(rng) - 0.5) * 4.0 * size;  // outside the bounds
      // Every seventh set has one point 10 km away: the rest bunched in the lowest buckets.
      if (trial % 7 == 3 && i == n / 2) p.x() += 1e4;
      if (kind > 0.7 && kind <= 0.95 && !items.empty()) {  // on or near an earlier point
        const double* q = items[static_cast<std::size_t>(u01(rng) * items.size())]
                              .state->as<ob::RealVectorStateSpace::StateType>()
                              ->values;
        p = Eigen::Vector3d(q[0], q[1], q[2]);
        if (kind > 0.85) p.x() += 1e-9 * u01(rng);
      }
      items.push_back(make(p));
    }
    internal::GridNearestNeighbors<Item*> all(bounds), narrow(bounds), shells(bounds);
    narrow.wide = false;  // SearchAll two points at a time (SSE2), as on a CPU without AVX-512
    shells.search_all = false;
    std::vector<Item*> a, a2, b;
    for (int i = 0; i < n; ++i) {
      all.add(&items[static_cast<std::size_t>(i)]);
      narrow.add(&items[static_cast<std::size_t>(i)]);
      shells.add(&items[static_cast<std::size_t>(i)]);
      if (i % 5 != 0 && i + 1 != n) continue;
      for (int q = 0; q < 3; ++q) {
        Item query = q == 0 ? items[static_cast<std::size_t>(u01(rng) * (i + 1))]
                            : make(q == 2 ? Eigen::Vector3d(in_bounds() + (u01(rng) - 0.5) * size)
                                          : in_bounds());
        // From an eighth of the set (where the search over all points starts) to past its size.
        const std::size_t k = 1 + static_cast<std::size_t>((0.1 + 1.1 * u01(rng)) * (i + 1));
        all.nearestK(&query, k, a);
        narrow.nearestK(&query, k, a2);
        shells.nearestK(&query, k, b);
        ASSERT_EQ(a, b) << "trial " << trial << " size " << i + 1 << " k " << k;
        ASSERT_EQ(a2, b) << "trial " << trial << " size " << i + 1 << " k " << k;
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 10000);
}

TEST(GridNearestNeighbors, SortByDistanceIsStdSort) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<std::pair<double, int>> v, expected, scratch;
  for (int trial = 0; trial < 400; ++trial) {
    const int n = trial < 200 ? trial : static_cast<int>(u01(rng) * 3000);
    const int distinct = 1 + static_cast<int>(u01(rng) * n);  // few: many ties
    const double scale = std::pow(10.0, 4.0 * u01(rng) - 2.0);
    std::vector<double> values;
    for (int i = 0; i < distinct; ++i) values.push_back(scale * u01(rng));
    v.clear();
    for (int i = 0; i < n; ++i) {
      const double d = values[static_cast<std::size_t>(u01(rng) * distinct)];
      v.emplace_back(trial % 5 == 0 ? std::sqrt(d) : d, static_cast<int>(u01(rng) * 4 * n));
    }
    if (trial % 7 == 0 && n > 0) v[0].first = 0.0;
    expected = v;
    std::sort(expected.begin(), expected.end());
    internal::SortByDistance(&v, &scratch);
    ASSERT_EQ(v, expected) << "trial " << trial << " n " << n;
  }
}

// A random planning problem: a map of voxel boxes in random bounds, random endpoints, seed,
// budget, objective, range and RRT* variant (by trial).
struct RandomPlan {
  GlobalPlannerParams p;
  OccupancyMap map;
  Eigen::Vector3d start, goal;
};
RandomPlan MakeRandomPlan(int trial, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto u01 = [&] { return u(*rng); };
  GlobalPlannerParams p;
  p.variant = trial % 2 ? GlobalVariant::kRrtStarSizeAware : GlobalVariant::kRrtStar;
  p.seed = static_cast<std::uint32_t>(trial + 1);
  p.max_iterations = 400 + static_cast<int>(u01() * 1200);
  p.time_limit_s = 30.0;
  p.safety_distance_m = 0.2 + 0.3 * u01();
  p.k_height = trial % 3 == 0 ? 0.0 : 5.0 * u01();
  p.range_m = trial % 4 == 0 ? 0.0 : 0.3 + u01();
  const Eigen::Vector3d size(3 + 6 * u01(), 2 + 4 * u01(), 1.5 + 2 * u01());
  p.bounds_W = Eigen::AlignedBox3d(-0.5 * size.cwiseProduct(Eigen::Vector3d(1, 1, 0)),
                                   0.5 * size.cwiseProduct(Eigen::Vector3d(1, 1, 2)));
  io::CaseMap m;
  for (int box = 0; box < 1 + trial % 4; ++box) {
    const Eigen::Vector3d c(size.x() * (u01() - 0.5) * 0.5, size.y() * (u01() - 0.5),
                            size.z() * u01());
    const Eigen::Vector3d half(0.05 + 0.3 * u01(), 0.2 + 0.8 * u01(), 0.2 + u01());
    for (double x = c.x() - half.x(); x <= c.x() + half.x(); x += 0.1) {
      for (double y = c.y() - half.y(); y <= c.y() + half.y(); y += 0.1) {
        for (double z = std::max(0.05, c.z() - half.z()); z <= c.z() + half.z(); z += 0.1) {
          m.occupied_W.emplace_back(x, y, z);
        }
      }
    }
  }
  const Eigen::Vector3d start(-0.42 * size.x(), size.y() * (u01() - 0.5) * 0.6,
                              0.3 + size.z() * 0.5 * u01());
  const Eigen::Vector3d goal(0.42 * size.x(), size.y() * (u01() - 0.5) * 0.6,
                             0.3 + size.z() * 0.5 * u01());
  return {p, io::BuildCaseMap(m), start, goal};
}

// Plans of the same problem with two settings: the same waypoints, bit for bit, the same
// iterations and cost.
void ExpectSamePlans(const RandomPlan& r, const GlobalPlannerParams& a,
                     const GlobalPlannerParams& b, int trial, int* solved) {
  const GlobalPath pa = MakeGlobalPlanner(a)->Plan(r.map, r.start, r.goal);
  const GlobalPath pb = MakeGlobalPlanner(b)->Plan(r.map, r.start, r.goal);
  ASSERT_EQ(pa.status, pb.status) << "trial " << trial << ": " << pa.reason;
  EXPECT_EQ(pa.waypoints_W, pb.waypoints_W) << "trial " << trial;
  EXPECT_EQ(pa.iterations, pb.iterations) << "trial " << trial;
  EXPECT_EQ(pa.cost, pb.cost) << "trial " << trial;
  *solved += pa.ok();
}

// ExpectSamePlans on `trials` random problems (MakeRandomPlan from `seed`), the two settings
// made by set(&params, false) and set(&params, true); returns how many were solved.
int SolvedWithSamePlans(std::uint64_t seed, int trials, void (*set)(GlobalPlannerParams*, bool)) {
  std::mt19937_64 rng(seed);
  int solved = 0;
  for (int trial = 0; trial < trials; ++trial) {
    const RandomPlan r = MakeRandomPlan(trial, &rng);
    GlobalPlannerParams a = r.p, b = r.p;
    set(&a, false);
    set(&b, true);
    ExpectSamePlans(r, a, b, trial, &solved);
  }
  return solved;
}

// The whole plan with the grid against the plan with OMPL's GNAT, on random problems.
TEST(GridNearestNeighbors, PlansAreTheSameAsWithGnatOnRandomMaps) {
  const int solved = SolvedWithSamePlans(11, 16, [](GlobalPlannerParams* p, bool gnat) {
    p->nearest_neighbors = gnat ? NearestNeighbors::kGnat : NearestNeighbors::kGrid;
  });
  EXPECT_GE(solved, 12);
}

// RRT*'s parent search with OMPL's delayed checks (sorted by cost) against the fast path (checked
// in distance order where the cost improves), on random problems: the same plans. Either finds
// the least-cost parent with a valid motion; the rewiring reuses the parent search's answers for
// the motions asked the other way, which the symmetric motion check makes the same.
TEST(GlobalPlanner, DelayedCollisionChecksChangeNothingOnRandomMaps) {
  const int solved = SolvedWithSamePlans(
      23, 40, [](GlobalPlannerParams* p, bool delayed) { p->delay_collision_checks = delayed; });
  EXPECT_GE(solved, 30);
  EXPECT_FALSE(GlobalPlannerParams().delay_collision_checks);
}

TEST(GridNearestNeighbors, BackendNames) {
  EXPECT_STREQ(ToString(NearestNeighbors::kGrid), "grid");
  EXPECT_STREQ(ToString(NearestNeighbors::kGnat), "gnat");
  EXPECT_EQ(GlobalPlannerParams().nearest_neighbors, NearestNeighbors::kGrid);
}

}  // namespace
}  // namespace dwa3d
