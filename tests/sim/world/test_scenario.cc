// Scenario files: the paper's wall scenarios, defaults, the effective-YAML round trip, overrides,
// and every kind of bad file giving ScenarioError "file:line: key.path: reason".
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "dwa3d/sim/world/scenario.h"

namespace dwa3d::sim::world {
namespace {

namespace fs = std::filesystem;
const fs::path kSource = DWA3D_SOURCE_DIR;

std::string Message(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "(no ScenarioError)";
}

// Every kind of scenario feature set to a non-default value.
const char* kFull = R"(name: full
description: "every key: \"quoted\""
seed: 12345678901
initial_hover_s: 2
stuck_after_s: 20
time_limit_s: 90.5
world:
  arena: {type: tunnel, min_W: [-10, -2, 0], max_W: [30, 2, 4], wall_thickness_m: 0.2, ceiling: false}
  obstacles:
    - {name: b, type: box, pos_W: [1, 0, 0.5], yaw_rad: 0.3, size_m: [1, 0.5, 1]}
    - {name: c, type: cylinder, pos_W: [2, 1, 0.5], radius_m: 0.2, height_m: 1}
    - {name: s, type: sphere, pos_W: [3, 0, 2], radius_m: 0.3}
    - {name: w, type: wall, pos_W: [4, 0, 0], length_m: 1.5, thickness_m: 0.3, height_m: 1}
    - {name: r, type: ring, pos_W: [5, 0, 1.5], radius_m: 0.7, tube_radius_m: 0.05, axis_W: [1, 0, 0], segments: 16}
    - {name: p, type: pipe, from_W: [6, -1, 0.1], to_W: [6, 1, 0.1], radius_m: 0.1}
    - {name: sl, type: slope, pos_W: [8, 0, 0.2], size_m: [4, 3, 0.1], pitch_rad: -0.1}
    - {name: room, type: room, pos_W: [20, 0, 0], size_m: [4, 3, 2.5], thickness_m: 0.2, door_side: "+y", door_width_m: 1, door_height_m: 2, door_offset_m: 0.5, ceiling: true}
  moving_obstacles:
    - {name: robot, shape: cylinder, radius_m: 0.2, height_m: 1.2, waypoints_W: [[3, 1.5, 0.6], [3, -1.5, 0.6]], speed_mps: 0.3, start: time, start_time_s: 2, stop: blocking_path, blocking_distance_m: 0.3}
start: {pos_W: [-8, 0, 1], yaw_rad: 0.1, ground_z_m: 0}
mission: {goals_W: [[25, 0, 1.5], [-8, 0, 1]]}
planner:
  global: {variant: rrt_star_size_aware, safety_distance_m: 0.2, max_iterations: 5000}
  replan: when_invalid
  replan_period_s: 3
  map: {resolution_m: 0.1, max_range_m: 8}
dwa: {preset: vertical, r_search_m: 1.0, v_max_x_mps: 0.75}
sensors:
  lidar:
    columns: 512
    rate_hz: 20
    faults:
      range_noise: true
      dropout_probability: 0.01
      dust: [{min_W: [0, -2, 0], max_W: [5, 2, 0.5], extinction_per_m: 0.5}]
      outages: [{start_s: 1, end_s: 1.5}]
      reduced_rates: [{start_s: 2, end_s: 3, keep_every_n: 2}]
  rangefinder: {max_range_m: 8, range_noise: true}
vehicle: {controller_rate_hz: 500}
wind:
  constant_W_mps: [0.5, 0, 0]
  gusts: [{start_s: 10, rise_s: 1, hold_s: .inf, amplitude_W_mps: [0, 2, 0]}]
  random: {enabled: true}
  region: {enabled: true, min_W: [-1, -2, 0], max_W: [1, 2, 3]}
localization: {mode: drift, height_fusion: false, fusion_weight: 0.4}
faults: {odometry_z_drift: [{start_s: 3, end_s: 13, rate_mps: -0.1}]}
criteria: {outcome: stuck, goal_radius_m: 0.5, min_clearance_m: 0.1, time_limit_s: 80, avoidance: [{obstacle: p, side: under}]}
)";

TEST(Scenario, WallScenariosMatchThePaper) {
  for (const char* name : {"wall_vertical", "wall_lateral"}) {
    const Scenario s = LoadScenario(kSource / "scenarios" / (std::string(name) + ".yaml"));
    EXPECT_EQ(s.name, name);
    EXPECT_EQ(s.world.arena.type, ArenaType::kBox);
    EXPECT_EQ(s.world.arena.max_W - s.world.arena.min_W, Eigen::Vector3d(6, 6, 6));
    ASSERT_EQ(s.world.obstacles.size(), 1u);
    const Obstacle& w = s.world.obstacles[0];
    EXPECT_EQ(w.type, ObstacleType::kWall);
    EXPECT_DOUBLE_EQ(w.height_m, 1.0);
    EXPECT_DOUBLE_EQ(w.length_m, 1.5);
    EXPECT_DOUBLE_EQ(w.thickness_m, 0.3);
    // Between start and goal.
    ASSERT_EQ(s.goals_W.size(), 1u);
    EXPECT_LT(s.start.pos_W.x(), w.pos_W.x());
    EXPECT_GT(s.goals_W[0].x(), w.pos_W.x());
    EXPECT_EQ(s.planner.navigator.global.variant, GlobalVariant::kNaive);
    EXPECT_EQ(s.planner.navigator.replan, ReplanPolicy::kNever);
    ASSERT_EQ(s.criteria.avoidance.size(), 1u);
    EXPECT_EQ(s.criteria.avoidance[0].obstacle, "wall");
    const bool vertical = std::string(name) == "wall_vertical";
    EXPECT_DOUBLE_EQ(s.planner.navigator.dwa.k_psi, vertical ? 0.8 : 0.2);
    EXPECT_DOUBLE_EQ(s.planner.navigator.dwa.k_z, vertical ? 0.2 : 0.8);
    EXPECT_EQ(s.criteria.avoidance[0].side,
              vertical ? AvoidanceSide::kOver : AvoidanceSide::kBeside);
    // Derived: the planning volume is the arena.
    EXPECT_EQ(s.planner.navigator.global.bounds_W.min(), s.world.arena.min_W);
    EXPECT_EQ(s.planner.navigator.global.bounds_W.max(), s.world.arena.max_W);
  }
}

TEST(Scenario, DefaultsAreTheLibrariesDefaults) {
  const Scenario s = ParseScenario("name: x\nmission: {goal_W: [1, 0, 1]}\n", "x.yaml", ".");
  const Dwa3dParams lateral = Dwa3dParams::Lateral();
  EXPECT_DOUBLE_EQ(s.planner.navigator.dwa.k_psi, lateral.k_psi);
  EXPECT_DOUBLE_EQ(s.planner.navigator.dwa.r_search_m, lateral.r_search_m);
  EXPECT_EQ(s.sensors.lidar.columns, sensors::Os0Config().columns);
  EXPECT_EQ(s.localization.mode, LocalizationMode::kGroundTruth);
  EXPECT_EQ(s.world.arena.type, ArenaType::kBox);
  EXPECT_TRUE(s.world.obstacles.empty());
  const Scenario t =
      ParseScenario("name: x\ntime_limit_s: 30\nmission: {goal_W: [1, 0, 1]}\n", "x.yaml", ".");
  EXPECT_DOUBLE_EQ(t.criteria.time_limit_s, 30.0);  // the run's limit
}

TEST(Scenario, PresetThenOverrides) {
  const Scenario s = ParseScenario(
      "name: x\nmission: {goal_W: [1, 0, 1]}\ndwa: {preset: vertical, r_search_m: 1.0}\n", "x.yaml",
      ".");
  EXPECT_DOUBLE_EQ(s.planner.navigator.dwa.k_psi, 0.8);
  EXPECT_DOUBLE_EQ(s.planner.navigator.dwa.r_search_m, 1.0);
  EXPECT_EQ(s.planner.preset, DwaPreset::kVertical);
}

TEST(Scenario, AsPublishedHoldsOverTheListedKeysAndSurvivesTheEffectiveFile) {
  Scenario s = ParseScenario(
      "name: x\nmission: {goal_W: [1, 0, 1]}\n"
      "planner: {goal_horizon: true, clear_own_volume_occupied: true}\n"
      "dwa: {preset: vertical, as_published: true, swept_check: true, r_search_m: 1.0}\n",
      "x.yaml", ".");
  const auto expect_published = [](const Scenario& t) {
    const Dwa3dParams& d = t.planner.navigator.dwa;
    EXPECT_TRUE(t.planner.as_published);
    EXPECT_FALSE(d.swept_check);
    EXPECT_FALSE(d.vs_nearest_edge || d.brake_to_stop || d.d_col_from_body);
    EXPECT_EQ(d.window_horizon_s, d.prediction_dt_s);
    EXPECT_FALSE(t.planner.navigator.goal_horizon);
    EXPECT_FALSE(t.planner.navigator.clear_own_volume_occupied);
    EXPECT_DOUBLE_EQ(d.k_psi, 0.8);
    EXPECT_DOUBLE_EQ(d.r_search_m, 1.0);
  };
  expect_published(s);
  expect_published(ParseScenario(EffectiveScenarioYaml(s), "x.yaml", "."));
  Scenario t = ParseScenario(
      "name: x\nmission: {goal_W: [1, 0, 1]}\ndwa: {r_search_m: 1.0, preset: vertical}\n", "x.yaml",
      ".");
  EXPECT_TRUE(t.planner.navigator.dwa.swept_check);
  ApplyOverride(&t, "dwa.as_published=true");
  expect_published(t);
}

TEST(Scenario, FullFileReadsEveryFeature) {
  const Scenario s = ParseScenario(kFull, "full.yaml", ".");
  EXPECT_EQ(s.seed, 12345678901u);
  EXPECT_EQ(s.description, "every key: \"quoted\"");
  EXPECT_EQ(s.world.arena.type, ArenaType::kTunnel);
  ASSERT_EQ(s.world.obstacles.size(), 8u);
  EXPECT_EQ(s.world.obstacles[4].segments, 16);
  EXPECT_EQ(s.world.obstacles[7].door_side, DoorSide::kPlusY);
  ASSERT_EQ(s.world.moving_obstacles.size(), 1u);
  EXPECT_EQ(s.world.moving_obstacles[0].script.start, MoverStart::kAtTime);
  EXPECT_EQ(s.world.moving_obstacles[0].script.stop, MoverStop::kWhenBlockingPath);
  ASSERT_EQ(s.goals_W.size(), 2u);
  EXPECT_EQ(s.planner.navigator.global.variant, GlobalVariant::kRrtStarSizeAware);
  EXPECT_EQ(s.planner.navigator.global.max_iterations, 5000);
  EXPECT_EQ(s.planner.navigator.replan, ReplanPolicy::kWhenInvalid);
  EXPECT_DOUBLE_EQ(s.planner.navigator.dwa.v_max_x_mps, 0.75);
  EXPECT_DOUBLE_EQ(s.planner.navigator.map.max_range_m, 8.0);
  EXPECT_EQ(s.sensors.lidar.columns, 512);
  ASSERT_EQ(s.sensors.lidar.faults.dust.size(), 1u);
  EXPECT_EQ(s.sensors.lidar.faults.reduced_rates[0].keep_every_n, 2);
  EXPECT_TRUE(s.sensors.rangefinder.range_noise);
  EXPECT_DOUBLE_EQ(s.vehicle.controller_rate_hz, 500.0);
  ASSERT_EQ(s.wind.gusts.size(), 1u);
  EXPECT_TRUE(std::isinf(s.wind.gusts[0].hold_s));
  EXPECT_TRUE(s.wind.random.enabled);
  EXPECT_TRUE(s.wind.region.enabled);
  EXPECT_DOUBLE_EQ(s.wind.region.max_W.z(), 3.0);
  EXPECT_EQ(s.localization.mode, LocalizationMode::kDrift);
  EXPECT_FALSE(s.localization.height_fusion);
  ASSERT_EQ(s.faults.odometry_z_drift.size(), 1u);
  EXPECT_DOUBLE_EQ(s.faults.odometry_z_drift[0].rate_mps, -0.1);
  EXPECT_EQ(s.criteria.outcome, run::Outcome::kStuck);
  ASSERT_EQ(s.criteria.avoidance.size(), 1u);
  EXPECT_EQ(s.criteria.avoidance[0].side, AvoidanceSide::kUnder);
  EXPECT_DOUBLE_EQ(s.initial_hover_s, 2.0);
  EXPECT_DOUBLE_EQ(s.stuck_after_s, 20.0);
}

TEST(Scenario, EffectiveYamlRoundTrips) {
  for (const std::string& text :
       {std::string(kFull), std::string("name: minimal\nmission: {goal_W: [1, 0, 1]}\n")}) {
    const Scenario s = ParseScenario(text, "a.yaml", ".");
    const std::string yaml = EffectiveScenarioYaml(s);
    const Scenario back = ParseScenario(yaml, "effective.yaml", ".");
    EXPECT_TRUE(back == s) << yaml;
    EXPECT_EQ(EffectiveScenarioYaml(back), yaml);
    // Spot checks beyond the textual comparison.
    EXPECT_EQ(back.seed, s.seed);
    EXPECT_EQ(back.goals_W, s.goals_W);
    EXPECT_EQ(back.planner.navigator.dwa.k_psi, s.planner.navigator.dwa.k_psi);
    EXPECT_EQ(back.world.obstacles.size(), s.world.obstacles.size());
    EXPECT_EQ(back.wind.gusts.size(), s.wind.gusts.size());
  }
  // The wall file: every default appears in the effective YAML.
  const Scenario wall = LoadScenario(kSource / "scenarios/wall_vertical.yaml");
  const std::string yaml = EffectiveScenarioYaml(wall);
  for (const char* key : {"r_search_m:", "resolution_m:", "columns:", "fusion_weight:",
                          "controller_rate_hz:", "goal_radius_m:", "safety_distance_m:"}) {
    EXPECT_NE(yaml.find(key), std::string::npos) << key;
  }
  EXPECT_TRUE(ParseScenario(yaml, "effective.yaml", ".") == wall);
}

TEST(Scenario, DoublesRoundTripExactly) {
  Scenario s =
      ParseScenario("name: x\nmission: {goal_W: [0.1, 0.2, 0.30000000000000004]}\n", "x.yaml", ".");
  const Scenario back = ParseScenario(EffectiveScenarioYaml(s), "e.yaml", ".");
  EXPECT_EQ(back.goals_W[0].z(), 0.30000000000000004);
  EXPECT_EQ(back.goals_W[0].x(), 0.1);
}

TEST(Scenario, Overrides) {
  Scenario s = LoadScenario(kSource / "scenarios/wall_vertical.yaml");
  ApplyOverride(&s, "dwa.r_search_m=1.0");
  EXPECT_DOUBLE_EQ(s.planner.navigator.dwa.r_search_m, 1.0);
  EXPECT_DOUBLE_EQ(s.planner.navigator.dwa.k_psi, 0.8);  // the rest kept
  ApplyOverride(&s, "planner.global.variant=rrt_star");
  EXPECT_EQ(s.planner.navigator.global.variant, GlobalVariant::kRrtStar);
  ApplyOverride(&s, "world.obstacles.wall.height_m=1.2");  // by name
  EXPECT_DOUBLE_EQ(s.world.obstacles[0].height_m, 1.2);
  ApplyOverride(&s, "world.obstacles.0.pos_W=[0, 0.5, 0]");  // by index, a vector
  EXPECT_EQ(s.world.obstacles[0].pos_W, Eigen::Vector3d(0, 0.5, 0));
  ApplyOverride(&s, "seed=42");
  EXPECT_EQ(s.seed, 42u);
  EXPECT_EQ(s.planner.navigator.global.seed, 42u);
  ApplyOverride(&s, "mission.goals_W=[[2, 1, 1]]");
  EXPECT_EQ(s.goals_W.front(), Eigen::Vector3d(2, 1, 1));

  EXPECT_EQ(s.planner.navigator.dwa.cast_backend, CastBackend::kDense);  // the default
  ApplyOverride(&s, "dwa.cast_backend=octomap");
  EXPECT_EQ(s.planner.navigator.dwa.cast_backend, CastBackend::kOctomap);
  EXPECT_NE(EffectiveScenarioYaml(s).find("cast_backend: octomap"), std::string::npos);
  EXPECT_EQ(Message([&] {
              ApplyOverride(&s, "dwa.cast_backend=fast");
            }).rfind("--set:1: dwa.cast_backend: unknown value 'fast'", 0),
            0u);
  ApplyOverride(&s, "dwa.cast_backend=dense");

  ApplyOverride(&s, "dwa.preset=lateral");  // the preset's values, not the old ones
  EXPECT_DOUBLE_EQ(s.planner.navigator.dwa.k_psi, 0.2);
  EXPECT_DOUBLE_EQ(s.planner.navigator.dwa.r_search_m, Dwa3dParams::Lateral().r_search_m);
  ApplyOverride(&s, "mission.goal_W=[2, -1, 1]");
  EXPECT_EQ(s.goals_W, std::vector<Eigen::Vector3d>{Eigen::Vector3d(2, -1, 1)});

  const Scenario before = s;
  EXPECT_EQ(Message([&] { ApplyOverride(&s, "dwa.k_zz=0.8"); }), "--set:1: dwa.k_zz: unknown key");
  EXPECT_EQ(Message([&] { ApplyOverride(&s, "dwa.v_max_x_mps=fast"); }),
            "--set:1: dwa.v_max_x_mps: expected a number, got 'fast'");
  EXPECT_EQ(Message([&] { ApplyOverride(&s, "nope.k_z=1"); }), "--set:1: nope: unknown key");
  EXPECT_EQ(Message([&] { ApplyOverride(&s, "dwa.k_z"); }),
            "--set:1: dwa.k_z: expected key.path=value");
  EXPECT_EQ(Message([&] { ApplyOverride(&s, "world.obstacles.9.height_m=1"); }),
            "--set:1: world.obstacles.9: no such element");
  const std::string m = Message([&] { ApplyOverride(&s, "dwa.k_z=0.9"); });  // k_psi + k_z != 1
  EXPECT_EQ(m.rfind("--set:1: dwa.", 0), 0u) << m;
  // The document is written and read back: a NUL or a malformed UTF-8 byte, in the key or the
  // value, is refused as bad input (it was yaml-cpp's own exception; found by fuzz_scenario_yaml).
  using namespace std::string_literals;
  EXPECT_EQ(Message([&] { ApplyOverride(&s, "wa\0\0b=1"s); }),
            "--set:1: wa\\x00\\x00b: must be UTF-8 text without NUL bytes");
  EXPECT_EQ(Message([&] { ApplyOverride(&s, "name=a\0b"s); }),
            "--set:1: name: must be UTF-8 text without NUL bytes");
  EXPECT_EQ(Message([&] {
              ApplyOverride(&s,
                            "name=a\xd6"
                            "b");
            }),
            "--set:1: name: must be UTF-8 text without NUL bytes");
  EXPECT_TRUE(s == before);  // unchanged after every failure
}

// tests/data/scenarios/bad/*.yaml: line 1 is "# expect: <line> <key.path>".
TEST(Scenario, MapInsertionBackend) {
  Scenario s = LoadScenario(kSource / "scenarios/wall_lateral.yaml");
  EXPECT_EQ(s.planner.navigator.map.insertion, MapInsertion::kFast);  // the library default
  EXPECT_NE(EffectiveScenarioYaml(s).find("insertion: fast"), std::string::npos);
  ApplyOverride(&s, "planner.map.insertion=octomap");
  EXPECT_EQ(s.planner.navigator.map.insertion, MapInsertion::kOctomap);
  const std::string yaml = EffectiveScenarioYaml(s);
  EXPECT_NE(yaml.find("insertion: octomap"), std::string::npos);
  EXPECT_TRUE(ParseScenario(yaml, "effective.yaml", ".") == s);
  EXPECT_THROW(ApplyOverride(&s, "planner.map.insertion=tree"), ScenarioError);
}

TEST(Scenario, BadFilesGiveFileLineKey) {
  const fs::path dir = kSource / "tests/data/scenarios/bad";
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    std::ifstream in(entry.path());
    std::string header;
    std::getline(in, header);
    std::istringstream h(header);
    std::string hash, expect, key;
    int line = 0;
    h >> hash >> expect >> line >> key;
    ASSERT_EQ(expect, "expect:") << entry.path();
    const std::string want = entry.path().string() + ":" + std::to_string(line) + ": " + key + ": ";
    const std::string got = Message([&] { LoadScenario(entry.path()); });
    EXPECT_EQ(got.substr(0, want.size()), want) << entry.path().filename() << "\n  got: " << got;
    EXPECT_GT(got.size(), want.size()) << "no reason given: " << got;
  }
  EXPECT_GE(files, 20);
}

