// One DWA-3D planning cycle at the paper's Table parameters in a 6 x 6 x 3 m room with obstacles,
// the map built from simulated LiDAR points. Reports the per-cycle median and p99 (one cycle per
// repetition), and candidates and rays per cycle as counters; with and without the swept-body
// check (Dwa3dParams::swept_check).
//
//   build/bin/bench_dwa3d --benchmark_repetitions=200   (the default below)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

#include "dwa3d/local/dwa3d.h"
#include "support/box_scene.h"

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
      map.insertScan(cloud.points_S, cloud.X_WS);
    }
  }
};

double Percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double idx = q * static_cast<double>(v.size() - 1);
  const size_t i = static_cast<size_t>(idx);
  const double f = idx - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

void BM_Dwa3dCycle(benchmark::State& state) {
  static const Fixture fixture;
  dwa3d::Dwa3dParams params =
      state.range(0) ? dwa3d::Dwa3dParams::Vertical() : dwa3d::Dwa3dParams::Lateral();
  params.swept_check = state.range(1) != 0;
  const dwa3d::Dwa3dPlanner planner(params);
  const dwa3d::Pose pose{{0.0, 0.0, 1.2}, 0.1};  // where the first scan was taken
  const dwa3d::Twist current{0.15, 0.0, 0.0};    // mid-range: the full 5 x 5 x 9 window
  const Vector3d goal(2.5, 0.2, 1.2);
  dwa3d::Decision d;
  for (auto _ : state) {
    d = planner.plan(pose, current, goal, fixture.map);
    benchmark::DoNotOptimize(d);
  }
  state.counters["candidates"] = static_cast<double>(d.candidates);
  state.counters["rays"] = static_cast<double>(d.rays_cast);
  state.counters["admissible"] = static_cast<double>(d.admissible);
}

BENCHMARK(BM_Dwa3dCycle)
    ->ArgNames({"vertical", "swept"})
    ->ArgsProduct({{0, 1}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(200)
    ->ComputeStatistics("p99", [](const std::vector<double>& v) { return Percentile(v, 0.99); })
    ->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
