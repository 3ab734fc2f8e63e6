// dwa3d-sim suite DIR --out RUNS: every DIR/*.yaml flown by `dwa3d-sim run` in its own child
// process (batch::Child: a crash in one cannot take the others down; its summary goes to
// RUNS/NAME/run.log, its stderr to RUNS/NAME/stderr.log), a table of outcomes and key metrics on
// stdout, RUNS/suite.json and RUNS/junit.xml. Exit 0 only if every scenario passes; 2 for bad
// input.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "dwa3d/sim/atomic_file.h"
#include "dwa3d/sim/batch/child_process.h"
#include "dwa3d/sim/world/world_builder.h"

namespace dwa3d::sim::apps {
namespace {

namespace fs = std::filesystem;

struct SuiteOptions {
  std::string dir;
  std::string out;
  std::vector<std::string> overrides;
  double timeout_s = 0.0;  // wall clock per scenario; 0: none
  bool no_report = false;
};

// Runs this program's `run` subcommand as a child (stdout to RUNS/NAME/run.log, stderr to
// RUNS/NAME/stderr.log, whose tail is echoed when it fails); returns its exit status (128 + signal
// when it was killed by one, 3 when it could not start, 124 when the watchdog stopped it).
int RunChild(const fs::path& scenario, const fs::path& out, const std::vector<std::string>& sets,
             double timeout_s) {
  batch::ChildSpec spec;
  spec.args = {"dwa3d-sim", "run", scenario.string(), "--out", out.string()};
  for (const std::string& s : sets) {
    spec.args.push_back("--set");
    spec.args.push_back(s);
  }
  spec.stdout_file = out / "run.log";
  spec.stderr_file = out / "stderr.log";
  spec.timeout_s = timeout_s;
  const batch::ChildOutcome r = batch::RunChild(spec);
  int rc = 3;
  switch (r.end) {
    case batch::ChildEnd::kExited:
      rc = r.exit_code;
      break;
    case batch::ChildEnd::kSignaled:
      rc = 128 + r.signal;
      break;
    case batch::ChildEnd::kTimedOut:
      rc = 124;
      break;
    case batch::ChildEnd::kNotStarted:
      std::cerr << "dwa3d-sim suite: " << r.error << "\n";
      break;
  }
  if (rc != 0 && rc != 1 && !r.stderr_tail.empty()) {
    std::cerr << scenario.string() << ": exit " << rc << "; the end of its stderr:\n"
              << r.stderr_tail;
  }
  return rc;
}

int Suite(const SuiteOptions& o) {
  std::error_code ec;
  if (!fs::is_directory(o.dir, ec)) {
    std::cerr << "dwa3d-sim suite: " << o.dir << ": no such folder\n";
    return 2;
  }
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(o.dir)) {
    if (e.is_regular_file() && e.path().extension() == ".yaml") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    std::cerr << "dwa3d-sim suite: " << o.dir << ": no scenario (*.yaml) in it\n";
    return 2;
  }
  fs::create_directories(o.out, ec);
  if (ec) {
    std::cerr << "dwa3d-sim suite: " << o.out << ": cannot create the folder\n";
    return 2;
  }

