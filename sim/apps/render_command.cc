// dwa3d-sim render SCENARIO.yaml --camera top --out frame.png [--time t] [--width W --height H]
//                   [--set key=value]... [--no-overlays]
// One frame of a scenario's world: at --time 0 (the default) its start, otherwise its state
// after flying the closed loop to that simulated time (or to its end, if it ends earlier), with
// the overlays of that moment (the flown path, the map, the beam...).
// Exit 0: written; 2: bad input (scenario, camera, size); 3: rendering unavailable or an
// internal error.
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "commands.h"
#include "dwa3d/sim/atomic_file.h"
#include "dwa3d/sim/mujoco_handle.h"
#include "dwa3d/sim/render/run_renderer.h"
#include "dwa3d/sim/sensors/embree_scene.h"
#include "dwa3d/sim/world/world_builder.h"

namespace dwa3d::sim::apps {
namespace {

namespace fs = std::filesystem;

struct RenderOptions {
  std::string scenario;
  std::string out;
  std::string camera = "chase";
  double time_s = 0.0;
  int width = 1280;
  int height = 720;
  bool no_overlays = false;
  std::vector<std::string> overrides;
  std::string vehicle;  // --vehicle, else DefaultVehicleModel()
};

// Renders the run's last look (kEventEnd) to a PNG.
class FrameAtEnd : public run::RunObserver {
 public:
  FrameAtEnd(const RenderOptions& o, const render::OverlayToggles& on) : o_(o), on_(on) {}
  double NextTime_s() const override { return std::numeric_limits<double>::infinity(); }
  void Observe(const run::RunView& view) override {
    if (!(view.events & run::kEventEnd)) return;
    t_s = view.t_s;
    try {
      const auto gl = render::EglContext::Create();
      render::Renderer renderer(*view.model, *gl);
      const render::RgbImage image =
          renderer.Render(*view.data, o_.camera, o_.width, o_.height, render::OverlaysOf(view, on_),
                          render::FrameLabel(view.t_s, o_.camera));
      render::WritePng(o_.out, image);
      gl_renderer = gl->info().renderer;
    } catch (const render::RenderUnavailable& e) {
      error = std::string("rendering unavailable: ") + e.what();
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  double t_s = 0.0;
  std::string error;
  std::string gl_renderer;

 private:
  const RenderOptions& o_;
  render::OverlayToggles on_;
};

int Render(const RenderOptions& o) {
  world::Scenario scenario;
  try {
    scenario = world::LoadScenario(o.scenario);
    for (const std::string& kv : o.overrides) world::ApplyOverride(&scenario, kv);
    // The world's offscreen buffer is made for the frame asked for.
    world::ApplyOverride(&scenario, "snapshots.width=" + std::to_string(o.width));
    world::ApplyOverride(&scenario, "snapshots.height=" + std::to_string(o.height));
  } catch (const world::ScenarioError& e) {
    std::cerr << "dwa3d-sim render: " << e.what() << "\n";
    return 2;
  }
  if (!std::isfinite(o.time_s) || o.time_s < 0 || o.time_s > 3600) {
    std::cerr << "dwa3d-sim render: --time: must be a time in [0, 3600] s\n";
    return 2;
  }
  const fs::path out = o.out;
  std::error_code ec;
  if (out.has_parent_path() && !fs::is_directory(out.parent_path(), ec)) {
    std::cerr << "dwa3d-sim render: " << out.string() << ": no such folder\n";
    return 2;
  }
  // world.xml lives in a temporary folder while the frame is rendered (its includes and meshes
  // are absolute paths), never beside --out (which may be a device such as /dev/null).
  const fs::path work = fs::temp_directory_path() / ("dwa3d-render-" + std::to_string(getpid()));
  struct Cleanup {
    fs::path dir;
    ~Cleanup() {
      std::error_code e;
      fs::remove_all(dir, e);
    }
  } cleanup{work};
  try {
    fs::create_directories(work);
    const fs::path world_file = work / "world.xml";
    WriteFileAtomically(world_file, world::BuildWorldMjcf(scenario, o.vehicle));
    run::SimulationConfig config = world::ToSimulationConfig(scenario, world_file);
    config.time_limit_s = std::max(o.time_s, 1e-9);  // the loop stops at once at t = 0
    {
      const ModelPtr model = LoadModelFile(world_file);
      render::CheckCameraName(*model, o.camera, config.vehicle_body);
    }
    render::OverlayToggles on = scenario.snapshots.overlays;
    if (o.no_overlays) on = {false, false, false, false, false, false, false};
    FrameAtEnd frame(o, on);
    run::Simulation sim(config);
    sim.Run(&frame);
    if (!frame.error.empty()) {
      std::cerr << "dwa3d-sim render: " << frame.error << "\n";
      return 3;
    }
    std::printf("%s: %s camera at t = %.2f s, %dx%d (%s) -> %s\n", scenario.name.c_str(),
                o.camera.c_str(), frame.t_s, o.width, o.height, frame.gl_renderer.c_str(),
                out.string().c_str());
    return 0;
  } catch (const std::invalid_argument& e) {
    std::cerr << "dwa3d-sim render: " << o.scenario << ": " << e.what() << "\n";
    return 2;
  } catch (const MujocoError& e) {  // a mesh, the MJCF include or --vehicle MuJoCo refuses
    std::cerr << "dwa3d-sim render: " << LocateWorldError(scenario, o.vehicle, e.what()) << "\n";
    return 2;
  } catch (const sensors::SceneError& e) {  // geometry MuJoCo took but a ray caster cannot
    std::cerr << "dwa3d-sim render: "
              << LocateWorldError(scenario, o.vehicle, e.what(), "the LiDAR cannot see the world")
              << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "dwa3d-sim render: internal error: " << e.what() << "\n";
    return 3;
  }
}

}  // namespace

void AddRenderCommand(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<RenderOptions>();
  CLI::App* cmd = app.add_subcommand("render", "render one frame of a scenario's world (PNG)");
  cmd->add_option("scenario", options->scenario, "scenario file (YAML)")->required();
  cmd->add_option("--out", options->out, "PNG file to write")->required();
  cmd->add_option("--camera", options->camera,
                  "chase, top, side, forward, or a camera of the world")
      ->capture_default_str();
  cmd->add_option("--time", options->time_s, "simulated time of the frame (s); 0: the start")
      ->capture_default_str();
  cmd->add_option("--width", options->width, "pixels")->capture_default_str();
  cmd->add_option("--height", options->height, "pixels")->capture_default_str();
  cmd->add_flag("--no-overlays", options->no_overlays, "the world alone");
  cmd->add_option("--set", options->overrides, "override a scenario key: key.path=value");
  cmd->add_option("--vehicle", options->vehicle,
                  "vehicle MJCF model (default: hexarotor_f550.xml from share/dwa3d/models)");
  cmd->callback([cmd, options, &exit_code] {
    if (!DefaultModelUnlessGiven(*cmd, "--vehicle", "render", &options->vehicle)) {
      exit_code = 2;
      return;
    }
    exit_code = Render(*options);
  });
}

}  // namespace dwa3d::sim::apps
