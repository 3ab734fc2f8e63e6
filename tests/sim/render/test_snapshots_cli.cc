// Snapshots and video in `dwa3d-sim run`, a run with EGL made unavailable, and
// `dwa3d-sim render`, as a user runs them.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "dwa3d/sim/render/image.h"
#include "dwa3d/test/run_command.h"

namespace {

namespace fs = std::filesystem;
using dwa3d::testing::CommandResult;
using dwa3d::testing::FreshTempPath;
using dwa3d::testing::RunCommand;
using dwa3d::testing::Slurp;

const fs::path kExe = fs::path(DWA3D_BIN_DIR) / "dwa3d-sim";
const fs::path kShort = fs::path(DWA3D_SOURCE_DIR) / "tests/data/figures/short_wall.yaml";
// libglvnd finds no EGL vendor: EGL is unavailable, as on a machine without Mesa's EGL.
const std::string kNoEgl = "env __EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent/egl_vendor.json ";

fs::path OutDir(const std::string& name) { return FreshTempPath("snapshots_" + name); }

nlohmann::json Json(const fs::path& p) { return nlohmann::json::parse(Slurp(p)); }

TEST(SnapshotsCli, RunWithSnapshotsAndVideoProducesThemAll) {
  const fs::path out = OutDir("run");
  const CommandResult r = RunCommand(
      kExe, "run " + kShort.string() + " --out " + out.string() +
                " --snapshots --set snapshots.every_s=4 --set 'snapshots.cameras=[chase, top]'" +
                " --set snapshots.width=640 --set snapshots.height=360" +
                " --video --video-fps 10 --set video.width=320 --set video.height=180");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("snapshots: "), std::string::npos) << r.out;

  const auto index = Json(out / "snapshots" / "snapshots.json");
  EXPECT_EQ(index["status"], "produced");
  EXPECT_FALSE(index["gl"]["renderer"].get<std::string>().empty());
  std::set<std::string> events;
  std::set<double> scheduled;  // every image's time (a scheduled one may carry events)
  for (const auto& im : index["images"]) {
    const fs::path file = out / "snapshots" / im["file"].get<std::string>();
    ASSERT_TRUE(fs::exists(file)) << file;
    const auto png = dwa3d::sim::render::ReadPng(file);
    EXPECT_EQ(png.width, 640);
    EXPECT_EQ(png.height, 360);
    EXPECT_GT(dwa3d::sim::render::LuminanceStdDev(png), 5.0) << file;
    EXPECT_EQ(im["renderer"], index["gl"]["renderer"]);
    for (const auto& e : im["events"]) events.insert(e.get<std::string>());
    scheduled.insert(std::round(im["t_s"].get<double>() * 1e3) / 1e3);
  }
  for (const char* e : {"start", "first_obstacle", "goal_reached", "end"}) {
    EXPECT_TRUE(events.count(e)) << "no snapshot on " << e;
  }
  EXPECT_TRUE(scheduled.count(0.0) && scheduled.count(4.0)) << "every 4 s from t = 0";
  EXPECT_EQ(index["images"].size() % 2, 0u) << "both cameras each time";
  const auto sheet = dwa3d::sim::render::ReadPng(out / "snapshots" / "contact_sheet.png");
  EXPECT_GT(sheet.width, 320);

  const auto summary = Json(out / "summary.json");
  EXPECT_EQ(summary["snapshots"]["status"], "produced");
  EXPECT_EQ(summary["snapshots"]["count"], index["images"].size());
  // The video plays in real time: one frame per 0.1 simulated seconds.
  ASSERT_EQ(summary["video"]["status"], "produced") << summary["video"];
  const double sim_time = summary["sim_time_s"].get<double>();
  const int frames = summary["video"]["frames"].get<int>();
  EXPECT_NEAR(frames, std::floor(sim_time * 10) + 1, 1.0);
  const CommandResult probe =
      RunCommand("ffprobe", "-v error -show_entries format=duration -of csv=p=0 " +
                                (out / "video.mp4").string());
  ASSERT_EQ(probe.exit_code, 0) << probe.err;
  EXPECT_NEAR(std::stod(probe.out), frames / 10.0, 0.15);
  EXPECT_FALSE(fs::exists(out / "video.mp4.tmp"));
  fs::remove_all(out);
}

