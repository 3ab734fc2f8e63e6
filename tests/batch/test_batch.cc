// The batch library without flying anything: sweep files into validated structs (and every kind
// of bad one as "file:line: key.path: reason"), sets applied together, the manifest and its JSON,
// shards, the Wilson interval, classification of a child's end, and the tables.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>

#include "dwa3d/sim/batch/manifest.h"
#include "dwa3d/sim/batch/results.h"
#include "dwa3d/test/run_command.h"

namespace dwa3d::sim::batch {
namespace {

namespace fs = std::filesystem;
const fs::path kData = fs::path(DWA3D_SOURCE_DIR) / "tests" / "data" / "batch";

SweepFile Parse(const std::string& text) { return ParseSweepFile(text, "sweep.yaml", kData); }

std::string Message(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const SweepError& e) {
    return e.what();
  }
  return "(no SweepError)";
}

using dwa3d::testing::FreshTempDir;

std::string Shortest(double v) {
  char buf[64];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

using dwa3d::testing::Slurp;

const char* kGrid = R"(name: grid
scenarios: [tiny.yaml]
set: {time_limit_s: 5}
grid:
  - dwa.k_psi: [0.2, 0.3, 0.4]
    dwa.k_z: [0.8, 0.7, 0.6]
  - dwa.r_search_m: [1.0, 1.5]
seeds: {first: 7, count: 2}
timeout_s: 30
)";

TEST(BatchSweepFile, ParsesAxesSeedsAndValuesWithTheirLines) {
  const SweepFile s = Parse(kGrid);
  EXPECT_EQ(s.name, "grid");
  ASSERT_EQ(s.scenarios.size(), 1u);
  EXPECT_EQ(s.scenarios[0].file, kData / "tiny.yaml");
  ASSERT_EQ(s.fixed.size(), 1u);
  EXPECT_EQ(s.fixed[0].first, "time_limit_s");
  EXPECT_EQ(s.fixed[0].second.text, "5");
  ASSERT_EQ(s.grid.size(), 2u);
  EXPECT_EQ(s.grid[0].keys, (std::vector<std::string>{"dwa.k_psi", "dwa.k_z"}));
  EXPECT_EQ(s.grid[0].size(), 3u);
  EXPECT_EQ(s.grid[0].values[1][2].text, "0.6");
  EXPECT_EQ(s.grid[0].values[1][2].line, 6);
  EXPECT_EQ(s.grid[1].values[0][1].text, "1.5");
  EXPECT_EQ(s.seeds, (std::vector<std::uint64_t>{7, 8}));
  EXPECT_EQ(s.timeout_s, 30.0);
  EXPECT_EQ(s.content_hash, ContentHash(kGrid));
}

TEST(BatchSweepFile, ListAndMapValuesBecomeFlowYaml) {
  const SweepFile s = Parse(
      "name: v\nscenarios: [tiny.yaml]\ngrid:\n  - mission.goal_W: [[0.5, 0, 1], [0.6, 0, 1]]\n");
  EXPECT_EQ(s.grid[0].values[0][0].text, "[0.5, 0, 1]");
}

TEST(BatchSweepFile, BadFilesNameFileLineAndKey) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"name: x\nscenarios: [tiny.yaml]\nseed: [1]\n", "sweep.yaml:3: seed: unknown key"},
      {"scenarios: [tiny.yaml]\n", "sweep.yaml:1: name: required"},
      {"name: x\n", "sweep.yaml:1: scenarios: required"},
      {"name: x\nscenarios: [tiny.yaml, no_such.yaml]\n",
       "sweep.yaml:2: scenarios.1: no_such.yaml: no such file"},
      {"name: x\nscenarios: [tiny.yaml, ./tiny.yaml]\n", "sweep.yaml:2: scenarios.1: listed twice"},
      {"name: x\nscenarios: [tiny.yaml]\ngrid:\n  - {dwa.k_psi: [0.2, 0.3], dwa.k_z: [0.8]}\n",
       "sweep.yaml:4: grid.0.dwa.k_z: zipped with dwa.k_psi: 1 values, expected 2"},
      {"name: x\nscenarios: [tiny.yaml]\ngrid:\n  - dwa.k_psi: []\n",
       "sweep.yaml:4: grid.0.dwa.k_psi: expected a non-empty list"},
      {"name: x\nscenarios: [tiny.yaml]\nset: {dwa.k_z: 0.3}\ngrid:\n  - dwa.k_z: [1, 2]\n",
       "sweep.yaml:5: grid.0.dwa.k_z: 'dwa.k_z' is set twice"},
      {"name: x\nscenarios: [tiny.yaml]\ngrid:\n  - seed: [1, 2]\n",
       "sweep.yaml:4: grid.0.seed: runs take their seeds from seeds:"},
      {"name: x\nscenarios: [tiny.yaml]\nseeds: [1, -2]\n",
       "sweep.yaml:3: seeds.1: expected a non-negative integer"},
      {"name: x\nscenarios: [tiny.yaml]\nseeds: [4, 4]\n", "sweep.yaml:3: seeds.1: repeated seed"},
      {"name: x\nscenarios: [tiny.yaml]\nseeds: {first: 1}\n",
       "sweep.yaml:3: seeds.count: required"},
      {"name: x\nscenarios: [tiny.yaml]\ntimeout_s: -1\n",
       "sweep.yaml:3: timeout_s: expected a positive"},
      {"name: x\nscenarios: [tiny.yaml]\nset: {dwa..k_z: 1}\n", "sweep.yaml:3: set.dwa..k_z: "},
      {"name: x\nscenarios: [tiny.yaml]\nset: {time_limit_s: ~}\n",
       "sweep.yaml:3: set.time_limit_s: a value is required"},
      {"name: x\nname: y\n", "sweep.yaml:2: name: duplicate key"},
      {"name: [x\n", "sweep.yaml:2: (yaml): "},
      {"- a\n", "sweep.yaml:1: (document): must be a mapping"},
  };
  for (const auto& [text, expected] : cases) {
    const std::string m = Message([&] { Parse(text); });
    EXPECT_EQ(m.rfind(expected, 0), 0u) << text << "\n -> " << m;
  }
  EXPECT_EQ(Message([] { LoadSweepFile(kData / "no_such_sweep.yaml"); }),
            (kData / "no_such_sweep.yaml").string() + ":1: (file): cannot open");
}

