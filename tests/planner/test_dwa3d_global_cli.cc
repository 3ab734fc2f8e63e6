// dwa3d-global as a user runs it: the output schema, no_path, determinism across processes, and
// bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "support/run_command.h"

namespace {

namespace fs = std::filesystem;
using dwa3d::testing::CommandResult;
using nlohmann::json;

const fs::path kExe = fs::path(DWA3D_BIN_DIR) / "dwa3d-global";
const fs::path kCases = fs::path(DWA3D_SOURCE_DIR) / "tests" / "data" / "global";

json Case(const std::string& name) { return json::parse(dwa3d::testing::Slurp(kCases / name)); }

CommandResult RunCase(const json& c, const std::string& name, const std::string& extra = "") {
  return dwa3d::testing::RunCommand(
      kExe, "--case " + dwa3d::testing::WriteTemp(name, c.dump()).string() + " " + extra);
}

void ExpectBadInput(const json& c, const std::string& name, const std::string& expected) {
  const CommandResult r = RunCase(c, name);
  EXPECT_EQ(r.exit_code, 2) << name;
  EXPECT_TRUE(r.out.empty()) << name << ": " << r.out;
  EXPECT_NE(r.err.find(expected), std::string::npos) << name << ": " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << name << ": " << r.err;
}

TEST(Dwa3dGlobalCli, PrintsThePathSchema) {
  for (const char* variant : {"naive", "rrt_star", "rrt_star_size_aware"}) {
    json c = Case("wall.json");
    c["planner"]["variant"] = variant;
    c["planner"]["max_iterations"] = 500;
    const CommandResult r = RunCase(c, variant);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const json d = json::parse(r.out);
    EXPECT_EQ(d["status"], "ok") << variant;
    ASSERT_GE(d["path"].size(), 2u);
    EXPECT_EQ(d["path"][0], c["start"]);
    EXPECT_EQ(d["path"].back(), c["goal"]);
    for (const char* key : {"cost", "length_m", "planning_time_s"}) {
      EXPECT_TRUE(d[key].is_number()) << variant << " " << key;
    }
  }
}

TEST(Dwa3dGlobalCli, NoPathIsExitZero) {
  json c = Case("wall.json");
  c["goal"] = {-0.05, 0.05, 0.5};  // inside the wall
  const CommandResult r = RunCase(c, "nopath");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json d = json::parse(r.out);
  EXPECT_EQ(d["status"], "no_path");
  EXPECT_TRUE(d["path"].empty());
}

TEST(Dwa3dGlobalCli, SameCaseAndSeedGiveByteIdenticalOutputInTwoProcesses) {
  for (const char* variant : {"rrt_star", "rrt_star_size_aware"}) {
    json c = Case("narrow_gaps.json");
    c["planner"]["variant"] = variant;
    const CommandResult a = RunCase(c, std::string("det_") + variant, "--no-timing");
    const CommandResult b = RunCase(c, std::string("det_") + variant, "--no-timing");
    ASSERT_EQ(a.exit_code, 0) << a.err;
    EXPECT_FALSE(json::parse(a.out).contains("planning_time_s"));
    EXPECT_EQ(a.out, b.out) << variant;
    c["planner"]["seed"] = 8;
    const CommandResult other = RunCase(c, std::string("det2_") + variant, "--no-timing");
    EXPECT_NE(a.out, other.out) << variant << ": another seed, another tree";
  }
}

TEST(Dwa3dGlobalCli, BadInput) {
  json c = Case("wall.json");
  c["planner"]["variant"] = "prm";
  ExpectBadInput(c, "variant", "planner.variant: must be");
  c = Case("wall.json");
  c["planner"]["colour"] = 1;
  ExpectBadInput(c, "unknown", "planner.colour: unknown key");
  c = Case("wall.json");
  c.erase("goal");
  ExpectBadInput(c, "missing", "goal: missing");
  c = Case("wall.json");
  c["planner"]["seed"] = 1.5;
  ExpectBadInput(c, "seed", "planner.seed: must be a whole number");
  c = Case("wall.json");
  c["planner"]["time_limit_s"] = -1;
  ExpectBadInput(c, "time", "planner.time_limit_s: must be finite and > 0");
  c = Case("wall.json");
  c["start"] = {-5.0, 0.0, 1.0};
  ExpectBadInput(c, "bounds", "start: lies outside planner.bounds");
  c = Case("wall.json");
  c["map"]["occupied"][0] = {0, "x", 0};
  ExpectBadInput(c, "occ", "map.occupied[0][1]: must be a number");
}

}  // namespace
