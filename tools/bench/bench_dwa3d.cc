// One DWA-3D planning cycle at the paper's Table parameters in a 6 x 6 x 3 m room with obstacles,
// the map built from simulated LiDAR points. Reports the per-cycle median and p99 (one cycle per
// repetition), and candidates and rays per cycle as counters; both presets, with and without the
// swept-body check (Dwa3dParams::swept_check), with both cast backends (Dwa3dParams::
// cast_backend: 0 dense, 1 octomap, the reference) in the same run. BM_DenseRefresh times the
// dense backend's map mirror alone (OccupancyMap::BlockedBits over DenseCastBox), which
// BM_Dwa3dCycle/backend:0 includes; the speed-up is the ratio of the cycle medians.
//
//   build/bin/bench_dwa3d   (200 repetitions of one cycle each, the default below)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <ctime>
#include <vector>

#include "dwa3d/local/dwa3d.h"
#include "dwa3d/map/blocked_grid.h"
#include "dwa3d/test/box_scene.h"

namespace {

using Eigen::Vector3d;

// Room 6 x 6 x 3 m (walls, floor, ceiling) with a wall, a pillar and a box near the drone; the
// map is built from five 32 x 1024 scans taken around the room.
struct Fixture {
  dwa3d::OccupancyMap map;
  Fixture() {
    dwa3d::testing::BoxScene scene;
    scene.obstacles = {
        {{1.2, -0.8, 0.0}, {1.5, 0.7, 1.0}},     // wall ahead, 1 m high (the wall scenario)
        {{0.3, 1.0, 0.0}, {0.7, 1.4, 3.0}},      // pillar to the left
        {{-1.5, -1.6, 0.0}, {-0.7, -0.8, 0.6}},  // low box behind right
    };
    for (const Vector3d& s :
         {Vector3d(0, 0, 1.2), Vector3d(-1.5, 1.5, 1.0), Vector3d(1.8, -1.8, 1.5),
          Vector3d(-2.0, -2.0, 2.0), Vector3d(2.0, 2.0, 0.8)}) {
      const dwa3d::PointCloud cloud = scene.scan(dwa3d::testing::PoseXYZYaw(s, 0.0));
      map.InsertScan(cloud.points_S, cloud.X_WS);
    }
  }
};

// CPU time of this thread (the machine is shared: wall time counts the neighbours' load).
double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double Percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double idx = q * static_cast<double>(v.size() - 1);
  const size_t i = static_cast<size_t>(idx);
  const double f = idx - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

const dwa3d::Pose kPose{{0.0, 0.0, 1.2}, 0.1};  // where the first scan was taken
const dwa3d::Twist kCurrent{0.15, 0.0, 0.0};    // mid-range: the full 5 x 5 x 9 window

void BM_Dwa3dCycle(benchmark::State& state) {
  static const Fixture fixture;
  dwa3d::Dwa3dParams params =
      state.range(0) ? dwa3d::Dwa3dParams::Vertical() : dwa3d::Dwa3dParams::Lateral();
  params.swept_check = state.range(1) != 0;
  params.cast_backend = state.range(2) ? dwa3d::CastBackend::kOctomap : dwa3d::CastBackend::kDense;
  const dwa3d::Dwa3dPlanner planner(params);
  const dwa3d::Pose pose = kPose;
  const dwa3d::Twist current = kCurrent;
  const Vector3d goal(2.5, 0.2, 1.2);
  dwa3d::Decision d;
  // The dense backend's refresh, timed apart in each repetition (untimed for the cycle), in CPU
  // time like the CPU column: the cycle's CPU time less this is the dense casting itself.
  Vector3d lo, hi;
  dwa3d::DenseCastBox(pose, current, params, fixture.map.resolution(), &lo, &hi);
  dwa3d::BlockedGrid grid;
  double refresh_s = 0.0;
  for (auto _ : state) {
    if (params.cast_backend == dwa3d::CastBackend::kDense) {
      state.PauseTiming();
      const double t0 = ThreadCpuSeconds();
      grid.Refresh(fixture.map, lo, hi, params.unknown_is_obstacle);
      refresh_s += ThreadCpuSeconds() - t0;
      state.ResumeTiming();
    }
    d = planner.Plan(pose, current, goal, fixture.map);
    benchmark::DoNotOptimize(d);
  }
  if (params.cast_backend == dwa3d::CastBackend::kDense) {
    state.counters["refresh_ms"] = 1e3 * refresh_s;  // one iteration per repetition
  }
  state.counters["candidates"] = static_cast<double>(d.candidates);
  state.counters["rays"] = static_cast<double>(d.rays_cast);
  state.counters["admissible"] = static_cast<double>(d.admissible);
}

BENCHMARK(BM_Dwa3dCycle)
    ->ArgNames({"vertical", "swept", "backend"})
    ->ArgsProduct({{0, 1}, {0, 1}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(200)
    ->ComputeStatistics("p99", [](const std::vector<double>& v) { return Percentile(v, 0.99); })
    ->ReportAggregatesOnly(true);

// The dense backend's refresh alone: the box Plan() mirrors, through BlockedBits.
void BM_DenseRefresh(benchmark::State& state) {
  static const Fixture fixture;
  dwa3d::Dwa3dParams params;
  params.swept_check = state.range(0) != 0;
  Vector3d lo, hi;
  dwa3d::DenseCastBox(kPose, kCurrent, params, fixture.map.resolution(), &lo, &hi);
  dwa3d::BlockedGrid grid;
  for (auto _ : state) {
    grid.Refresh(fixture.map, lo, hi, params.unknown_is_obstacle);
    benchmark::DoNotOptimize(grid);
  }
  state.counters["voxels"] = static_cast<double>(grid.size()[0]) * grid.size()[1] * grid.size()[2];
}

BENCHMARK(BM_DenseRefresh)
    ->ArgNames({"swept"})
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(50)
    ->ComputeStatistics("p99", [](const std::vector<double>& v) { return Percentile(v, 0.99); })
    ->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