// Strings reach summary.json and MJCF, UTF-8 only: a malformed byte sequence is refused (yaml-cpp
// would read it back as U+FFFD, so the effective YAML would not read back equal; found by
// fuzz_scenario_yaml), well-formed UTF-8 of every length reads back unchanged.
TEST(Scenario, StringsMustBeUtf8) {
  const std::string good =
      "name: caf\xc3\xa9-\xe4\xb8\xad-\xf0\x9f\x9a\x81\nmission: {goal_W: [2, 0, 1]}\n";
  const Scenario s = ParseScenario(good, "good.yaml", ".");
  EXPECT_EQ(s.name, "caf\xc3\xa9-\xe4\xb8\xad-\xf0\x9f\x9a\x81");
  EXPECT_TRUE(ParseScenario(EffectiveScenarioYaml(s), "again.yaml", ".") == s);
  for (const std::string bad : {"\xff", "\xc0\x80", "\xed\xa0\x80", "\xf4\x90\x80\x80", "\xe4\xb8",
                                "\x80", "\xf8\x88\x80\x80\x80"}) {
    const std::string m = Message([&] {
      ParseScenario("name: a" + bad + "b\nmission: {goal_W: [2, 0, 1]}\n", "bad.yaml", ".");
    });
    EXPECT_EQ(m, "bad.yaml:1: name: must be valid UTF-8") << m;
  }
}