TEST(BatchSweepFile, ValuesTheScenarioRejectsAreReportedAtTheirLine) {
  const SweepFile s = Parse(
      "name: x\nscenarios: [tiny.yaml]\ngrid:\n  - dwa.k_psi: [0.2]\n    dwa.k_z: [0.8]\n"
      "  - dwa.r_search_m: [1.0,\n      -3]\n");
  const std::string m = Message([&] { BuildManifest(s, "v"); });
  EXPECT_EQ(m.rfind("sweep.yaml:7: grid.1.dwa.r_search_m.1: tiny.yaml does not accept it: "
                    "dwa.r_search_m",
                    0),
            0u)
      << m;
  const SweepFile unknown = Parse("name: x\nscenarios: [tiny.yaml]\nset:\n  dwa.nope: 1\n");
  const std::string u = Message([&] { BuildManifest(unknown, "v"); });
  EXPECT_EQ(u.rfind("sweep.yaml:4: set.dwa.nope: tiny.yaml does not accept it: dwa.nope: unknown "
                    "key",
                    0),
            0u)
      << u;
}

TEST(BatchApplySets, CoupledKeysGoInTogether) {
  const world::Scenario base = world::LoadScenario(kData / "tiny.yaml");
  world::Scenario one_by_one = base;
  EXPECT_THROW(world::ApplyOverride(&one_by_one, "dwa.k_psi=0.7"), world::ScenarioError)
      << "one at a time the weights do not sum to 1";
  const world::Scenario s =
      ApplySets(base, {"dwa.k_psi=0.7", "dwa.r_search_m=1.25", "dwa.k_z=0.3"});
  EXPECT_DOUBLE_EQ(s.planner.navigator.dwa.k_psi, 0.7);
  EXPECT_DOUBLE_EQ(s.planner.navigator.dwa.k_z, 0.3);
  EXPECT_DOUBLE_EQ(s.planner.navigator.dwa.r_search_m, 1.25);
  EXPECT_THROW(ApplySets(base, {"dwa.k_psi=0.7", "dwa.k_z=0.4"}), world::ScenarioError);
}