  nlohmann::json rows = nlohmann::json::array();
  std::ostringstream cases;
  int failures = 0;
  double total_s = 0;
  int width = 8;  // the longest scenario name
  for (const fs::path& file : files) {
    width = std::max(width, static_cast<int>(file.stem().string().size()));
  }
  std::printf("%-*s %-5s %-10s %8s %8s %8s %9s %9s %9s %6s\n", width, "scenario", "", "outcome",
              "time_s", "dist_m", "v_mps", "clear_m", "dwa_med_s", "dwa_max_s", "rtf");
  for (const fs::path& file : files) {
    const std::string name = file.stem().string();
    const fs::path out = fs::path(o.out) / name;
    fs::create_directories(out, ec);
    const int rc = RunChild(file, out, o.overrides, o.timeout_s);
    nlohmann::json s;
    std::ifstream in(out / "summary.json");
    if (in) s = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
    const bool have = s.is_object() && s.contains("outcome");
    const bool pass = rc == 0 && have && s.value("verdict", "") == "pass";
    failures += pass ? 0 : 1;
    auto num = [&s, have](const char* k) {
      return have && s[k].is_number() ? s[k].get<double>() : std::nan("");
    };
    const double dwa_med = have ? s["cycle_time_s"]["dwa3d"]["median"].get<double>() : std::nan("");
    const double dwa_max = have ? s["cycle_time_s"]["dwa3d"]["max"].get<double>() : std::nan("");
    const std::string outcome =
        have ? s["outcome"].get<std::string>() : "exit " + std::to_string(rc);
    std::printf("%-*s %-5s %-10s %8.1f %8.2f %8.2f %9.3f %9.4f %9.4f %6.2f\n", width, name.c_str(),
                pass ? "PASS" : "FAIL", outcome.c_str(), num("time_to_goal_s"),
                num("path_length_m"), num("mean_speed_xy_mps"), num("min_clearance_m"), dwa_med,
                dwa_max, num("real_time_factor"));
    std::fflush(stdout);
    rows.push_back({{"scenario", name}, {"exit_code", rc}, {"pass", pass}, {"summary", s}});
    const double sim_s = have ? num("sim_time_s") : 0.0;
    total_s += sim_s;
    cases << "    <testcase classname=\"dwa3d.scenario\" name=\"" << world::XmlEscape(name)
          << "\" time=\"" << sim_s << "\">";
    if (!pass) {
      std::string why = have ? s.value("reason", "") : "dwa3d-sim run exited " + std::to_string(rc);
      if (have && s.contains("failures")) {
        for (const auto& f : s["failures"]) why += "; " + f.get<std::string>();
      }
      cases << "<failure message=\"" << world::XmlEscape(why) << "\"/>";
    }
    cases << "</testcase>\n";
  }
  std::ostringstream junit;
  junit
      << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n  <testsuite name=\"dwa3d-sim "
         "suite\" tests=\""
      << files.size() << "\" failures=\"" << failures << "\" time=\"" << total_s << "\">\n"
      << cases.str() << "  </testsuite>\n</testsuites>\n";
  try {
    WriteFileAtomically(fs::path(o.out) / "suite.json", rows.dump(2) + "\n");
    WriteFileAtomically(fs::path(o.out) / "junit.xml", junit.str());
  } catch (const std::runtime_error& e) {
    std::cerr << "dwa3d-sim suite: " << e.what() << "\n";
    return 2;
  }
  std::printf("%zu scenarios: %zu passed, %d failed (JUnit: %s)\n", files.size(),
              files.size() - static_cast<std::size_t>(failures), failures,
              (fs::path(o.out) / "junit.xml").string().c_str());
  // The report never changes the exit code: a failure to write it is one line on stderr.
  if (!o.no_report) WriteReportAtEnd(o.out, "suite");
  return failures == 0 ? 0 : 1;
}

}  // namespace

void AddSuiteCommand(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<SuiteOptions>();
  CLI::App* cmd = app.add_subcommand("suite", "fly every scenario in a folder and judge them");
  cmd->add_option("dir", options->dir, "folder of scenario files (*.yaml)")->required();
  cmd->add_option("--out", options->out, "results folder (one subfolder per scenario)")->required();
  cmd->add_option("--set", options->overrides, "override a key in every scenario: key.path=value");
  cmd->add_option("--timeout-s", options->timeout_s,
                  "wall-clock limit per scenario in seconds, then it is killed (0: none)")
      ->check(FiniteNumber())
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--no-report", options->no_report, "do not write OUT/report (dwa3d-sim report)");
  cmd->callback([options, &exit_code] { exit_code = Suite(*options); });
}

}  // namespace dwa3d::sim::apps