TEST(Scenario, MissingFileIsAnError) {
  const std::string m = Message([] { LoadScenario("/nonexistent/x.yaml"); });
  EXPECT_EQ(m, "/nonexistent/x.yaml:1: (file): cannot open");
}

TEST(Scenario, RelativePathsResolveAgainstTheFile) {
  const fs::path dir = fs::temp_directory_path() / "dwa3d_test_scenario_paths";
  fs::create_directories(dir / "sub");
  { std::ofstream(dir / "sub" / "extra.xml") << "<mujoco/>\n"; }
  {
    std::ofstream(dir / "s.yaml") << "name: x\nworld: {mjcf_include: sub/extra.xml}\n"
                                     "mission: {goal_W: [1, 0, 1]}\n";
  }
  const Scenario s = LoadScenario(dir / "s.yaml");
  EXPECT_TRUE(s.world.mjcf_include.is_absolute());
  EXPECT_TRUE(fs::equivalent(s.world.mjcf_include, dir / "sub" / "extra.xml"));
  fs::remove_all(dir);
}

// MuJoCo 2.2 reads past its buffers for such files (tests/fuzz/regressions/fuzz_mesh_obj).
TEST(Scenario, ObjMeshIndicesAndNormalsAreChecked) {
  const fs::path dir = fs::temp_directory_path() / "dwa3d_test_scenario_obj";
  fs::create_directories(dir);
  const std::string v = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvn 0 0 1\n";
  { std::ofstream(dir / "bad.obj") << v << "f 1//1 3//1 2//1\nf 1 2 4\n"; }
  { std::ofstream(dir / "good.obj") << v << "vt 0 0\nf 1//1 3//1 2//1\nf 1/1/1 2//-1 4/-1/1\n"; }
  { std::ofstream(dir / "plain.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"; }
  const auto yaml = [](const std::string& file) {
    return "name: x\nworld:\n  obstacles:\n    - {name: m, type: mesh, pos_W: [1, 1, 1], file: " +
           file + "}\nmission: {goal_W: [1, 0, 1]}\n";
  };
  EXPECT_EQ(Message([&] { ParseScenario(yaml("bad.obj"), "s.yaml", dir); }),
            "s.yaml:4: world.obstacles.0.file: bad.obj: an OBJ file with normals (vn) needs one on "
            "every face vertex (v//vn or v/vt/vn)");
  { std::ofstream(dir / "range.obj") << v << "f 1//1 3//1 2//2\n"; }
  EXPECT_EQ(Message([&] { ParseScenario(yaml("range.obj"), "s.yaml", dir); }),
            "s.yaml:4: world.obstacles.0.file: range.obj:6: face vertex '2//2' names a vertex, "
            "texture coordinate or normal that the file does not have");
  { std::ofstream(dir / "no_faces.obj") << v; }
  EXPECT_EQ(Message([&] { ParseScenario(yaml("no_faces.obj"), "s.yaml", dir); }),
            "s.yaml:4: world.obstacles.0.file: an OBJ without faces (no 'v' and 'f' lines)");
  { std::ofstream(dir / "short_v.obj") << "v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n"; }
  EXPECT_EQ(Message([&] { ParseScenario(yaml("short_v.obj"), "s.yaml", dir); }),
            "s.yaml:4: world.obstacles.0.file: short_v.obj:2: a malformed 'v' line");
  { std::ofstream(dir / "line.obj") << v << "f 1//1 2//1\n"; }
  EXPECT_EQ(Message([&] { ParseScenario(yaml("line.obj"), "s.yaml", dir); }),
            "s.yaml:4: world.obstacles.0.file: line.obj:6: a face of fewer than 3 vertices");
  // A lone "\r" ends a line for MuJoCo's reader: "v\r 0 0 1" is no vertex there, so the face
  // that names vertex 4 would read past MuJoCo's 3 (found by fuzz_mesh_obj).
  {
    std::ofstream(dir / "cr.obj", std::ios::binary)
        << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv\r 0 0 1\nf 1 2 3\nf 1 2 4\n";
  }
  EXPECT_EQ(Message([&] { ParseScenario(yaml("cr.obj"), "s.yaml", dir); }),
            "s.yaml:4: world.obstacles.0.file: cr.obj:4: a malformed 'v' line");
  {
    std::ofstream(dir / "crlf.obj", std::ios::binary)
        << "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3\r\n";
  }
  EXPECT_NO_THROW(ParseScenario(yaml("crlf.obj"), "s.yaml", dir));
  EXPECT_NO_THROW(ParseScenario(yaml("good.obj"), "s.yaml", dir));
  EXPECT_NO_THROW(ParseScenario(yaml("plain.obj"), "s.yaml", dir));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dwa3d::sim::world
