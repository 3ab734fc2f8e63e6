// `dwa3d-sim fly` end to end: the state CSV contract, exit codes and bad-input messages.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string kBin = DWA3D_BIN_DIR "/dwa3d-sim";
const std::string kModelFile = DWA3D_SOURCE_DIR "/models/hexarotor_f550.xml";

struct Result {
  int code = -1;
  std::string output;  // stdout + stderr
};

Result RunSim(const std::string& args) {
  Result r;
  FILE* pipe = ::popen((kBin + " " + args + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buf{};
  size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), n);
  const int status = ::pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

class FlyCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("dwa3d_fly_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  std::vector<std::string> Lines(const std::string& name) {
    std::ifstream in(dir_ / name);
    std::vector<std::string> lines;
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    return lines;
  }
  std::string Out() const { return (dir_ / "state.csv").string(); }
  fs::path dir_;
};

TEST_F(FlyCli, WritesTheStateAt100HzFromHoverAtOneMetre) {
  const std::string cmd = Write("cmd.csv", "t,vx,vz,wz\n0,0.3,0,0\n1.5,0,0.2,0.5\n3,0,0,0\n");
  const Result r = RunSim("fly --commands " + cmd + " --out " + Out() + " --model " + kModelFile);
  ASSERT_EQ(r.code, 0) << r.output;
  const std::vector<std::string> lines = Lines("state.csv");
  ASSERT_EQ(lines.size(), 1u + 301u);  // header + t = 0.00 .. 3.00
  EXPECT_EQ(lines[0],
            "t,x,y,z,roll,pitch,yaw,vx,vy,vz,wz,thrust_1,thrust_2,thrust_3,thrust_4,thrust_5,"
            "thrust_6");
  EXPECT_THAT(lines[1], ::testing::StartsWith("0.000,0.000000,0.000000,1.000000,"));
  EXPECT_THAT(lines[2], ::testing::StartsWith("0.010,"));
  EXPECT_THAT(lines.back(), ::testing::StartsWith("3.000,"));
  // At t = 1.5 s it flies forward at ~0.3 m/s; thrusts are in newtons within the limits.
  std::stringstream row(lines[1 + 150]);
  std::vector<double> v;
  for (std::string f; std::getline(row, f, ',');) v.push_back(std::stod(f));
  ASSERT_EQ(v.size(), 17u);
  EXPECT_NEAR(v[7], 0.3, 0.03);  // vx
  EXPECT_NEAR(v[8], 0.0, 0.01);  // vy
  for (int i = 11; i < 17; ++i) {
    EXPECT_GE(v[static_cast<size_t>(i)], 0.0);
    EXPECT_LE(v[static_cast<size_t>(i)], 13.14);
  }
  for (const fs::directory_entry& e : fs::directory_iterator(dir_)) {  // no temporary left behind
    EXPECT_TRUE(e.path().filename() == "cmd.csv" || e.path().filename() == "state.csv") << e.path();
  }
}

TEST_F(FlyCli, WindAndGustOptionsChangeTheFlight) {
  const std::string cmd = Write("cmd.csv", "t,vx,vz,wz\n0,0,0,0\n3,0,0,0\n");
  ASSERT_EQ(RunSim("fly --commands " + cmd + " --out " + Out() + " --model " + kModelFile).code, 0);
  const std::string calm = Lines("state.csv").back();
  const Result r = RunSim("fly --commands " + cmd + " --out " + Out() + " --model " + kModelFile +
                          " --wind 1,0,0 --gust 1,0.5,1,0,2,0 --random-gusts 1,3 --seed 5");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(Lines("state.csv").back(), calm);
}

TEST_F(FlyCli, BadInputExitsTwoNamingFileLineAndWritesNothing) {
  const std::string nan_cmd = Write("nan.csv", "t,vx,vz,wz\n0,0,0,0\n1,nan,0,0\n2,0,0,0\n");
  Result r = RunSim("fly --commands " + nan_cmd + " --out " + Out() + " --model " + kModelFile);
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.output, HasSubstr(nan_cmd + ":3: vx is not finite"));
  EXPECT_FALSE(fs::exists(Out()));

  const std::string header = Write("header.csv", "time,vx,vz,wz\n0,0,0,0\n1,0,0,0\n");
  r = RunSim("fly --commands " + header + " --out " + Out() + " --model " + kModelFile);
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.output, HasSubstr(header + ":1: expected the header"));

  const std::string ok = Write("ok.csv", "t,vx,vz,wz\n0,0,0,0\n1,0,0,0\n");
  r = RunSim("fly --commands " + (dir_ / "missing.csv").string() + " --out " + Out());
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.output, HasSubstr("missing.csv:0: cannot open"));

  r = RunSim("fly --commands " + ok + " --out " + Out() + " --model " + kModelFile +
             " --wind 1,nan,0");
  EXPECT_EQ(r.code, 2) << r.output;
  r = RunSim("fly --commands " + ok + " --out " + Out() + " --model " + kModelFile +
             " --gust 1,0,1,0,2,0");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.output, HasSubstr("rise_s"));
  r = RunSim("fly --commands " + ok + " --out " + Out() + " --model " + (dir_ / "no.xml").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.output, HasSubstr("no such model file"));
  const std::string broken = Write("broken.xml", "<mujoco><worldbody><body name=\"x\">\n");
  r = RunSim("fly --commands " + ok + " --out " + Out() + " --model " + broken);
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.output, HasSubstr("broken.xml"));
  r = RunSim("fly --commands " + ok + " --out " + (dir_ / "nodir" / "s.csv").string() +
             " --model " + kModelFile);
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.output, HasSubstr("directory does not exist"));
  r = RunSim("fly --out " + Out());
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(fs::exists(Out()));
}

TEST_F(FlyCli, DivergingModelExitsOneWithAClearMessage) {
  std::ifstream in(kModelFile);
  std::stringstream text;
  text << in.rdbuf();
  std::string xml = text.str();
  const std::string anchor = "<freejoint name=\"hexarotor_root\"/>";
  xml.insert(xml.find(anchor) + anchor.size(),
             "<body name=\"bad_spring\" pos=\"0 0 -0.2\"><joint type=\"slide\" axis=\"0 0 1\" "
             "stiffness=\"1e9\" springref=\"0.01\"/><geom type=\"sphere\" size=\"0.01\" "
             "mass=\"0.001\" contype=\"0\" conaffinity=\"0\"/></body>");
  const std::string model = Write("diverging.xml", xml);
  const std::string ok = Write("ok.csv", "t,vx,vz,wz\n0,0,0,0\n2,0,0,0\n");
  const Result r = RunSim("fly --commands " + ok + " --out " + Out() + " --model " + model);
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("diverged at t="));
  EXPECT_LT(Lines("state.csv").size(), 1u + 201u);  // the state up to the divergence only
}

}  // namespace
