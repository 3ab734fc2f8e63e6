// dwa3d-global as a user runs it: the output schema, no_path, determinism across processes, and
// bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "dwa3d/test/run_command.h"

namespace {

namespace fs = std::filesystem;
using dwa3d::testing::CommandResult;
using nlohmann::json;

const fs::path kGlobalExe = fs::path(DWA3D_BIN_DIR) / "dwa3d-global";
const fs::path kGlobalCases = fs::path(DWA3D_SOURCE_DIR) / "tests" / "data" / "global";

json Case(const std::string& name) {
  return json::parse(dwa3d::testing::Slurp(kGlobalCases / name));
}

CommandResult RunCase(const json& c, const std::string& name, const std::string& extra = "") {
  return dwa3d::testing::RunCommand(
      kGlobalExe, "--case " + dwa3d::testing::WriteTemp(name, c.dump()).string() + " " + extra);
}

void ExpectGlobalBadInput(const json& c, const std::string& name, const std::string& expected) {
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

// Issue 16: a seed and max_iterations 20000 gave different paths in two processes, because the
// default time limit (1 s of wall clock) ended the search first and the output did not say so.
// Now a case with an iteration budget and no time limit gets the 30 s safety net, the output
// names what ended the search, and a time limit that ends it is warned about.
TEST(Dwa3dGlobalCli, AnIterationBudgetDecidesTheSeededPathInTwoProcesses) {
  json c = Case("narrow_gaps.json");
  c["planner"]["max_iterations"] = 20000;
  c["planner"].erase("time_limit_s");
  const CommandResult a = RunCase(c, "budget_a", "--no-timing");
  const CommandResult b = RunCase(c, "budget_b", "--no-timing");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const json d = json::parse(a.out);
  EXPECT_EQ(d["ended_by"], "iterations");
  EXPECT_EQ(d["iterations"], 20000);
  EXPECT_EQ(d["status"], "ok");
  EXPECT_EQ(a.out, b.out) << "the same path, byte for byte";
  EXPECT_TRUE(a.err.empty()) << a.err;
}

TEST(Dwa3dGlobalCli, SaysWhenTheWallClockEndedTheSearch) {
  json c = Case("narrow_gaps.json");
  c["planner"]["max_iterations"] = 0;  // the time limit is the only ending
  c["planner"]["time_limit_s"] = 0.05;
  const CommandResult r = RunCase(c, "timed", "--no-timing");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["ended_by"], "time_limit");
  EXPECT_NE(r.err.find("warning: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("planner.time_limit_s (0.05 s of wall-clock time) ended the search"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  c["planner"]["variant"] = "naive";
  EXPECT_EQ(json::parse(RunCase(c, "naive", "--no-timing").out)["ended_by"], "none");
}

TEST(Dwa3dGlobalCli, BadInput) {
  json c = Case("wall.json");
  c["planner"]["variant"] = "prm";
  ExpectGlobalBadInput(c, "variant", "planner.variant: must be");
  c = Case("wall.json");
  c["planner"]["colour"] = 1;
  ExpectGlobalBadInput(c, "unknown", "planner.colour: unknown key");
  c = Case("wall.json");
  c.erase("goal");
  ExpectGlobalBadInput(c, "missing", "goal: missing");
  c = Case("wall.json");
  c["planner"]["seed"] = 1.5;
  ExpectGlobalBadInput(c, "seed", "planner.seed: must be a whole number");
  c = Case("wall.json");
  c["planner"]["time_limit_s"] = -1;
  ExpectGlobalBadInput(c, "time", "planner.time_limit_s: must be in (0, 3600], got -1");
  c = Case("wall.json");
  c["start"] = {-5.0, 0.0, 1.0};
  ExpectGlobalBadInput(c, "bounds", "start: lies outside planner.bounds");
  c = Case("wall.json");
  c["map"]["occupied"][0] = {0, "x", 0};
  ExpectGlobalBadInput(c, "occ", "map.occupied[0][1]: must be a number");
  // Absurd sizes (issue 16): refused, naming the key and its line.
  c = Case("wall.json");
  c["planner"]["bounds"]["max"] = {1e308, 3, 3};
  ExpectGlobalBadInput(c, "huge_bounds", "planner.bounds: must lie within +-1e4 m");
  c = Case("wall.json");
  c["planner"]["bounds"] = {{"min", {-500, -500, 0}}, {"max", {500, 500, 50}}};
  ExpectGlobalBadInput(c, "grid", "planner.bounds: the planning grid would have");
  c = Case("wall.json");
  c["planner"]["range_m"] = 1e-9;
  ExpectGlobalBadInput(c, "step", "planner.range_m: must be 0 (OMPL's choice) or in [0.01, 1e4] m");
  c = Case("wall.json");
  c["start"] = {1e300, 0, 0.7};
  ExpectGlobalBadInput(c, "far_start", "start[0]: must lie within");
}

}  // namespace
