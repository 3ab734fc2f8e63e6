// Offscreen rendering speed: milliseconds per 1280 x 720 frame (EGL; Mesa llvmpipe on CPU-only
// machines) of a scenario's world as a run sees it after `--time` simulated seconds, from the
// chase and top cameras, with every overlay, without the voxel overlay, and with none. The
// wall-clock time per frame is the figure (llvmpipe renders on its own threads).
// Run: build/bin/bench_render [--scenario scenarios/warehouse.yaml] [--time 20]
#include <benchmark/benchmark.h>

#include <cstring>
#include <filesystem>
#include <iostream>

#include "dwa3d/sim/atomic_file.h"
#include "dwa3d/sim/mujoco_handle.h"
#include "dwa3d/sim/render/run_renderer.h"
#include "dwa3d/sim/world/world_builder.h"

namespace dwa3d::sim::render {
namespace {

namespace fs = std::filesystem;

// Keeps the state and the full overlays of the run's last look.
class Capture : public run::RunObserver {
 public:
  double NextTime_s() const override { return std::numeric_limits<double>::infinity(); }
  void Observe(const run::RunView& view) override {
    if (!(view.events & run::kEventEnd)) return;
    overlays = OverlaysOf(view, OverlayToggles{});
    data = MakeData(*view.model);
    mj_copyData(data.get(), view.model, view.data);
  }
  Overlays overlays;
  DataPtr data;
};

struct Fixture {
  ModelPtr model;
  Capture capture;
  std::unique_ptr<EglContext> gl;
  std::unique_ptr<Renderer> renderer;
};

Fixture* g_fixture = nullptr;

void BM_Frame(benchmark::State& state, const char* camera, int overlays) {
  Fixture& f = *g_fixture;
  Overlays o;
  if (overlays >= 1) {
    o = f.capture.overlays;
    if (overlays == 1) o.voxels.clear();
  }
  for (auto _ : state) {
    RgbImage image = f.renderer->Render(*f.capture.data, camera, 1280, 720, o);
    benchmark::DoNotOptimize(image.rgb.data());
  }
  state.counters["voxels"] = static_cast<double>(o.voxels.size());
  state.counters["overlay_geoms"] = static_cast<double>(o.geom_count());
}

}  // namespace
}  // namespace dwa3d::sim::render

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  using namespace dwa3d::sim;
  fs::path scenario_file = fs::path(DWA3D_SOURCE_DIR) / "scenarios" / "warehouse.yaml";
  double time_s = 20.0;
  std::vector<char*> rest = {argv[0]};
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--scenario") == 0 && i + 1 < argc) {
      scenario_file = argv[++i];
    } else if (std::strcmp(argv[i], "--time") == 0 && i + 1 < argc) {
      time_s = std::stod(argv[++i]);
    } else {
      rest.push_back(argv[i]);
    }
  }
  int rest_argc = static_cast<int>(rest.size());
  benchmark::Initialize(&rest_argc, rest.data());

  render::Fixture fixture;
  world::Scenario scenario = world::LoadScenario(scenario_file);
  scenario.time_limit_s = time_s;
  const fs::path dir = fs::temp_directory_path() / ("bench_render_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path world_file = dir / "world.xml";
  WriteFileAtomically(world_file,
                      world::BuildWorldMjcf(
                          scenario, fs::path(DWA3D_SOURCE_DIR) / "models" / "hexarotor_f550.xml"));
  run::Simulation sim(world::ToSimulationConfig(scenario, world_file));
  sim.Run(&fixture.capture);
  fixture.model = LoadModelFile(world_file);
  fs::remove_all(dir);
  try {
    fixture.gl = render::EglContext::Create();
  } catch (const render::RenderUnavailable& e) {
    std::cerr << "bench_render: " << e.what() << "\n";
    return 1;
  }
  fixture.renderer = std::make_unique<render::Renderer>(*fixture.model, *fixture.gl);
  std::cout << "scenario " << scenario.name << " at t = " << time_s << " s; GL "
            << fixture.gl->info().renderer << " (" << fixture.gl->info().platform << ")\n";
  render::g_fixture = &fixture;
  for (const char* camera : {"chase", "top"}) {
    for (int overlays : {2, 1, 0}) {
      const std::string name = std::string("Frame1280x720/") + camera + "/" +
                               (overlays == 2   ? "all_overlays"
                                : overlays == 1 ? "overlays_without_voxels"
                                                : "no_overlays");
      benchmark::RegisterBenchmark(name.c_str(), render::BM_Frame, camera, overlays)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime()
          ->MinTime(2.0);
    }
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
