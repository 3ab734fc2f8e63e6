// dwa3d-sim run --record replay and dwa3d-sim report as a user runs them, on
// tests/data/batch/tiny.yaml (a few seconds a run): the replay changes nothing the run decides,
// its file holds what the browser reads, and bad input exits 2 naming the file, with nothing
// written.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "dwa3d/test/run_command.h"

namespace {

namespace fs = std::filesystem;
using dwa3d::testing::CommandResult;
using dwa3d::testing::FreshTempPath;
using dwa3d::testing::RunCommand;
using dwa3d::testing::Slurp;
using nlohmann::json;

const fs::path kExe = fs::path(DWA3D_BIN_DIR) / "dwa3d-sim";
const fs::path kTiny = fs::path(DWA3D_SOURCE_DIR) / "tests" / "data" / "batch" / "tiny.yaml";

class ReportCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(FreshTempPath("report_cli"));
    for (const auto& [name, extra] :
         {std::pair<const char*, const char*>{"plain", ""}, {"replay", " --record replay"}}) {
      const CommandResult r =
          RunCommand(kExe, "run " + kTiny.string() + " --out " + (*root_ / name).string() + extra);
      ASSERT_LE(r.exit_code, 1) << r.out << r.err;
    }
  }
  static void TearDownTestSuite() {
    fs::remove_all(*root_);
    delete root_;
  }
  // A copy of the recorded run to spoil.
  static fs::path Copy(const std::string& name) {
    const fs::path to = *root_ / name;
    fs::remove_all(to);
    fs::copy(*root_ / "replay", to, fs::copy_options::recursive);
    fs::remove_all(to / "report");
    return to;
  }
  static fs::path* root_;
};
fs::path* ReportCli::root_ = nullptr;

struct Replay {
  json header;
  std::string bin;
  std::size_t blob = 0;
  template <typename T>
  std::vector<T> Array(const std::string& name) const {
    const json& a = header["arrays"][name];
    std::vector<T> v(a["count"].get<std::size_t>());
    std::memcpy(v.data(), bin.data() + blob + a["offset"].get<std::size_t>(), v.size() * sizeof(T));
    return v;
  }
};

Replay ReadReplay(const fs::path& file) {
  Replay r;
  r.bin = Slurp(file);
  EXPECT_EQ(r.bin.substr(0, 8), "DWA3DRP1");
  std::uint32_t n = 0;
  std::memcpy(&n, r.bin.data() + 8, 4);
  r.header = json::parse(r.bin.substr(12, n));
  r.blob = 12 + n;
  EXPECT_EQ(r.blob % 8, 0u);
  return r;
}

int Lines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

TEST_F(ReportCli, RecordingTheReplayChangesNothingTheRunDecides) {
  EXPECT_EQ(Slurp(*root_ / "plain" / "trajectory.csv"),
            Slurp(*root_ / "replay" / "trajectory.csv"));
  EXPECT_EQ(Slurp(*root_ / "plain" / "paths.json"), Slurp(*root_ / "replay" / "paths.json"));
  EXPECT_FALSE(fs::exists(*root_ / "plain" / "replay.bin"));
  // Every run writes its world (figures.py and the report read it); recording changes nothing.
  EXPECT_EQ(Slurp(*root_ / "plain" / "world.json"), Slurp(*root_ / "replay" / "world.json"));
  EXPECT_FALSE(json::parse(Slurp(*root_ / "plain" / "summary.json")).contains("replay"));
}

TEST_F(ReportCli, TheReplayHoldsEveryCycleWithItsCandidatesAndTheChosenOne) {
  const fs::path run = *root_ / "replay";
  const Replay r = ReadReplay(run / "replay.bin");
  const std::string traj = Slurp(run / "trajectory.csv");
  const int rows = Lines(traj) - 1;
  EXPECT_EQ(r.header["cycles"].get<int>(), rows);
  const auto begin = r.Array<std::uint32_t>("eval_begin");
  const auto flags = r.Array<std::uint8_t>("cand_flags");
  const auto terms = r.Array<std::uint16_t>("cand_terms");  // value * 65535
  const auto v = r.Array<std::int16_t>("cand_v");           // mm/s, mrad/s
  ASSERT_EQ(begin.size(), static_cast<std::size_t>(rows) + 1);
  ASSERT_EQ(begin.back(), flags.size());
  ASSERT_EQ(terms.size(), 5 * flags.size());
  ASSERT_EQ(v.size(), 3 * flags.size());
  // Rows in the navigator's tracking or planning state: candidates, exactly one chosen, equal to
  // the row's command (trajectory.csv rounds to 4 decimals).
  std::istringstream in(traj);
  std::string line;
  std::getline(in, line);
  int tracked = 0;
  for (int i = 0; i < rows && std::getline(in, line); ++i) {
    const bool tracking =
        line.find(",tracking") != std::string::npos || line.find(",planning") != std::string::npos;
    if (!tracking) continue;
    ++tracked;
    ASSERT_GT(begin[i + 1], begin[i]) << "cycle " << i;
    int chosen = 0;
    for (std::uint32_t k = begin[i]; k < begin[i + 1]; ++k) {
      if (flags[k] & 2) {
        ++chosen;
        EXPECT_TRUE(flags[k] & 1);
        double cmd[3];
        std::vector<std::string> f;
        std::stringstream ss(line);
        for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
        for (int c = 0; c < 3; ++c) cmd[c] = std::stod(f[11 + c]);
        for (int c = 0; c < 3; ++c) {
          EXPECT_NEAR(v[3 * k + c] / 1000.0, cmd[c], 6e-4) << "cycle " << i;
        }
        // The chosen G is above 0 (a stop scores 0 only as an emergency brake).
        EXPECT_GT(terms[5 * k + 4], 0) << "cycle " << i;
      }
    }
    EXPECT_EQ(chosen, 1) << "cycle " << i;
  }
  EXPECT_GT(tracked, 10);
  // The beam, the LiDAR frames and the map are there; voxel sets only grow in this static scene
  // once seen (keyframe first).
  const auto beam_begin = r.Array<std::uint32_t>("beam_begin");
  EXPECT_GT(beam_begin.back(), 0u);
  EXPECT_EQ(r.Array<std::uint8_t>("beam_hit").size(), (beam_begin.back() + 7) / 8);  // bits
  EXPECT_EQ(r.Array<std::int16_t>("beam_end").size(), 3 * beam_begin.back());
  EXPECT_GT(r.Array<std::uint32_t>("lidar_cycle").size(), 0u);
  const auto is_key = r.Array<std::uint8_t>("map_is_key");
  ASSERT_FALSE(is_key.empty());
  EXPECT_EQ(is_key[0], 1);
  EXPECT_GT(r.Array<std::uint16_t>("map_add").size(), 0u);
  const json summary = json::parse(Slurp(run / "summary.json"));
  EXPECT_EQ(summary["replay"]["status"], "recorded");
  EXPECT_EQ(summary["replay"]["bytes"].get<std::size_t>(), r.bin.size());
  // The world: the drone's geoms in its own frame, the rest in W.
  const json world = json::parse(Slurp(run / "world.json"));
  int vehicle = 0, fixed = 0;
  for (const json& g : world["geoms"]) (g["frame"] == "vehicle" ? vehicle : fixed) += 1;
  EXPECT_GT(vehicle, 0);
  EXPECT_GT(fixed, 0);
}