TEST(BatchApplySets, EqualsOneByOneWhereThatWorks) {
  const world::Scenario base = world::LoadScenario(kData / "tiny.yaml");
  const std::vector<std::string> sets = {"world.obstacles.post.radius_m=0.15",
                                         "time_limit_s=7",
                                         "world.obstacles.0.pos_W=[0, 1.0, 1]",
                                         "sensors.lidar.faults.range_noise=true",
                                         "sensors.rangefinder.range_noise=true",
                                         "dwa.preset=vertical",
                                         "dwa.v_max_x_mps=0.5",
                                         "mission.goal_W=[0.7, 0, 1]"};
  world::Scenario expected = base;
  for (const std::string& kv : sets) world::ApplyOverride(&expected, kv);
  const world::Scenario got = ApplySets(base, sets);
  EXPECT_TRUE(got == expected) << world::EffectiveScenarioYaml(got);
  EXPECT_EQ(got.world.obstacles[0].radius_m, 0.15);
  EXPECT_TRUE(got.sensors.lidar.faults.range_noise);
  EXPECT_TRUE(got.sensors.rangefinder.range_noise);
}

TEST(BatchManifest, ExpandsScenarioThenGridThenSeedsDeterministically) {
  const SweepFile s = Parse(kGrid);
  const Manifest m = BuildManifest(s, "test-version");
  ASSERT_EQ(m.runs.size(), 3u * 2u * 2u);
  EXPECT_EQ(m.param_keys, (std::vector<std::string>{"dwa.k_psi", "dwa.k_z", "dwa.r_search_m"}));
  // The last axis fastest, then seeds.
  EXPECT_EQ(m.runs[0].id, "0000-tiny-s7");
  EXPECT_EQ(m.runs[1].id, "0001-tiny-s8");
  EXPECT_EQ(m.runs[1].point, 0u);
  EXPECT_EQ(m.runs[2].params,
            (std::vector<std::pair<std::string, std::string>>{
                {"dwa.k_psi", "0.2"}, {"dwa.k_z", "0.8"}, {"dwa.r_search_m", "1.5"}}));
  EXPECT_EQ(m.runs[2].point, 1u);
  EXPECT_EQ(m.runs[11].params[0].second, "0.4");
  EXPECT_EQ(m.runs[11].sets.front(), "time_limit_s=5");
  EXPECT_EQ(m.runs[0].scenario_hash, FileContentHash(kData / "tiny.yaml"));
  EXPECT_EQ(m.program_version, "test-version");

  std::string why;
  EXPECT_TRUE(SamePlan(m, BuildManifest(s, "test-version"), &why)) << why;
  Shard shard;
  const Manifest back = ManifestFromJson(ToJson(m, Shard{2, 3}), "m.json", &shard);
  EXPECT_TRUE(SamePlan(m, back, &why)) << why;
  EXPECT_EQ(shard.index, 2u);
  EXPECT_EQ(shard.count, 3u);
  EXPECT_FALSE(SamePlan(m, BuildManifest(s, "other"), &why));
  EXPECT_NE(why.find("program version"), std::string::npos);
  Manifest changed = m;
  changed.runs[3].scenario_hash = "0";
  EXPECT_FALSE(SamePlan(m, changed, &why));
  EXPECT_NE(why.find("changed since"), std::string::npos) << why;
  EXPECT_THROW(ManifestFromJson(nlohmann::json{{"format", "x"}}, "m.json", nullptr), SweepError);

  // The resolved scenario carries the run's values and seed.
  const world::Scenario r = ResolveScenario(s, m.runs[11]);
  EXPECT_DOUBLE_EQ(r.planner.navigator.dwa.k_psi, 0.4);
  EXPECT_DOUBLE_EQ(r.planner.navigator.dwa.r_search_m, 1.5);
  EXPECT_EQ(r.seed, 8u);
  EXPECT_DOUBLE_EQ(r.time_limit_s, 5.0);
}

