// The closed loop, stage by stage: flies scenarios with the fast paths and with the reference
// paths (OctoMap insertion, OctoMap ray casts, the clearance probe at every physics step) in the
// same process, and prints each stage's median wall time per 0.1 s navigator cycle and the
// real-time factor. Both modes fly the same simulated run (the same trajectory.csv), so the
// numbers compare like for like.
//
//   bench_loop [SCENARIO.yaml ...] [--set KEY=VALUE ...] [--time-limit S] [--mode fast|reference]
//
// Defaults: scenarios/wall_lateral.yaml, scenarios/tunnel.yaml and scenarios/warehouse.yaml, both
// modes. One core: the loop runs on the calling thread.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "dwa3d/sim/atomic_file.h"
#include "dwa3d/sim/run/simulation.h"
#include "dwa3d/sim/world/scenario.h"
#include "dwa3d/sim/world/world_builder.h"

namespace {

namespace fs = std::filesystem;
using dwa3d::sim::run::RunResult;
using dwa3d::sim::run::TrajectorySample;

// The --set keys that select every reference path.
const std::vector<std::string> kReferencePaths = {
    "planner.map.insertion=octomap", "dwa.cast_backend=octomap",
    "planner.global.nearest_neighbors=gnat", "clearance_tolerance_m=0"};

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Stage {
  const char* name;
  double (*get)(const TrajectorySample&);
  bool only_when_run;  // over the cycles it ran in (global plans), else over every cycle
};

const Stage kStages[] = {
    {"map insertion", [](const TrajectorySample& s) { return s.times.map_insert_s; }, false},
    {"global plan", [](const TrajectorySample& s) { return s.times.global_plan_s; }, true},
    {"DWA-3D", [](const TrajectorySample& s) { return s.times.dwa_s; }, false},
    {"LiDAR frame", [](const TrajectorySample& s) { return s.loop.lidar_s; }, false},
    {"physics (100 steps)", [](const TrajectorySample& s) { return s.loop.physics_s; }, false},
    {"clearance + contacts", [](const TrajectorySample& s) { return s.loop.clearance_s; }, false},
    {"movers", [](const TrajectorySample& s) { return s.loop.movers_s; }, false},
    {"recording", [](const TrajectorySample& s) { return s.loop.record_s; }, false},
};

struct Measured {
  std::vector<double> median_s;  // per stage
  double cycle_mean_s = 0.0;     // wall time per navigator cycle, everything included
  double rtf = 0.0;
  double sim_time_s = 0.0;
  std::string outcome;
};

Measured Fly(const fs::path& scenario_file, const std::vector<std::string>& sets,
             const fs::path& work_dir) {
  dwa3d::sim::world::Scenario scenario = dwa3d::sim::world::LoadScenario(scenario_file);
  dwa3d::sim::world::ApplyOverrides(&scenario, sets);
  const fs::path world_file = work_dir / (scenario.name + ".world.xml");
  const fs::path vehicle = fs::path(DWA3D_SOURCE_DIR) / "models" / "hexarotor_f550.xml";
  dwa3d::sim::WriteFileAtomically(world_file, dwa3d::sim::world::BuildWorldMjcf(scenario, vehicle));
  dwa3d::sim::run::Simulation sim(dwa3d::sim::world::ToSimulationConfig(scenario, world_file));
  const RunResult r = sim.Run();
  Measured m;
  m.outcome = dwa3d::sim::run::ToString(r.outcome);
  m.rtf = r.real_time_factor();
  m.sim_time_s = r.sim_time_s;
  m.cycle_mean_s = r.trajectory.empty() ? 0.0 : r.wall_time_s / r.trajectory.size();
  for (const Stage& st : kStages) {
    std::vector<double> v;
    // Navigating cycles only: the initial hover's rows have no DWA-3D cycle, and their map
    // insertions are the hover scans'.
    for (std::size_t i = 1; i < r.trajectory.size(); ++i) {
      const TrajectorySample& s = r.trajectory[i];
      if (s.state == dwa3d::NavigatorState::kWaitingForMap) continue;
      const double x = st.get(s);
      if (!st.only_when_run || x > 0) v.push_back(x);
    }
    m.median_s.push_back(Median(v));
  }
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_loop: the closed loop's stages, fast paths against the reference paths"};
  std::vector<std::string> scenarios;
  std::vector<std::string> sets;
  double time_limit_s = 0.0;
  std::string mode = "both";
  app.add_option("scenarios", scenarios, "scenario files")->check(CLI::ExistingFile);
  app.add_option("--set", sets, "KEY=VALUE overrides, applied to both modes");
  app.add_option("--time-limit", time_limit_s, "cap each run at this simulated time (s)")
      ->check(CLI::PositiveNumber);
  app.add_option("--mode", mode, "fast, reference or both")
      ->check(CLI::IsMember({"fast", "reference", "both"}));
  CLI11_PARSE(app, argc, argv);
  if (scenarios.empty()) {
    for (const char* s : {"wall_lateral", "tunnel", "warehouse"}) {
      scenarios.push_back(
          (fs::path(DWA3D_SOURCE_DIR) / "scenarios" / (std::string(s) + ".yaml")).string());
    }
  }
  if (time_limit_s > 0) sets.push_back("time_limit_s=" + std::to_string(time_limit_s));
  const fs::path work_dir =
      fs::temp_directory_path() / ("bench_loop." + std::to_string(::getpid()));
  fs::create_directories(work_dir);

  try {
    for (const std::string& file : scenarios) {
      std::vector<std::pair<std::string, Measured>> runs;
      if (mode != "fast") {
        std::vector<std::string> ref = sets;
        ref.insert(ref.end(), kReferencePaths.begin(), kReferencePaths.end());
        runs.emplace_back("reference", Fly(file, ref, work_dir));
      }
      if (mode != "reference") runs.emplace_back("fast", Fly(file, sets, work_dir));
      std::printf("\n%s (%.1f s simulated, %s)\n\n", fs::path(file).stem().c_str(),
                  runs.back().second.sim_time_s, runs.back().second.outcome.c_str());
      std::printf("| stage (median ms per 0.1 s cycle) |");
      for (const auto& [name, m] : runs) std::printf(" %s |", name.c_str());
      if (runs.size() == 2) std::printf(" ratio |");
      std::printf("\n|---|%s\n", runs.size() == 2 ? "---|---|---|" : "---|");
      for (std::size_t k = 0; k < std::size(kStages); ++k) {
        std::printf("| %s |", kStages[k].name);
        for (const auto& [name, m] : runs) std::printf(" %.3f |", 1e3 * m.median_s[k]);
        if (runs.size() == 2) {
          const double f = runs[1].second.median_s[k];
          std::printf(f > 0 ? " %.1fx |" : " - |", f > 0 ? runs[0].second.median_s[k] / f : 0.0);
        }
        std::printf("\n");
      }
      std::printf("| whole cycle (mean ms) |");
      for (const auto& [name, m] : runs) std::printf(" %.3f |", 1e3 * m.cycle_mean_s);
      if (runs.size() == 2)
        std::printf(" %.1fx |", runs[0].second.cycle_mean_s / runs[1].second.cycle_mean_s);
      std::printf("\n| real-time factor |");
      for (const auto& [name, m] : runs) std::printf(" %.1f |", m.rtf);
      if (runs.size() == 2) std::printf(" %.1fx |", runs[1].second.rtf / runs[0].second.rtf);
      std::printf("\n");
      std::fflush(stdout);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_loop: %s\n", e.what());
    fs::remove_all(work_dir);
    return 2;
  }
  fs::remove_all(work_dir);
  return 0;
}
