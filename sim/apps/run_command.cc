// dwa3d-sim run SCENARIO.yaml --out DIR [--set key=value]... [--seed N] [--snapshots]
//                [--video [--video-fps F]] [--record replay]
// Flies one scenario closed loop and writes its results (summary.json, trajectory.csv,
// timing.csv, paths.json, world.xml, world.json (report/replay.h's WorldJson),
// scenario.effective.yaml, and with --snapshots or the scenario's snapshots section snapshots/,
// with --video video.mp4, with --record replay replay.bin for dwa3d-sim report) into DIR.
// Exit 0: the run passed its criteria; 1: it failed them; 2: bad input; 3: internal error.
#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "commands.h"
#include "dwa3d/sim/atomic_file.h"
#include "dwa3d/sim/mujoco_handle.h"
#include "dwa3d/sim/render/run_renderer.h"
#include "dwa3d/sim/report/replay.h"
#include "dwa3d/sim/run/criteria.h"
#include "dwa3d/sim/run/recorder.h"
#include "dwa3d/sim/sensors/embree_scene.h"
#include "dwa3d/sim/world/world_builder.h"

namespace dwa3d::sim::apps {
namespace {

namespace fs = std::filesystem;

struct RunOptions {
  std::string scenario;
  std::string out;
  std::vector<std::string> overrides;
  std::optional<std::uint64_t> seed;
  bool snapshots = false;
  bool video = false;
  std::optional<double> video_fps;
  std::string record;   // "replay", or empty
  std::string vehicle;  // --vehicle, else DefaultVehicleModel()
};

std::string FormatFps(double fps) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", fps);
  return buf;
}

// A file in the system's temporary folder, removed with this object.
class TempFile {
 public:
  explicit TempFile(const std::string& contents) {
    std::string name = "dwa3d-world-XXXXXX";
    const fs::path tmpl = fs::temp_directory_path() / name;
    std::string buf = tmpl.string();
    const int fd = ::mkstemp(buf.data());
    if (fd < 0) throw std::runtime_error(buf + ": cannot create a temporary file");
    const bool ok =
        ::write(fd, contents.data(), contents.size()) == static_cast<ssize_t>(contents.size());
    ::close(fd);
    path_ = buf;
    if (!ok) throw std::runtime_error(buf + ": cannot write a temporary file");
  }
  ~TempFile() {
    std::error_code ec;
    fs::remove(path_, ec);
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

int Run(const RunOptions& o) {
  world::Scenario scenario;
  try {
    scenario = world::LoadScenario(o.scenario);
    for (const std::string& kv : o.overrides) world::ApplyOverride(&scenario, kv);
    if (o.seed) world::ApplyOverride(&scenario, "seed=" + std::to_string(*o.seed));
    if (o.snapshots) world::ApplyOverride(&scenario, "snapshots.enabled=true");
    if (o.video) world::ApplyOverride(&scenario, "video.enabled=true");
    if (o.video_fps) world::ApplyOverride(&scenario, "video.fps=" + FormatFps(*o.video_fps));
  } catch (const world::ScenarioError& e) {
    std::cerr << "dwa3d-sim run: " << e.what() << "\n";
    return 2;
  }
  const fs::path out = o.out;
  // Everything that can refuse the input runs before anything is written to `out`: the world is
  // built and compiled in memory, and the simulation is set up from a temporary copy of it.
  std::string world_xml;
  ModelPtr model;
  std::optional<run::Simulation> sim;
  run::SimulationConfig config;
  try {
    world_xml = world::BuildWorldMjcf(scenario, o.vehicle);
    model = LoadModelString(world_xml, "world.xml");
    render::CheckRenderConfig(*model, scenario.snapshots, scenario.video,
                              run::SimulationConfig{}.vehicle_body);
    const TempFile tmp(world_xml);
    config = world::ToSimulationConfig(scenario, tmp.path());
    config.record_evaluations = o.record == "replay";  // CLI11 checks the value
    sim.emplace(config);
  } catch (const world::ScenarioError& e) {
    std::cerr << "dwa3d-sim run: " << e.what() << "\n";
    return 2;
  } catch (const MujocoError& e) {
    std::cerr << "dwa3d-sim run: " << LocateWorldError(scenario, o.vehicle, e.what()) << "\n";
    return 2;
  } catch (const sensors::SceneError& e) {  // geometry MuJoCo took but a ray caster cannot
    std::cerr << "dwa3d-sim run: "
              << LocateWorldError(scenario, o.vehicle, e.what(), "the LiDAR cannot see the world")
              << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    // The simulation's own checks against the vehicle model (e.g. the controller rate must
    // divide its physics step), located at the scenario key they concern.
    const std::string what = OneLine(e.what());
    const std::string key =
        what.find("controller") != std::string::npos ? "vehicle.controller_rate_hz" : "(scenario)";
    std::cerr << "dwa3d-sim run: " << o.scenario << ":" << world::KeyLine(o.scenario, key) << ": "
              << key << ": " << what << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "dwa3d-sim run: internal error: " << OneLine(e.what()) << "\n";
    return 3;
  }
  try {
    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec) {
      std::cerr << "dwa3d-sim run: " << out.string() << ": cannot create the folder\n";
      return 2;
    }
    run::InvalidateRun(out);  // first: a run killed from here on leaves no summary.json
    const fs::path world_file = out / "world.xml";
    WriteFileAtomically(world_file, world_xml);
    config.world_mjcf = world_file;
    const bool replay = config.record_evaluations;

    std::optional<render::RunRenderer> renderer;
    if (scenario.snapshots.enabled || scenario.video.enabled) {
      renderer.emplace(scenario.snapshots, scenario.video, out);
    }
    std::optional<report::ReplayRecorder> recorder;
    std::vector<run::RunObserver*> observers;
    std::vector<std::string> movers;
    for (const auto& m : config.movers) movers.push_back(m.body);
    if (renderer) observers.push_back(&*renderer);
    if (replay) {
      recorder.emplace(report::ReplayConfig{}, config.navigator_period_s, movers);
      observers.push_back(&*recorder);
    }
    report::ObserverList all(observers);
    const run::RunResult result = sim->Run(observers.empty()       ? nullptr
                                           : observers.size() == 1 ? observers[0]
                                                                   : &all);

    // The world as it stood at the start (movers at their first waypoints).
    const DataPtr start = MakeData(*model);
    mj_forward(model.get(), start.get());
    WriteFileAtomically(
        out / "world.json",
        report::WorldJson(*model, *start, config.vehicle_body, movers).dump() + "\n");
    run::PassCriteria criteria = world::ToPassCriteria(scenario);
    for (auto& a : criteria.avoidance) a.box_W = run::GeomBox_W(*model, *start, a.obstacle);
    const run::Verdict verdict = run::Judge(criteria, result);

    nlohmann::json extra;
    extra["scenario"] = scenario.name;
    extra["seed"] = scenario.seed;
    extra["verdict"] = verdict.pass ? "pass" : "fail";
    extra["failures"] = verdict.failures;
    std::string avoidance_line;
    extra["avoidance"] = nlohmann::json::array();
    for (std::size_t i = 0; i < criteria.avoidance.size(); ++i) {
      const char* expected = run::ToString(criteria.avoidance[i].expected);
      const char* observed = run::ToString(verdict.observed[i]);
      extra["avoidance"].push_back({{"obstacle", criteria.avoidance[i].obstacle},
                                    {"expected", expected},
                                    {"observed", observed}});
      avoidance_line.append(i == 0 ? "" : ", ")
          .append(criteria.avoidance[i].obstacle)
          .append(": ")
          .append(expected)
          .append(" expected, ")
          .append(observed)
          .append(" flown");
    }
    const nlohmann::json render_report = renderer ? renderer->Report() : nlohmann::json::object();
    extra.update(render_report);
    if (recorder) extra["replay"] = recorder->Write(out);
    // Peak resident memory of the process (a host measure like loop_time_s, not simulated).
    rusage usage{};
    ::getrusage(RUSAGE_SELF, &usage);
    extra["peak_memory_mb"] = std::round(static_cast<double>(usage.ru_maxrss) / 1024.0 * 10) / 10;
    run::WriteRun(out, result,
                  {{"scenario.effective.yaml", world::EffectiveScenarioYaml(scenario)}}, extra);

    std::printf("%s: %s (%s)\n", scenario.name.c_str(), verdict.pass ? "PASS" : "FAIL",
                run::ToString(result.outcome));
    std::printf("  time to goal %.1f s, path %.2f m, mean speed %.2f m/s, min clearance %.3f m\n",
                result.time_to_goal_s, result.path_length_m, result.mean_speed_xy_mps,
                result.min_clearance_m);
    if (!avoidance_line.empty()) std::printf("  avoidance: %s\n", avoidance_line.c_str());
    std::printf("  emergency brakes %d, replans %d; rtf %.2f\n", result.emergency_brakes,
                result.replans, result.real_time_factor());
    if (renderer) {
      for (const char* what : {"snapshots", "video"}) {
        const nlohmann::json& r = render_report[what];
        const std::string status = r["status"].get<std::string>();
        if (status == "produced" && std::string(what) == "snapshots") {
          std::printf("  snapshots: %d images (%s)\n", r["count"].get<int>(),
                      r["gl"]["renderer"].get<std::string>().c_str());
        } else if (status == "produced") {
          std::printf("  video: %d frames at %g fps\n", r["frames"].get<int>(),
                      r["fps"].get<double>());
        } else if (r["reason"] != "not requested") {
          std::printf("  %s %s: %s\n", what, status.c_str(),
                      r["reason"].get<std::string>().c_str());
        }
      }
    }
    for (const std::string& f : verdict.failures) std::printf("  failed: %s\n", f.c_str());
    std::printf("  results in %s\n", out.string().c_str());
    return verdict.pass ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "dwa3d-sim run: internal error: " << OneLine(e.what()) << "\n";
    return 3;
  }
}

}  // namespace

std::string LocateWorldError(const world::Scenario& s, const std::string& vehicle,
                             const std::string& what, const std::string& problem) {
  const std::string vehicle_path =
      fs::absolute(vehicle).lexically_normal().relative_path().string();
  try {
    LoadModelFile(vehicle);
    if (what.find(vehicle_path) != std::string::npos) throw MujocoError(what);  // as an include
  } catch (const MujocoError& e) {
    return "--vehicle: " + vehicle + ": MuJoCo cannot load it: " + OneLine(e.what());
  }
  std::string key = "world";
  if (!s.world.mjcf_include.empty()) {
    world::Scenario without = s;
    without.world.mjcf_include.clear();
    try {
      LoadModelString(world::BuildWorldMjcf(without, vehicle), "world.xml");
      key = "world.mjcf_include";
    } catch (const std::exception&) {
    }
  }
  for (std::size_t i = 0; i < s.world.obstacles.size() && key == "world"; ++i) {
    // BuildWorldMjcf names a mesh asset NAME_mesh.
    if (s.world.obstacles[i].type == world::ObstacleType::kMesh &&
        what.find("name = " + s.world.obstacles[i].name + "_mesh") != std::string::npos) {
      key = "world.obstacles." + std::to_string(i) + ".file";
    }
  }
  return s.source_file.string() + ":" + std::to_string(world::KeyLine(s.source_file, key)) + ": " +
         key + ": " + problem + ": " + OneLine(what);
}

void AddRunCommand(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run", "fly one scenario closed loop and judge it");
  cmd->add_option("scenario", options->scenario, "scenario file (YAML)")->required();
  cmd->add_option("--out", options->out, "results folder")->required();
  cmd->add_option("--set", options->overrides, "override a scenario key: key.path=value");
  cmd->add_option("--seed", options->seed, "override the scenario's seed")->check(SeedText());
  cmd->add_flag("--snapshots", options->snapshots,
                "render snapshots (the scenario's snapshots section, or its defaults)");
  cmd->add_flag("--video", options->video, "record video.mp4 of the video camera (ffmpeg)");
  cmd->add_option("--video-fps", options->video_fps, "video frame rate (simulated time)")
      ->check(FiniteNumber());
  cmd->add_option("--record", options->record,
                  "record more for dwa3d-sim report: replay (DWA-3D candidates, beam, LiDAR, map "
                  "voxels into replay.bin)")
      ->check(CLI::IsMember({"replay"}));
  cmd->add_option("--vehicle", options->vehicle,
                  "vehicle MJCF model (default: hexarotor_f550.xml from share/dwa3d/models)");
  cmd->callback([cmd, options, &exit_code] {
    if (!DefaultModelUnlessGiven(*cmd, "--vehicle", "run", &options->vehicle)) {
      exit_code = 2;
      return;
    }
    exit_code = Run(*options);
  });
}

}  // namespace dwa3d::sim::apps
