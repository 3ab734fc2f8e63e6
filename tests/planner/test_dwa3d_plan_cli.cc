// dwa3d-plan as a user runs it: the output schema, --candidates, and each kind of bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "dwa3d/test/run_command.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using Result = dwa3d::testing::CommandResult;
using dwa3d::testing::Slurp;

const fs::path kPlanExe = fs::path(DWA3D_BIN_DIR) / "dwa3d-plan";
const fs::path kPlanCases = fs::path(DWA3D_SOURCE_DIR) / "tests" / "data" / "cases";

Result RunPlan(const std::string& args) { return dwa3d::testing::RunCommand(kPlanExe, args); }

fs::path WriteCase(const std::string& name, const std::string& text) {
  return dwa3d::testing::WriteTemp(name, text);
}

json OpenSpace() { return json::parse(Slurp(kPlanCases / "open_space.json")); }

void ExpectPlanBadInput(const json& j, const std::string& name, const std::string& expected) {
  const Result r = RunPlan("--case " + WriteCase(name, j.dump()).string());
  EXPECT_EQ(r.exit_code, 2) << name;
  EXPECT_TRUE(r.out.empty()) << name << ": " << r.out;
  EXPECT_NE(r.err.find(expected), std::string::npos) << name << ": stderr was " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << name << ": " << r.err;
}

TEST(Dwa3dPlanCli, PrintsTheDecisionSchema) {
  const Result r = RunPlan("--case " + (kPlanCases / "wall_ahead_vertical.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json d = json::parse(r.out);
  for (const char* key : {"command", "emergency_brake", "score", "terms", "dist_min", "candidates",
                          "admissible", "warnings"}) {
    EXPECT_TRUE(d.contains(key)) << key;
  }
  for (const char* key : {"vx", "vz", "wz"}) EXPECT_TRUE(d["command"][key].is_number()) << key;
  for (const char* key : {"head_psi", "head_z", "dist", "vel"}) {
    EXPECT_TRUE(d["terms"][key].is_number()) << key;
  }
  EXPECT_FALSE(d.contains("evaluated"));
  EXPECT_EQ(d["candidates"].get<int>(), 225);
  EXPECT_GT(d["command"]["vz"].get<double>(), 0.0);  // the vertical preset climbs the wall
  EXPECT_DOUBLE_EQ(d["command"]["wz"].get<double>(), 0.0);
  EXPECT_TRUE(d["warnings"].empty());
}

TEST(Dwa3dPlanCli, CandidatesListsEveryCandidate) {
  const Result r = RunPlan("--case " + (kPlanCases / "open_space.json").string() + " --candidates");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json d = json::parse(r.out);
  ASSERT_TRUE(d["evaluated"].is_array());
  EXPECT_EQ(d["evaluated"].size(), d["candidates"].get<size_t>());
  double best = -1;
  for (const json& c : d["evaluated"]) {
    for (const char* key :
         {"vx", "vz", "wz", "admissible", "head_psi", "head_z", "dist", "vel", "g"}) {
      EXPECT_TRUE(c.contains(key)) << key;
    }
    if (c["admissible"].get<bool>()) best = std::max(best, c["g"].get<double>());
  }
  EXPECT_NEAR(best, d["score"].get<double>(), 1e-9);
}

TEST(Dwa3dPlanCli, ValidationWarningsAreReported) {
  json j = OpenSpace();
  j["params"] = {{"r_search_m", 1.0}};  // r_search (1 - lambda_theta) = 0.25 < H_drone
  const Result r = RunPlan("--case " + WriteCase("warn", j.dump()).string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json d = json::parse(r.out);
  ASSERT_EQ(d["warnings"].size(), 1u);
  EXPECT_NE(d["warnings"][0].get<std::string>().find("lambda_theta"), std::string::npos);
}

TEST(Dwa3dPlanCli, CastBackendsGiveTheSameOutput) {
  json j = json::parse(Slurp(kPlanCases / "wall_ahead_vertical.json"));
  std::string outputs[2];
  for (int i = 0; i < 2; ++i) {
    j["params"]["cast_backend"] = i == 0 ? "dense" : "octomap";
    const Result r = RunPlan("--case " + WriteCase("backend", j.dump()).string() + " --candidates");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    outputs[i] = r.out;
  }
  EXPECT_EQ(outputs[0], outputs[1]);
  j["params"]["cast_backend"] = "embree";
  ExpectPlanBadInput(j, "bad_backend", "params.cast_backend");
  j["params"]["cast_backend"] = 1;
  ExpectPlanBadInput(j, "bad_backend_type", "params.cast_backend");
}

TEST(Dwa3dPlanCli, MalformedJsonNamesFileAndLine) {
  const fs::path p = WriteCase("malformed", "{\n  \"state\": {\n    \"yaw\": 0,,\n  }\n}\n");
  const Result r = RunPlan("--case " + p.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find(p.string() + ":3:"), std::string::npos) << r.err;
}

TEST(Dwa3dPlanCli, UnknownKey) {
  json j = OpenSpace();
  j["state"]["colour"] = "red";
  ExpectPlanBadInput(j, "unknown", "state.colour: unknown key");
  j = OpenSpace();
  j["params"] = {{"alpah", 0.3}};
  ExpectPlanBadInput(j, "unknown_param", "params.alpah: unknown key");
}

TEST(Dwa3dPlanCli, MissingKey) {
  json j = OpenSpace();
  j.erase("subgoal");
  ExpectPlanBadInput(j, "missing", "subgoal: missing");
  j = OpenSpace();
  j["state"]["velocity"].erase("wz");
  ExpectPlanBadInput(j, "missing_wz", "state.velocity.wz: missing");
}

TEST(Dwa3dPlanCli, WrongType) {
  json j = OpenSpace();
  j["state"]["yaw"] = "north";
  ExpectPlanBadInput(j, "type_yaw", "state.yaw: must be a number");
  j = OpenSpace();
  j["subgoal"] = {1, 2};
  ExpectPlanBadInput(j, "type_goal", "subgoal: must be an array of 3 numbers");
  j = OpenSpace();
  j["params"] = {{"unknown_is_obstacle", 1}};
  ExpectPlanBadInput(j, "type_bool", "params.unknown_is_obstacle: must be true or false");
}

TEST(Dwa3dPlanCli, NonFiniteNumber) {
  // JSON has no NaN; an overflowing literal is how infinity reaches a parser.
  std::string text = OpenSpace().dump(1);
  const std::size_t at = text.find("\"yaw\": 0.0");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 10, "\"yaw\": 1e999");
  const fs::path p = WriteCase("inf", text);
  const Result r = RunPlan("--case " + p.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty());
  const std::string line = std::to_string(std::count(text.begin(), text.begin() + at, '\n') + 1);
  EXPECT_NE(r.err.find(p.string() + ":" + line + ":"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("yaw: 1e999 is not a finite number"), std::string::npos) << r.err;
}

TEST(Dwa3dPlanCli, InvalidParameter) {
  json j = OpenSpace();
  j["params"] = {{"alpha", 0.5}};
  ExpectPlanBadInput(j, "sum", "params.alpha+beta+gamma: must sum to 1");
  j["params"] = {{"r_search_m", 0.3}};
  ExpectPlanBadInput(j, "rsearch", "params.r_search_m: must be > r_drone_m");
}

TEST(Dwa3dPlanCli, MissingFileAndMissingOption) {
  Result r = RunPlan("--case /nonexistent/case.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find("/nonexistent/case.json"), std::string::npos);
  r = RunPlan("");
  EXPECT_EQ(r.exit_code, 2);
}

}  // namespace