TEST(BatchShard, EveryRunInExactlyOneShard) {
  const Manifest m = BuildManifest(Parse(kGrid), "v");
  for (std::size_t n = 1; n <= 5; ++n) {
    std::vector<int> hits(m.runs.size());
    for (std::size_t k = 1; k <= n; ++k) {
      const Shard s = ParseShard(std::to_string(k) + "/" + std::to_string(n));
      for (const PlannedRun& r : m.runs) hits[r.index] += s.Contains(r) ? 1 : 0;
    }
    for (const int h : hits) EXPECT_EQ(h, 1) << "N = " << n;
  }
  for (const char* bad : {"0/2", "3/2", "1/0", "2", "a/b", "1/2x", "/2"}) {
    EXPECT_THROW(ParseShard(bad), std::invalid_argument) << bad;
  }
}

TEST(BatchStats, WilsonIntervalAndMedian) {
  // Reference values (Wilson score interval, z = 1.96).
  Interval i = WilsonInterval(0, 10);
  EXPECT_NEAR(i.low, 0.0, 1e-12);
  EXPECT_NEAR(i.high, 0.2775, 1e-4);
  i = WilsonInterval(5, 10);
  EXPECT_NEAR(i.low, 0.2366, 1e-4);
  EXPECT_NEAR(i.high, 0.7634, 1e-4);
  i = WilsonInterval(10, 10);
  EXPECT_NEAR(i.low, 0.7225, 1e-4);
  EXPECT_NEAR(i.high, 1.0, 1e-12);
  i = WilsonInterval(45, 50);
  EXPECT_NEAR(i.low, 0.7864, 1e-4);
  EXPECT_NEAR(i.high, 0.9565, 1e-4);
  i = WilsonInterval(0, 0);
  EXPECT_EQ(i.low, 0.0);
  EXPECT_EQ(i.high, 1.0);
  EXPECT_TRUE(std::isnan(Median({})));
  EXPECT_EQ(Median({3, 1, 2}), 2.0);
  EXPECT_EQ(Median({4, 1, 3, 2}), 2.5);
}

TEST(BatchContentHash, IsFnv1a64) {
  EXPECT_EQ(ContentHash(""), "cbf29ce484222325");
  EXPECT_EQ(ContentHash("a"), "af63dc4c8601ec8c");
  EXPECT_EQ(ContentHash("foobar"), "85944171f73967e8");
}

nlohmann::json Summary(const std::string& verdict) {
  return {{"outcome", verdict == "pass" ? "success" : "timeout"},
          {"verdict", verdict},
          {"reason", verdict == "pass" ? "every goal reached" : "time limit reached"},
          {"failures", verdict == "pass" ? nlohmann::json::array()
                                         : nlohmann::json::array({"outcome timeout"})},
          {"time_to_goal_s", verdict == "pass" ? nlohmann::json(4.5) : nlohmann::json()},
          {"path_length_m", 1.0},
          {"min_clearance_m", 0.4},
          {"cycle_time_s", {{"dwa3d", {{"median", 0.01}, {"max", 0.02}}}}},
          {"avoidance", {{{"obstacle", "post"}, {"expected", "beside"}, {"observed", "over"}}}}};
}

ChildOutcome Exited(int code) {
  ChildOutcome o;
  o.end = ChildEnd::kExited;
  o.exit_code = code;
  o.stderr_tail = "a line\n";
  return o;
}

TEST(BatchClassify, EveryStatus) {
  PlannedRun run;
  run.id = "0000-x-s1";
  EXPECT_EQ(Classify(run, Exited(0), Summary("pass")).status, RunStatus::kPass);
  EXPECT_EQ(Classify(run, Exited(0), Summary("pass")).stderr_tail, "");
  const RunRecord fail = Classify(run, Exited(1), Summary("fail"));
  EXPECT_EQ(fail.status, RunStatus::kFail);
  EXPECT_EQ(fail.reason, "time limit reached; outcome timeout");
  EXPECT_EQ(fail.stderr_tail, "a line\n");
  EXPECT_EQ(Classify(run, Exited(2), nullptr).status, RunStatus::kError);
  EXPECT_EQ(Classify(run, Exited(3), nullptr).reason, "internal error (exit 3)");
  EXPECT_EQ(Classify(run, Exited(0), nullptr).status, RunStatus::kError) << "no summary";
  EXPECT_EQ(Classify(run, Exited(1), Summary("pass")).status, RunStatus::kError);
  ChildOutcome crash;
  crash.end = ChildEnd::kSignaled;
  crash.signal = SIGSEGV;
  const RunRecord c = Classify(run, crash, nullptr);
  EXPECT_EQ(c.status, RunStatus::kCrash);
  EXPECT_EQ(c.reason, "killed by SIGSEGV");
  ChildOutcome hang;
  hang.end = ChildEnd::kTimedOut;
  hang.signal = SIGKILL;
  hang.timeout_s = 20;
  EXPECT_EQ(Classify(run, hang, nullptr).status, RunStatus::kTimeout);
  EXPECT_NE(Classify(run, hang, nullptr).reason.find("20 s"), std::string::npos);
  ChildOutcome none;
  none.error = "cannot start x";
  EXPECT_EQ(Classify(run, none, nullptr).status, RunStatus::kError);
}