TEST_F(ReportCli, WritesTheRunsReportAndReplacesAnOldOne) {
  const fs::path run = Copy("report_ok");
  fs::create_directories(run / "report");
  std::ofstream(run / "report" / "old.txt") << "old";
  const CommandResult r = RunCommand(kExe, "report " + run.string() + " --no-figures");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  for (const char* f :
       {"index.html", "data.js", "replay_data.js", "assets/pages.js", "assets/report.css"}) {
    EXPECT_TRUE(fs::exists(run / "report" / f)) << f;
  }
  EXPECT_FALSE(fs::exists(run / "report" / "old.txt"));
  for (const auto& e : fs::directory_iterator(run)) {
    EXPECT_EQ(e.path().filename().string().rfind(".report.", 0), std::string::npos) << e.path();
  }
  const std::string data = Slurp(run / "report" / "data.js");
  EXPECT_EQ(data.rfind("window.DWA3D_PAGE = {", 0), 0u);
  EXPECT_EQ(data.find("</"), std::string::npos);  // nothing can close the <script> early
}

// Each bad input: exit 2, one line naming the file, the old report left as it was.
void ExpectBad(const fs::path& dir, const std::string& file, const std::string& words) {
  fs::create_directories(dir / "report");
  std::ofstream(dir / "report" / "old.txt") << "old";
  const CommandResult r = RunCommand(kExe, "report " + dir.string() + " --no-figures");
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(words), std::string::npos) << r.err;
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_TRUE(fs::exists(dir / "report" / "old.txt"));
  EXPECT_FALSE(fs::exists(dir / "report" / "index.html"));
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename().string().rfind(".report.", 0), std::string::npos) << e.path();
  }
}

TEST_F(ReportCli, BadInputExits2NamingTheFileAndWritesNothing) {
  {
    const fs::path empty = *root_ / "empty";
    fs::create_directories(empty);
    ExpectBad(empty, empty.string(), "not a run, suite or sweep folder");
  }
  {
    const fs::path run = Copy("in_progress");
    fs::remove(run / "summary.json");
    ExpectBad(run, (run / "summary.json").string(), "still in progress");
  }
  {
    const fs::path run = Copy("truncated");
    const std::string t = Slurp(run / "trajectory.csv");
    std::ofstream(run / "trajectory.csv", std::ios::trunc) << t.substr(0, t.size() - 7);
    ExpectBad(run, (run / "trajectory.csv").string(), "truncated");
  }
  {
    const fs::path run = Copy("short");
    const std::string t = Slurp(run / "trajectory.csv");
    std::ofstream(run / "trajectory.csv", std::ios::trunc)
        << t.substr(0, t.size() / 2 + 1 + t.substr(t.size() / 2).find('\n'));
    ExpectBad(run, (run / "trajectory.csv").string(), "truncated");
  }
  {
    const fs::path run = Copy("replay_cut");
    const std::string b = Slurp(run / "replay.bin");
    std::ofstream(run / "replay.bin", std::ios::trunc | std::ios::binary)
        << b.substr(0, b.size() / 2);
    ExpectBad(run, (run / "replay.bin").string(), "truncated");
  }
  {
    const fs::path run = Copy("bad_summary");
    std::ofstream(run / "summary.json", std::ios::trunc) << "{\"outcome\": \"succ";
    ExpectBad(run, (run / "summary.json").string(), "malformed JSON");
  }
  {
    const CommandResult r = RunCommand(kExe, "report " + (*root_ / "no_such").string());
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("no_such: not a folder"), std::string::npos) << r.err;
  }
}

}  // namespace
