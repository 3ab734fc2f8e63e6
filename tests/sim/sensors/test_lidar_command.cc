// `dwa3d-sim lidar` end to end: the CSV it writes, and exit code 2 with no output on bad input.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

class LidarCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    // One folder per process: ctest runs these test cases in parallel.
    dir_ = fs::path(::testing::TempDir()) / ("lidar_command_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // Room of 10 x 8 x 3 m with a drone (excluded) at the sensor.
    std::ofstream(dir_ / "room.xml") << R"(<mujoco><worldbody>
      <geom name="floor" type="plane" size="0 0 1"/>
      <geom type="box" pos="0 0 3.05" size="5.1 4.1 0.05"/>
      <geom type="box" pos="5.05 0 1.5" size="0.05 4.1 1.6"/>
      <geom type="box" pos="-5.05 0 1.5" size="0.05 4.1 1.6"/>
      <geom type="box" pos="0 4.05 1.5" size="5.1 0.05 1.6"/>
      <geom type="box" pos="0 -4.05 1.5" size="5.1 0.05 1.6"/>
      <body name="hexarotor" pos="1 0 1"><freejoint/><geom type="sphere" size="0.3" mass="1"/>
      </body></worldbody></mujoco>)";
  }
  // Runs dwa3d-sim with `args`; returns its exit code, stderr in err_.
  int Run(const std::string& args) {
    const std::string cmd = std::string(DWA3D_BIN_DIR) + "/dwa3d-sim lidar " + args + " >" +
                            (dir_ / "stdout").string() + " 2>" + (dir_ / "stderr").string();
    const int status = std::system(cmd.c_str());
    std::ifstream e(dir_ / "stderr");
    err_.assign(std::istreambuf_iterator<char>(e), {});
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string P(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
  std::string err_;
};

TEST_F(LidarCommand, WritesTheCloudCsvFromTheGivenPose) {
  ASSERT_EQ(Run("--model " + P("room.xml") + " --pose 1 0 1 0 0 0.5 --out " + P("cloud.csv") +
                " --columns 512"),
            0)
      << err_;
  std::ifstream in(P("cloud.csv"));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "x,y,z,range,ring,column,t_offset");
  int rows = 0;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    double x, y, z, range, t;
    int ring, column;
    char c;
    ASSERT_TRUE(s >> x >> c >> y >> c >> z >> c >> range >> c >> ring >> c >> column >> c >> t);
    EXPECT_NEAR(std::sqrt(x * x + y * y + z * z), range, 2e-6);
    EXPECT_GT(range, 0.5);  // the drone's own sphere (0.3 m) never appears
    ASSERT_LT(ring, 32);
    ASSERT_LT(column, 512);
    EXPECT_NEAR(t, column * 0.1 / 512, 1e-8);
    ++rows;
  }
  EXPECT_EQ(rows, 32 * 512);  // closed room
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST_F(LidarCommand, SameSeedSameFileWithNoiseBeamsAndRangeImage) {
  std::ofstream(P("noisy.json"))
      << R"({"faults": {"range_noise": true, "dropout_probability": 0.1}})";
  const std::string args = "--model " + P("room.xml") + " --pose 1 0 1 0.1 0 0 --config " +
                           P("noisy.json") + " --beams " + DWA3D_SOURCE_DIR +
                           "/tests/data/sensors/os0-32_metadata.json";
  ASSERT_EQ(Run(args + " --seed 5 --out " + P("a.csv") + " --range-image " + P("img.csv")), 0)
      << err_;
  ASSERT_EQ(Run(args + " --seed 5 --out " + P("b.csv")), 0) << err_;
  ASSERT_EQ(Run(args + " --out " + P("c.csv") + " --seed 6"), 0) << err_;
  EXPECT_EQ(Slurp(P("a.csv")), Slurp(P("b.csv")));
  EXPECT_NE(Slurp(P("a.csv")), Slurp(P("c.csv")));
  // Range image: 32 rows of 1024 values, about 10 % of them 0 (dropouts).
  std::ifstream img(P("img.csv"));
  std::string row;
  int rows = 0, zeros = 0, values = 0;
  while (std::getline(img, row)) {
    std::istringstream s(row);
    std::string v;
    while (std::getline(s, v, ',')) {
      ++values;
      zeros += std::stod(v) == 0.0;
    }
    ++rows;
  }
  EXPECT_EQ(rows, 32);
  EXPECT_EQ(values, 32 * 1024);
  EXPECT_NEAR(zeros / 32768.0, 0.1, 0.01);
}

TEST_F(LidarCommand, BadInputExitsTwoWithAMessageAndWritesNothing) {
  const std::string ok = " --out " + P("out.csv");
  struct Case {
    std::string args, message;
  };
  const Case cases[] = {
      {"--model " + P("missing.xml") + " --pose 0 0 1 0 0 0" + ok, "missing.xml"},
      {"--model " + P("room.xml") + " --pose 0 0 nan 0 0 0" + ok, "finite"},
      {"--model " + P("room.xml") + " --pose 0 0 1 0 0" + ok, "pose"},
      {"--model " + P("room.xml") + " --pose 0 0 1 0 0 0 --columns 1000" + ok, "columns"},
      {"--model " + P("room.xml") + " --pose 0 0 1 0 0 0 --config " + P("nope.json") + ok,
       "nope.json"},
      {"--model " + P("room.xml") + " --pose 0 0 1 0 0 0 --out " + P("no/dir/out.csv"),
       "no/dir/out.csv"},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(Run(c.args), 2) << c.args;
    EXPECT_NE(err_.find(c.message), std::string::npos) << c.args << "\n" << err_;
    EXPECT_FALSE(fs::exists(P("out.csv"))) << c.args;
  }
  // A model MuJoCo rejects, and geometry the scene rejects.
  std::ofstream(P("bad.xml")) << "<mujoco><worldbody><geom type='sphere'/></mujoco>";
  EXPECT_EQ(Run("--model " + P("bad.xml") + " --pose 0 0 1 0 0 0" + ok), 2);
  EXPECT_NE(err_.find("bad.xml"), std::string::npos) << err_;
  std::ofstream(P("hfield.xml")) << R"(<mujoco><asset><hfield name="h" nrow="2" ncol="2"
      size="1 1 1 0.1"/></asset><worldbody><geom name="terrain" type="hfield" hfield="h"/>
      </worldbody></mujoco>)";
  EXPECT_EQ(Run("--model " + P("hfield.xml") + " --pose 0 0 1 0 0 0" + ok), 2);
  EXPECT_NE(err_.find("'terrain'"), std::string::npos) << err_;
  EXPECT_FALSE(fs::exists(P("out.csv")));
}

}  // namespace
