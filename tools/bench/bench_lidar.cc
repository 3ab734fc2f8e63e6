// OS0-32 emulator speed: one 32 x 1024 frame on one thread, Embree against mj_ray per ray on the
// same scene, for a furnished room and a tunnel mesh of a few thousand triangles; and the cost of
// motion distortion and of moving-body updates; and a frame's range-noise draws (two per ray) from
// the sensors' generator against std::mt19937_64 (the same numbers). Run: build/bin/bench_lidar
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <optional>
#include <random>
#include <vector>

#include "dwa3d/sim/mujoco_handle.h"
#include "dwa3d/sim/sensors/embree_scene.h"
#include "dwa3d/sim/sensors/faults.h"
#include "dwa3d/sim/sensors/lidar.h"
#include "scene_models.h"

namespace dwa3d::sim::sensors {
namespace {

struct Scene {
  ModelPtr model;
  DataPtr data;
  std::unique_ptr<EmbreeScene> embree;
  SensorMotion motion;
};

Scene MakeScene(int which) {
  Scene s;
  s.model =
      LoadModelString(which == 0 ? testing::Mjcf(testing::FurnishedRoom()) : testing::TunnelMjcf());
  s.data = MakeData(*s.model);
  mj_forward(s.model.get(), s.data.get());
  s.embree = std::make_unique<EmbreeScene>(*s.model);
  s.embree->Update(*s.data);
  s.motion.X_WS.translation() =
      which == 0 ? Eigen::Vector3d(0.5, 0.3, 1.4) : Eigen::Vector3d(2.0, 0.5, -0.5);
  s.motion.v_W = Eigen::Vector3d(3.0, 0.0, 0.5);  // a fast, turning flight for the distortion
  s.motion.w_W = Eigen::Vector3d(0.2, 0.1, 2.0);
  return s;
}

const char* Name(int which) { return which == 0 ? "room" : "tunnel"; }

void ReportFrame(benchmark::State& state, std::int64_t rays_per_frame) {
  state.SetItemsProcessed(state.iterations() * rays_per_frame);
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_EmbreeFrame(benchmark::State& state) {
  const Scene s = MakeScene(static_cast<int>(state.range(0)));
  Os0Config config;
  config.motion_distortion = state.range(1) != 0;
  const LidarEmulator lidar(config, 1);
  size_t points = 0;
  for (auto _ : state) {
    auto frame = lidar.Scan(*s.embree, s.motion, 0.0);
    points = frame->points.size();
    benchmark::DoNotOptimize(frame);
  }
  state.SetLabel(std::string(Name(static_cast<int>(state.range(0)))) +
                 (config.motion_distortion ? " distortion on" : " distortion off") + ", " +
                 std::to_string(points) + " points");
  ReportFrame(state, 32 * 1024);
}
BENCHMARK(BM_EmbreeFrame)
    ->ArgsProduct({{0, 1}, {0, 1}})
    ->ArgNames({"scene", "distortion"})
    ->Unit(benchmark::kMillisecond);

// A frame's 32 x 1024 rays through Embree only: one rtcIntersect1 per ray (arg 0, the way the
// emulator cast before) or one rtcIntersect16 packet per 16 rings of a column (arg 1, as now).
void BM_EmbreeRays(benchmark::State& state) {
  const Scene s = MakeScene(static_cast<int>(state.range(0)));
  const bool packets = state.range(1) != 0;
  const LidarEmulator lidar(Os0Config{}, 1);
  std::vector<Eigen::Vector3d> dirs_W;
  for (int c = 0; c < 1024; ++c) {
    for (int r = 0; r < 32; ++r)
      dirs_W.push_back(s.motion.X_WS.linear() * lidar.BeamDirection_S(r, c));
  }
  const Eigen::Vector3d o = s.motion.X_WS.translation();
  std::vector<std::optional<SceneHit>> hits(dirs_W.size());
  for (auto _ : state) {
    if (packets) {
      for (std::size_t i = 0; i < dirs_W.size(); i += EmbreeScene::kPacketSize) {
        s.embree->CastPacket(o, &dirs_W[i], EmbreeScene::kPacketSize, 0.0, 100.0, &hits[i]);
      }
    } else {
      for (std::size_t i = 0; i < dirs_W.size(); ++i)
        hits[i] = s.embree->Cast(o, dirs_W[i], 0.0, 100.0);
    }
    benchmark::DoNotOptimize(hits.data());
  }
  state.SetLabel(std::string(Name(static_cast<int>(state.range(0)))) +
                 (packets ? ", packets of 16" : ", single rays"));
  ReportFrame(state, 32 * 1024);
}
BENCHMARK(BM_EmbreeRays)
    ->ArgsProduct({{0, 1}, {0, 1}})
    ->ArgNames({"scene", "packets"})
    ->Unit(benchmark::kMillisecond);

// The same rays through MuJoCo's mj_ray, one call per ray (what a LiDAR built on mj_ray costs).
void BM_MjRayFrame(benchmark::State& state) {
  const Scene s = MakeScene(static_cast<int>(state.range(0)));
  const LidarEmulator lidar(Os0Config{}, 1);
  std::vector<Eigen::Vector3d> dirs_W;
  for (int c = 0; c < 1024; ++c) {
    for (int r = 0; r < 32; ++r) {
      dirs_W.push_back(s.motion.X_WS.linear() * lidar.BeamDirection_S(r, c));
    }
  }
  const Eigen::Vector3d o = s.motion.X_WS.translation();
  for (auto _ : state) {
    int hits = 0;
    for (const Eigen::Vector3d& d : dirs_W) {
      int geom = -1;
      hits += mj_ray(s.model.get(), s.data.get(), o.data(), d.data(), nullptr, 1, -1, &geom) >= 0;
    }
    benchmark::DoNotOptimize(hits);
  }
  state.SetLabel(Name(static_cast<int>(state.range(0))));
  ReportFrame(state, 32 * 1024);
}
BENCHMARK(BM_MjRayFrame)->Arg(0)->Arg(1)->ArgName("scene")->Unit(benchmark::kMillisecond);

// Moving one body and recommitting the top level, as done before every scan.
void BM_SceneUpdate(benchmark::State& state) {
  Scene s = MakeScene(0);
  for (auto _ : state) {
    s.data->qpos[0] += 1e-6;
    mj_kinematics(s.model.get(), s.data.get());
    s.embree->Update(*s.data);
  }
}
BENCHMARK(BM_SceneUpdate)->Unit(benchmark::kMicrosecond);

// 32 x 1024 range-noise deviates from a freshly seeded stream (as each frame does), from
// Mt19937_64 (0) or from std::mt19937_64 (1), Box-Muller as StandardNormal takes it.
void BM_FrameNoiseDraws(benchmark::State& state) {
  constexpr int kRays = 32 * 1024;
  double sum = 0.0;
  std::uint64_t seed = 1;
  auto normal = [](auto& rng) {
    const double u1 = 1.0 - static_cast<double>(rng() >> 11) * 0x1.0p-53;
    const double u2 = static_cast<double>(rng() >> 11) * 0x1.0p-53;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  };
  for (auto _ : state) {
    if (state.range(0) == 0) {
      Mt19937_64 rng(++seed);
      for (int i = 0; i < kRays; ++i) sum += normal(rng);
    } else {
      std::mt19937_64 rng(++seed);
      for (int i = 0; i < kRays; ++i) sum += normal(rng);
    }
  }
  benchmark::DoNotOptimize(sum);
  state.SetLabel(state.range(0) == 0 ? "Mt19937_64" : "std::mt19937_64");
}
BENCHMARK(BM_FrameNoiseDraws)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace dwa3d::sim::sensors

BENCHMARK_MAIN();
