// dwa3d-sim run SCENARIO.yaml --out DIR [--set key=value]... [--seed N] [--snapshots]
//                [--video [--video-fps F]] [--record replay]
// Flies one scenario closed loop and writes its results (summary.json, trajectory.csv,
// timing.csv, paths.json, world.xml, scenario.effective.yaml, and with --snapshots or the
// scenario's snapshots section snapshots/, with --video video.mp4, with --record replay
// replay.bin and world.json for dwa3d-sim report) into DIR.
// Exit 0: the run passed its criteria; 1: it failed them; 2: bad input; 3: internal error.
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
  std::string record;  // "replay", or empty
  std::string vehicle =
      (std::filesystem::path(DWA3D_SOURCE_DIR) / "models" / "hexarotor_f550.xml").string();
};

int Run(const RunOptions& o) {
  world::Scenario scenario;
  try {
    scenario = world::LoadScenario(o.scenario);
    for (const std::string& kv : o.overrides) world::ApplyOverride(&scenario, kv);
    if (o.seed) world::ApplyOverride(&scenario, "seed=" + std::to_string(*o.seed));
    if (o.snapshots) world::ApplyOverride(&scenario, "snapshots.enabled=true");
    if (o.video) world::ApplyOverride(&scenario, "video.enabled=true");
    if (o.video_fps) world::ApplyOverride(&scenario, "video.fps=" + std::to_string(*o.video_fps));
  } catch (const world::ScenarioError& e) {
    std::cerr << "dwa3d-sim run: " << e.what() << "\n";
    return 2;
  }
  const fs::path out = o.out;
  try {
    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec) {
      std::cerr << "dwa3d-sim run: " << out.string() << ": cannot create the folder\n";
      return 2;
    }
    run::InvalidateRun(out);  // first: a run killed from here on leaves no summary.json
    const fs::path vehicle = o.vehicle;
    const fs::path world_file = out / "world.xml";
    WriteFileAtomically(world_file, world::BuildWorldMjcf(scenario, vehicle));
    run::SimulationConfig config = world::ToSimulationConfig(scenario, world_file);
    const bool replay = o.record == "replay";  // CLI11 checks the value
    config.record_evaluations = replay;

    const ModelPtr model = LoadModelFile(world_file);
    render::CheckRenderConfig(*model, scenario.snapshots, scenario.video, config.vehicle_body);
    run::Simulation sim(config);
    std::optional<render::RunRenderer> renderer;
    if (scenario.snapshots.enabled || scenario.video.enabled) {
      renderer.emplace(scenario.snapshots, scenario.video, out);
    }
    std::optional<report::ReplayRecorder> recorder;
    std::vector<run::RunObserver*> observers;
    if (renderer) observers.push_back(&*renderer);
    if (replay) {
      std::vector<std::string> movers;
      for (const auto& m : config.movers) movers.push_back(m.body);
      recorder.emplace(report::ReplayConfig{}, config.navigator_period_s, movers);
      observers.push_back(&*recorder);
    }
    report::ObserverList all(observers);
    const run::RunResult result = sim.Run(observers.empty()       ? nullptr
                                          : observers.size() == 1 ? observers[0]
                                                                  : &all);

    run::PassCriteria criteria = world::ToPassCriteria(scenario);
    if (!criteria.avoidance.empty()) {
      const DataPtr data = MakeData(*model);
      mj_forward(model.get(), data.get());
      for (auto& a : criteria.avoidance) a.box_W = run::GeomBox_W(*model, *data, a.obstacle);
    }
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
  } catch (const std::invalid_argument& e) {
    std::cerr << "dwa3d-sim run: " << o.scenario << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "dwa3d-sim run: internal error: " << e.what() << "\n";
    return 3;
  }
}

}  // namespace

void AddRunCommand(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run", "fly one scenario closed loop and judge it");
  cmd->add_option("scenario", options->scenario, "scenario file (YAML)")->required();
  cmd->add_option("--out", options->out, "results folder")->required();
  cmd->add_option("--set", options->overrides, "override a scenario key: key.path=value");
  cmd->add_option("--seed", options->seed, "override the scenario's seed");
  cmd->add_flag("--snapshots", options->snapshots,
                "render snapshots (the scenario's snapshots section, or its defaults)");
  cmd->add_flag("--video", options->video, "record video.mp4 of the video camera (ffmpeg)");
  cmd->add_option("--video-fps", options->video_fps, "video frame rate (simulated time)");
  cmd->add_option("--record", options->record,
                  "record more for dwa3d-sim report: replay (DWA-3D candidates, beam, LiDAR, map "
                  "voxels into replay.bin, the world into world.json)")
      ->check(CLI::IsMember({"replay"}));
  cmd->add_option("--vehicle", options->vehicle, "vehicle MJCF model")->capture_default_str();
  cmd->callback([options, &exit_code] { exit_code = Run(*options); });
}

}  // namespace dwa3d::sim::apps
