// Map insertion: per-scan time of the fast insertion against OctoMap's insertPointCloud, on 50
// real OS0-32 frames (Embree emulator, the scenario's noise and dust) along a path through the
// wall arena and through the tunnel, in the same run. Each benchmark iteration inserts the 50
// scans into a fresh map, timing each InsertScan alone in thread CPU time (manual time: the
// reported time is per 50 scans); the counters give the per-scan median, p90 and max over all
// iterations, and the program ends with the median ratios. Also: the tree sync a reader pays after
// each fast scan, and BlockedBits for DWA-3D's 84^3-voxel box against a per-voxel tree search. The
// scenario's map parameters (a ray per return); BM_SideBySide also discretized. Run:
// build/bin/bench_map [--benchmark_min_time=2]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <map>
#include <string>
#include <vector>

#include "dwa3d/map/octree_access.h"
#include "real_scans.h"

namespace dwa3d {
namespace {

// Per-scan times are this thread's CPU time (CLOCK_THREAD_CPUTIME_ID): on a shared machine the
// wall clock also counts the time the thread waits for a core.
struct Clock {
  using duration = std::chrono::nanoseconds;
  using time_point = std::chrono::time_point<Clock, duration>;
  static time_point now() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return time_point(duration(std::int64_t{ts.tv_sec} * 1000000000 + ts.tv_nsec));
  }
};

const testing::RealScans& Scans(int scene) {
  static const testing::RealScans wall = testing::WallArenaScans(DWA3D_SOURCE_DIR, 50);
  static const testing::RealScans tunnel = testing::TunnelScans(DWA3D_SOURCE_DIR, 50);
  return scene == 0 ? wall : tunnel;
}
const char* SceneName(int scene) { return scene == 0 ? "wall_arena" : "tunnel"; }

std::map<std::string, double>& Medians() {  // "scene/variant" -> per-scan median, ms
  static std::map<std::string, double> m;
  return m;
}

double Percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

void Report(benchmark::State& state, int scene, const char* variant,
            const std::vector<double>& per_scan_s, std::size_t voxels) {
  const double median_ms = 1e3 * Percentile(per_scan_s, 0.5);
  state.counters["median_ms"] = median_ms;
  state.counters["p90_ms"] = 1e3 * Percentile(per_scan_s, 0.9);
  state.counters["max_ms"] = 1e3 * Percentile(per_scan_s, 1.0);
  state.counters["voxels"] = static_cast<double>(voxels);
  state.SetLabel(std::string(SceneName(scene)) + " " + variant);
  Medians()[std::string(SceneName(scene)) + "/" + variant] = median_ms;
}

// OccupancyMap::InsertScan with either backend (kOctomap also mirrors the grid's bits); the fast
// one with its walks eight at a time (wide:1, where the CPU has AVX-512F) or two at a time.
void BM_InsertScan(benchmark::State& state) {
  const int scene = static_cast<int>(state.range(0));
  const bool fast = state.range(1) == 0;
  const bool wide = state.range(2) != 0;
  const testing::RealScans& scans = Scans(scene);
  OccupancyMapParams p = scans.map;
  p.insertion = fast ? MapInsertion::kFast : MapInsertion::kOctomap;
  std::vector<double> per_scan_s;
  std::size_t voxels = 0;
  for (auto _ : state) {
    OccupancyMap map(p);
    internal::OcTreeAccess::SetWideWalks(map, wide);
    double total_s = 0.0;
    for (std::size_t i = 0; i < scans.X_WS.size(); ++i) {
      const auto t0 = Clock::now();
      benchmark::DoNotOptimize(map.InsertScan(scans.points_S[i], scans.X_WS[i]));
      const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
      per_scan_s.push_back(dt);
      total_s += dt;
    }
    voxels = map.KnownVoxelCount();
    state.SetIterationTime(total_s);
  }
  // (Without AVX-512F both fast variants walk two at a time.)
  Report(state, scene, !fast ? "octomap_backend" : (wide ? "fast" : "fast_two_at_a_time"),
         per_scan_s, voxels);
}
BENCHMARK(BM_InsertScan)
    ->Args({0, 0, 1})
    ->Args({1, 0, 1})
    ->Args({0, 0, 0})
    ->Args({1, 0, 0})
    ->Args({0, 1, 1})
    ->Args({1, 1, 1})
    ->ArgNames({"scene", "octomap", "wide"})
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

// The present code path, bare: the cloud to W as InsertScan does, OcTree::insertPointCloud.
void BM_OctomapInsertPointCloud(benchmark::State& state) {
  const int scene = static_cast<int>(state.range(0));
  const testing::RealScans& scans = Scans(scene);
  const OccupancyMapParams& p = scans.map;
  std::vector<double> per_scan_s;
  std::size_t nodes = 0;
  for (auto _ : state) {
    octomap::OcTree tree(p.resolution_m);
    tree.setProbHit(p.prob_hit);
    tree.setProbMiss(p.prob_miss);
    tree.setClampingThresMin(p.clamp_min);
    tree.setClampingThresMax(p.clamp_max);
    tree.setOccupancyThres(p.occupancy_threshold);
    double total_s = 0.0;
    for (std::size_t i = 0; i < scans.X_WS.size(); ++i) {
      const auto t0 = Clock::now();
      const Eigen::Isometry3d& X_WS = scans.X_WS[i];
      octomap::Pointcloud cloud;
      cloud.reserve(scans.points_S[i].size());
      for (const Eigen::Vector3f& p_S : scans.points_S[i]) {
        const Eigen::Vector3d p_W = X_WS * p_S.cast<double>();
        cloud.push_back(static_cast<float>(p_W.x()), static_cast<float>(p_W.y()),
                        static_cast<float>(p_W.z()));
      }
      const Eigen::Vector3d o = X_WS.translation();
      tree.insertPointCloud(cloud,
                            octomap::point3d(static_cast<float>(o.x()), static_cast<float>(o.y()),
                                             static_cast<float>(o.z())),
                            p.max_range_m, false, p.discretize);
      const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
      per_scan_s.push_back(dt);
      total_s += dt;
    }
    nodes = tree.size();
    state.SetIterationTime(total_s);
  }
  Report(state, scene, "octomap", per_scan_s, nodes);
  state.counters.erase("voxels");
  state.counters["tree_nodes"] = static_cast<double>(nodes);
}
BENCHMARK(BM_OctomapInsertPointCloud)
    ->ArgsProduct({{0, 1}})
    ->ArgNames({"scene"})
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

// Both side by side, scan by scan (fast, then OctoMap's insertPointCloud on its own tree, the
// same scan): on a shared machine both see the same load. Counters: each one's per-scan median
// and the median of the per-scan ratios.
void BM_SideBySide(benchmark::State& state) {
  const int scene = static_cast<int>(state.range(0));
  const testing::RealScans& scans = Scans(scene);
  OccupancyMapParams p = scans.map;
  p.discretize = state.range(1) != 0;
  std::vector<double> fast_s, octo_s, ratio;
  for (auto _ : state) {
    OccupancyMap map(p);
    octomap::OcTree tree(p.resolution_m);
    tree.setProbHit(p.prob_hit);
    tree.setProbMiss(p.prob_miss);
    tree.setClampingThresMin(p.clamp_min);
    tree.setClampingThresMax(p.clamp_max);
    tree.setOccupancyThres(p.occupancy_threshold);
    double total_s = 0.0;
    for (std::size_t i = 0; i < scans.X_WS.size(); ++i) {
      const auto t0 = Clock::now();
      benchmark::DoNotOptimize(map.InsertScan(scans.points_S[i], scans.X_WS[i]));
      const auto t1 = Clock::now();
      const Eigen::Isometry3d& X_WS = scans.X_WS[i];
      octomap::Pointcloud cloud;
      cloud.reserve(scans.points_S[i].size());
      for (const Eigen::Vector3f& p_S : scans.points_S[i]) {
        const Eigen::Vector3d p_W = X_WS * p_S.cast<double>();
        cloud.push_back(static_cast<float>(p_W.x()), static_cast<float>(p_W.y()),
                        static_cast<float>(p_W.z()));
      }
      const Eigen::Vector3d o = X_WS.translation();
      tree.insertPointCloud(cloud,
                            octomap::point3d(static_cast<float>(o.x()), static_cast<float>(o.y()),
                                             static_cast<float>(o.z())),
                            p.max_range_m, false, p.discretize);
      const auto t2 = Clock::now();
      fast_s.push_back(std::chrono::duration<double>(t1 - t0).count());
      octo_s.push_back(std::chrono::duration<double>(t2 - t1).count());
      ratio.push_back(octo_s.back() / fast_s.back());
      total_s += fast_s.back();
    }
    state.SetIterationTime(total_s);
  }
  state.counters["fast_median_ms"] = 1e3 * Percentile(fast_s, 0.5);
  state.counters["octomap_median_ms"] = 1e3 * Percentile(octo_s, 0.5);
  state.counters["ratio_median"] = Percentile(ratio, 0.5);
  const std::string model = p.discretize ? "discretized" : "a ray per return";
  state.SetLabel(std::string(SceneName(scene)) + " fast | OctoMap, scan by scan, " + model);
  const std::string key =
      std::string(SceneName(scene)) + (p.discretize ? "/discretized_" : "/") + "side_by_side_";
  Medians()[key + "fast"] = 1e3 * Percentile(fast_s, 0.5);
  Medians()[key + "octomap"] = 1e3 * Percentile(octo_s, 0.5);
  Medians()[key + "ratio"] = Percentile(ratio, 0.5);
}
BENCHMARK(BM_SideBySide)
    ->ArgsProduct({{0, 1}, {0, 1}})
    ->ArgNames({"scene", "discretize"})
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

// What a reader of the tree pays after each fast scan: InsertScan then tree() (the sync).
void BM_FastInsertThenSync(benchmark::State& state) {
  const int scene = static_cast<int>(state.range(0));
  const testing::RealScans& scans = Scans(scene);
  std::vector<double> per_scan_s, sync_s;
  for (auto _ : state) {
    OccupancyMap map(scans.map);
    double total_s = 0.0;
    for (std::size_t i = 0; i < scans.X_WS.size(); ++i) {
      const auto t0 = Clock::now();
      map.InsertScan(scans.points_S[i], scans.X_WS[i]);
      const auto t1 = Clock::now();
      benchmark::DoNotOptimize(&internal::SyncedTree(map));
      const auto t2 = Clock::now();
      per_scan_s.push_back(std::chrono::duration<double>(t2 - t0).count());
      sync_s.push_back(std::chrono::duration<double>(t2 - t1).count());
      total_s += per_scan_s.back();
    }
    state.SetIterationTime(total_s);
  }
  Report(state, scene, "fast+sync", per_scan_s, 0);
  state.counters.erase("voxels");
  state.counters["sync_median_ms"] = 1e3 * Percentile(sync_s, 0.5);
  state.counters["sync_max_ms"] = 1e3 * Percentile(sync_s, 1.0);
}
BENCHMARK(BM_FastInsertThenSync)
    ->ArgsProduct({{0, 1}})
    ->ArgNames({"scene"})
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

// BlockedBits for an 84^3 box around the last pose (grid words) against the reference reading
// (one tree search per voxel, as the accessor's first implementation did).
void BM_BlockedBits(benchmark::State& state) {
  const int scene = static_cast<int>(state.range(0));
  const bool reference = state.range(1) != 0;
  const testing::RealScans& scans = Scans(scene);
  OccupancyMap map(scans.map);
  for (std::size_t i = 0; i < scans.X_WS.size(); ++i)
    map.InsertScan(scans.points_S[i], scans.X_WS[i]);
  const octomap::OcTree& tree = internal::SyncedTree(map);
  const Eigen::Vector3d c = scans.X_WS.back().translation();
  const octomap::OcTreeKey k = tree.coordToKey(c.x(), c.y(), c.z());
  const octomap::OcTreeKey lo(static_cast<octomap::key_type>(k[0] - 42),
                              static_cast<octomap::key_type>(k[1] - 42),
                              static_cast<octomap::key_type>(k[2] - 42));
  std::vector<std::uint64_t> bits;
  for (auto _ : state) {
    if (reference) {
      bits.assign((84 * 84 * 84 + 63) / 64, 0);
      std::size_t i = 0;
      for (int z = 0; z < 84; ++z)
        for (int y = 0; y < 84; ++y)
          for (int x = 0; x < 84; ++x, ++i) {
            const octomap::OcTreeNode* n =
                tree.search(octomap::OcTreeKey(static_cast<octomap::key_type>(lo[0] + x),
                                               static_cast<octomap::key_type>(lo[1] + y),
                                               static_cast<octomap::key_type>(lo[2] + z)));
            if (n == nullptr || tree.isNodeOccupied(n)) bits[i / 64] |= 1ull << (i % 64);
          }
    } else {
      map.BlockedBits(lo, {84, 84, 84}, /*unknown_is_obstacle=*/true, &bits);
    }
    benchmark::DoNotOptimize(bits.data());
  }
  state.SetLabel(std::string(SceneName(scene)) + (reference ? " tree search" : " grid words"));
}
BENCHMARK(BM_BlockedBits)
    ->ArgsProduct({{0, 1}, {0, 1}})
    ->ArgNames({"scene", "reference"})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace dwa3d

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  auto& m = dwa3d::Medians();
  for (const char* scene : {"wall_arena", "tunnel"}) {
    const std::string s = scene;
    if (m.count(s + "/side_by_side_fast")) {
      std::printf(
          "%-10s scan by scan: fast %.3f ms, OctoMap %.3f ms per scan (medians), ratio %.1f\n",
          scene, m[s + "/side_by_side_fast"], m[s + "/side_by_side_octomap"],
          m[s + "/side_by_side_ratio"]);
    }
    if (!m.count(s + "/fast")) continue;
    std::printf("%-10s per-scan median: fast %.3f ms", scene, m[s + "/fast"]);
    if (m.count(s + "/octomap")) {
      std::printf(", OctoMap insertPointCloud %.3f ms (x%.1f)", m[s + "/octomap"],
                  m[s + "/octomap"] / m[s + "/fast"]);
    }
    if (m.count(s + "/octomap_backend")) {
      std::printf(", kOctomap backend %.3f ms (x%.1f)", m[s + "/octomap_backend"],
                  m[s + "/octomap_backend"] / m[s + "/fast"]);
    }
    if (m.count(s + "/fast_two_at_a_time")) {
      std::printf(", walks two at a time %.3f ms (x%.2f)", m[s + "/fast_two_at_a_time"],
                  m[s + "/fast_two_at_a_time"] / m[s + "/fast"]);
    }
    std::printf("\n");
  }
  return 0;
}