TEST(BatchResults, RecordRoundTripAndTables) {
  const fs::path dir = FreshTempDir("batch_tables");
  Manifest m = BuildManifest(Parse(kGrid), "v");
  std::map<std::string, RunRecord> records;
  for (const PlannedRun& r : m.runs) {
    if (r.index == 5) continue;  // a run without a record
    RunRecord rec =
        Classify(r, Exited(r.index % 2 ? 1 : 0), Summary(r.index % 2 ? "fail" : "pass"));
    rec.wall_s = 1.5;
    fs::create_directories(dir / RunFolder(r));
    std::ofstream(dir / RunFolder(r) / "result.json") << ToJson(rec, r).dump(2);
    const auto back = ReadRecord(dir / RunFolder(r) / "result.json", r);
    ASSERT_TRUE(back.has_value());
    EXPECT_EQ(back->status, rec.status);
    EXPECT_EQ(back->metrics, rec.metrics);
    records.emplace(r.id, *back);
  }
  EXPECT_FALSE(ReadRecord(dir / RunFolder(m.runs[5]) / "result.json", m.runs[5]).has_value());
  EXPECT_FALSE(ReadRecord(dir / RunFolder(m.runs[0]) / "result.json", m.runs[1]).has_value())
      << "another run's record";

  const Accounting a = WriteSweepResults(dir, m, Shard{}, records);
  EXPECT_EQ(a.planned, 12u);
  EXPECT_EQ(a.pass, 6u);
  EXPECT_EQ(a.fail, 5u);
  EXPECT_EQ(a.missing, 1u);
  EXPECT_FALSE(a.Balanced());
  const std::string table = Slurp(dir / "results.csv");
  EXPECT_EQ(table.substr(0, table.find('\n')),
            "index,id,scenario,seed,dwa.k_psi,dwa.k_z,dwa.r_search_m,status,exit_code,signal,"
            "reason,outcome,verdict,time_to_goal_s,path_length_m,min_clearance_m,"
            "mean_speed_xy_mps,emergency_brakes,replans,avoidance.post,dwa3d_median_s,"
            "dwa3d_max_s,real_time_factor,wall_s,folder");
  EXPECT_NE(table.find("\n0,0000-tiny-s7,tiny.yaml,7,0.2,0.8,1.0,pass,0,,,success,pass,4.5,1,0.4,"
                       ",,,over,0.01,0.02,,1.5,runs/0000-tiny-s7\n"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("\n5,0005-tiny-s8,tiny.yaml,8,0.3,0.7,1.0,missing,"), std::string::npos);
  const std::string points = Slurp(dir / "points.csv");
  // Point 0: runs 0 (pass) and 1 (fail); Wilson for 1 of 2.
  const Interval ci = WilsonInterval(1, 2);
  const std::string row = "\n0,tiny.yaml,0.2,0.8,1.0,2,1,1,0,0,0,0.5," + Shortest(ci.low) + "," +
                          Shortest(ci.high) + ",4.5,1,0.4,over,0.01\n";
  EXPECT_NE(points.find(row), std::string::npos) << points << "\nwanted" << row;
  const auto summary = nlohmann::json::parse(Slurp(dir / "sweep.json"));
  EXPECT_EQ(summary["missing"], 1);
  EXPECT_FALSE(summary["balanced"].get<bool>());
  // A shard's tables hold its runs only.
  const Accounting half = WriteSweepResults(dir, m, ParseShard("1/2"), records);
  EXPECT_EQ(half.planned, 6u);
  EXPECT_TRUE(half.Balanced());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dwa3d::sim::batch
