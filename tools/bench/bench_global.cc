// Global planning: time to a first solution and path cost after 1 s, for the wall and the narrow
// gaps maps (tests/data/global), each RRT* variant. Seeds 1, 2, ... across iterations.
// BM_Plan3000: one plan of 3000 RRT* iterations (the scenarios' budget) with each nearest-
// neighbour structure (third argument: 0 the grid, the fast path; 1 OMPL's GNAT, the reference)
// and each parent search (fourth: 0 the fast path, 1 OMPL's delayed collision checks, the
// reference), the same plans side by side in one run.
//
//   build/bin/bench_global
#include <benchmark/benchmark.h>

#include <filesystem>

#include "case_io.h"

namespace {

const std::filesystem::path kCases =
    std::filesystem::path(DWA3D_SOURCE_DIR) / "tests" / "data" / "global";

const char* const kMaps[] = {"wall.json", "narrow_gaps.json"};
const dwa3d::GlobalVariant kVariants[] = {dwa3d::GlobalVariant::kRrtStar,
                                          dwa3d::GlobalVariant::kRrtStarSizeAware};

// One plan per iteration (seeds 1, 2, ...) with the budget `configure` sets; the counters are
// means over the iterations.
template <class Configure>
void Run(benchmark::State& state, Configure configure) {
  dwa3d::io::GlobalCase c = dwa3d::io::LoadGlobalCase(kCases / kMaps[state.range(0)]);
  const dwa3d::OccupancyMap map = dwa3d::io::BuildCaseMap(c.map);
  c.planner.variant = kVariants[state.range(1)];
  configure(state, &c.planner);
  double cost = 0, iterations = 0, solved = 0;
  std::uint32_t seed = 0;
  for (auto _ : state) {
    c.planner.seed = ++seed;
    const dwa3d::GlobalPath path =
        dwa3d::MakeGlobalPlanner(c.planner)->Plan(map, c.start_W, c.goal_W);
    state.SetIterationTime(path.planning_time_s);
    cost += path.cost;
    iterations += path.iterations;
    solved += path.ok() ? 1 : 0;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["cost"] = cost / n;
  state.counters["rrt_iterations"] = iterations / n;
  state.counters["solved"] = solved / n;
  state.SetLabel(std::string(kMaps[state.range(0)]) + " " + dwa3d::ToString(c.planner.variant) +
                 " " + dwa3d::ToString(c.planner.nearest_neighbors) +
                 (c.planner.delay_collision_checks ? " delayed_checks" : ""));
}

void BM_TimeToFirstSolution(benchmark::State& s) {
  Run(s, [](benchmark::State&, dwa3d::GlobalPlannerParams* p) {
    p->max_iterations = 0;
    p->time_limit_s = 10.0;
    p->stop_at_first_solution = true;
  });
}
void BM_CostAfter1s(benchmark::State& s) {
  Run(s, [](benchmark::State&, dwa3d::GlobalPlannerParams* p) {
    p->max_iterations = 0;
    p->time_limit_s = 1.0;
    p->stop_at_first_solution = false;
  });
}
void BM_Plan3000(benchmark::State& s) {
  Run(s, [](benchmark::State& state, dwa3d::GlobalPlannerParams* p) {
    p->nearest_neighbors =
        state.range(2) ? dwa3d::NearestNeighbors::kGnat : dwa3d::NearestNeighbors::kGrid;
    p->delay_collision_checks = state.range(3) != 0;
    p->max_iterations = 3000;
    p->time_limit_s = 30.0;
    p->k_height = 5.0;
  });
}

BENCHMARK(BM_Plan3000)
    ->ArgsProduct({{0, 1}, {0, 1}, {0, 1}, {0, 1}})
    ->UseManualTime()
    ->Iterations(10)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TimeToFirstSolution)
    ->ArgsProduct({{0, 1}, {0, 1}})
    ->UseManualTime()
    ->Iterations(20)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CostAfter1s)
    ->ArgsProduct({{0, 1}, {0, 1}})
    ->UseManualTime()
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