TEST(SnapshotsCli, WithoutEglTheRunCompletesAndSaysSkipped) {
  const fs::path out = OutDir("noegl");
  const CommandResult r =
      RunCommand(kNoEgl + kExe.string(),
                 "run " + kShort.string() + " --out " + out.string() + " --snapshots --video");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;  // the run itself passes
  const auto summary = Json(out / "summary.json");
  EXPECT_EQ(summary["outcome"], "success");
  EXPECT_EQ(summary["snapshots"]["status"], "skipped");
  EXPECT_EQ(summary["snapshots"]["count"], 0);
  EXPECT_NE(summary["snapshots"]["reason"].get<std::string>().find("rendering unavailable"),
            std::string::npos);
  EXPECT_EQ(summary["video"]["status"], "skipped");
  EXPECT_FALSE(fs::exists(out / "video.mp4"));
  const auto index = Json(out / "snapshots" / "snapshots.json");
  EXPECT_EQ(index["status"], "skipped");
  EXPECT_TRUE(index["images"].empty());
  EXPECT_EQ(index["contact_sheet"], "");
  for (const auto& e : fs::directory_iterator(out / "snapshots")) {
    EXPECT_NE(e.path().extension(), ".png") << e.path();
  }
  EXPECT_NE(r.out.find("snapshots skipped"), std::string::npos) << r.out;
  fs::remove_all(out);
}

TEST(SnapshotsCli, BadCamerasAndSizesExit2BeforeFlying) {
  const fs::path out = OutDir("bad");
  CommandResult r = RunCommand(kExe, "run " + kShort.string() + " --out " + out.string() +
                                         " --snapshots --set 'snapshots.cameras=[nope]'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("snapshots.cameras.0: no camera named 'nope'"), std::string::npos) << r.err;
  r = RunCommand(
      kExe, "run " + kShort.string() + " --out " + out.string() + " --video --set video.width=641");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("video.width: must be even"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "summary.json"));
}

TEST(SnapshotsCli, RenderWritesOneFrameOfTheWorld) {
  const fs::path out = OutDir("render");
  fs::create_directories(out);
  const fs::path frame = out / "frame.png";
  CommandResult r = RunCommand(kExe, "render " + kShort.string() + " --camera top --out " +
                                         frame.string() + " --width 400 --height 300");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto png = dwa3d::sim::render::ReadPng(frame);
  EXPECT_EQ(png.width, 400);
  EXPECT_EQ(png.height, 300);
  EXPECT_GT(dwa3d::sim::render::LuminanceStdDev(png), 5.0);
  // Later in the flight, from the chase camera: the frame differs from the start's.
  const fs::path later = out / "later.png";
  r = RunCommand(kExe, "render " + kShort.string() + " --camera top --time 5 --out " +
                           later.string() + " --width 400 --height 300");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("t = 5.00 s"), std::string::npos) << r.out;
  EXPECT_GT(dwa3d::sim::render::RmsDifference(png, dwa3d::sim::render::ReadPng(later)), 1.0);
  // Only the frame is left in the folder.
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(out)) ++entries;
  EXPECT_EQ(entries, 2);

  r = RunCommand(kExe, "render " + kShort.string() + " --camera nope --out " + frame.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("camera 'nope'"), std::string::npos) << r.err;
  r = RunCommand(kExe, "render " + kShort.string() + " --time -1 --out " + frame.string());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  r = RunCommand(kNoEgl + kExe.string(),
                 "render " + kShort.string() + " --out " + (out / "none.png").string());
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("rendering unavailable"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "none.png"));
  fs::remove_all(out);
}

}  // namespace
