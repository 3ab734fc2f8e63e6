// One DWA-3D planning cycle at the paper's Table parameters in a 6 x 6 x 3 m room with obstacles,
// the map built from simulated LiDAR points. Reports the per-cycle median and p99 (one cycle per
// repetition), and candidates and rays per cycle as counters.
//
//   build/bin/bench_dwa3d --benchmark_repetitions=200   (the default below)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "dwa3d/local/dwa3d.h"

namespace {

using Eigen::Vector3d;

struct Box {
  Vector3d lo, hi;
};

// Room 6 x 6 x 3 m (walls, floor, ceiling) with a wall, a pillar and a box near the drone.
const std::vector<Box> kObstacles = {
    {{1.2, -0.8, 0.0}, {1.5, 0.7, 1.0}},     // wall ahead, 1 m high (the paper's wall scenario)
    {{0.3, 1.0, 0.0}, {0.7, 1.4, 3.0}},      // pillar to the left
    {{-1.5, -1.6, 0.0}, {-0.7, -0.8, 0.6}},  // low box behind right
};

// Distance along a ray to the first surface of the room or an obstacle (slab test).
double RayToScene(const Vector3d& o, const Vector3d& d) {
  double best = 1e9;
  auto slab = [&](const Box& b, bool inside) {
    double t0 = -1e9, t1 = 1e9;
    for (int i = 0; i < 3; ++i) {
      if (std::abs(d[i]) < 1e-12) {
        if (o[i] < b.lo[i] || o[i] > b.hi[i]) return;
        continue;
      }
      double a = (b.lo[i] - o[i]) / d[i], c = (b.hi[i] - o[i]) / d[i];
      if (a > c) std::swap(a, c);
      t0 = std::max(t0, a);
      t1 = std::min(t1, c);
    }
    if (inside) {
      best = std::min(best, t1);  // leaving the room through a wall
    } else if (t0 <= t1 && t0 > 0) {
      best = std::min(best, t0);
    }
  };
  slab({{-3, -3, 0}, {3, 3, 3}}, true);
  for (const Box& b : kObstacles) slab(b, false);
  return best;
}

// A 32 x 1024 OS0-like scan (+-45 deg) from the sensor pose, in the sensor frame.
std::vector<Eigen::Vector3f> Scan(const Vector3d& sensor_W) {
  std::vector<Eigen::Vector3f> pts;
  for (int ring = 0; ring < 32; ++ring) {
    const double el = (45.0 - 90.0 * ring / 31.0) * M_PI / 180.0;
    for (int col = 0; col < 1024; ++col) {
      const double az = 2 * M_PI * col / 1024.0;
      const Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      const double t = RayToScene(sensor_W, d);
      if (t < 50) pts.push_back((d * t).cast<float>());
    }
  }
  return pts;
}

struct Fixture {
  dwa3d::OccupancyMap map;
  Fixture() {
    for (const Vector3d& s :
         {Vector3d(0, 0, 1.2), Vector3d(-1.5, 1.5, 1.0), Vector3d(1.8, -1.8, 1.5),
          Vector3d(-2.0, -2.0, 2.0), Vector3d(2.0, 2.0, 0.8)}) {
      Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
      X_WS.translation() = s;
      map.insertScan(Scan(s), X_WS);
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
  const dwa3d::Dwa3dPlanner planner(state.range(0) ? dwa3d::Dwa3dParams::Vertical()
                                                   : dwa3d::Dwa3dParams::Lateral());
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
    ->ArgName("vertical")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(200)
    ->ComputeStatistics("p99", [](const std::vector<double>& v) { return Percentile(v, 0.99); })
    ->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
