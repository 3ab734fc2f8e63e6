#include "dwa3d/sim/render/run_renderer.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "dwa3d/sim/atomic_file.h"

extern char** environ;

namespace dwa3d::sim::render {
namespace {

namespace fs = std::filesystem;

// Raw RGB frames into `ffmpeg` (Debian's, found on PATH) on a pipe, encoded as H.264 into a
// temporary file renamed into place by Finish() once ffmpeg has exited cleanly.
class FfmpegPipe {
 public:
  FfmpegPipe(const fs::path& out, int width, int height, double fps)
      : out_(out), tmp_(out.string() + ".tmp"), log_(out.string() + ".log") {
    // A write to a pipe whose reader died raises SIGPIPE, which would kill the whole run.
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    sigaction(SIGPIPE, &ignore, nullptr);
    int fds[2];
    if (pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("video: pipe() failed");
    const std::string size = std::to_string(width) + "x" + std::to_string(height);
    char rate[32];
    std::snprintf(rate, sizeof rate, "%.6g", fps);
    std::vector<std::string> args = {
        "ffmpeg",    "-hide_banner", "-loglevel", "error",   "-y",         "-f",       "rawvideo",
        "-pix_fmt",  "rgb24",        "-s",        size,      "-framerate", rate,       "-i",
        "pipe:0",    "-c:v",         "libx264",   "-preset", "veryfast",   "-pix_fmt", "yuv420p",
        "-movflags", "+faststart",   "-f",        "mp4",     tmp_.string()};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[0], 0);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int rc = posix_spawnp(&pid_, "ffmpeg", &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    close(fds[0]);
    if (rc != 0) {
      close(fds[1]);
      throw std::runtime_error("video: cannot start ffmpeg (is it installed?)");
    }
    fd_ = fds[1];
  }
  FfmpegPipe(const FfmpegPipe&) = delete;
  FfmpegPipe& operator=(const FfmpegPipe&) = delete;
  ~FfmpegPipe() {
    if (fd_ >= 0) close(fd_);
    if (pid_ > 0) waitpid(pid_, nullptr, 0);
    std::error_code ec;
    fs::remove(tmp_, ec);
  }

  void Write(const RgbImage& frame) {
    const std::uint8_t* p = frame.rgb.data();
    std::size_t left = frame.rgb.size();
    while (left > 0) {
      const ssize_t n = write(fd_, p, left);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) throw std::runtime_error("video: ffmpeg stopped reading" + LogTail());
      p += n;
      left -= static_cast<std::size_t>(n);
    }
    ++frames_;
  }

  // Closes the pipe, waits for ffmpeg and renames the file into place.
  void Finish() {
    close(fd_);
    fd_ = -1;
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      throw std::runtime_error("video: ffmpeg failed" + LogTail());
    }
    fs::rename(tmp_, out_);
    std::error_code ec;
    fs::remove(log_, ec);
  }
  int frames() const { return frames_; }

 private:
  std::string LogTail() const {
    std::FILE* f = std::fopen(log_.c_str(), "r");
    if (f == nullptr) return "";
    char buf[512];
    const std::size_t n = std::fread(buf, 1, sizeof buf - 1, f);
    std::fclose(f);
    buf[n] = '\0';
    std::string s(buf);
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
    return s.empty() ? "" : ": " + s;
  }
  fs::path out_, tmp_, log_;
  pid_t pid_ = -1;
  int fd_ = -1;
  int frames_ = 0;
};

std::string TimeTag(double t_s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "t%07.2f", t_s);
  return buf;
}

nlohmann::json GlJson(const GlInfo& g) {
  return {{"platform", g.platform},
          {"vendor", g.vendor},
          {"renderer", g.renderer},
          {"version", g.version}};
}

}  // namespace

Overlays OverlaysOf(const run::RunView& view, const OverlayToggles& on) {
  Overlays o;
  const Navigator& nav = *view.navigator;
  o.speed_max_mps = std::max(0.1, nav.params().dwa.v_max_x_mps);
  if (on.trajectory && view.trajectory != nullptr) {
    for (const run::TrajectorySample& s : *view.trajectory) {
      o.trajectory_W.push_back(s.truth.p_W);
      o.speed_mps.push_back(std::hypot(s.truth.v_W.x(), s.truth.v_W.y()));
    }
  }
  if (on.global_path) o.global_path_W = nav.path();
  if (on.subgoal && view.trajectory != nullptr && !view.trajectory->empty()) {
    const run::TrajectorySample& last = view.trajectory->back();
    if (last.state == NavigatorState::kTracking || last.state == NavigatorState::kPlanning ||
        last.state == NavigatorState::kEmergencyBrake) {
      o.subgoal_W = last.subgoal_W;
    }
  }
  if (on.goals) o.goals_W = nav.goals();
  if (on.voxels) o.voxels = OccupiedVoxels(nav.map());
  if (on.lidar && view.last_cloud != nullptr) {
    const Eigen::Isometry3f X_WS = view.last_cloud->X_WS.cast<float>();
    o.lidar_points_W.reserve(view.last_cloud->points_S.size());
    for (const auto& p_S : view.last_cloud->points_S) o.lidar_points_W.push_back(X_WS * p_S);
  }
  if (on.beam) o.beam = nav.ChosenBeam();
  return o;
}

std::string FrameLabel(double t_s, const std::string& camera, unsigned events) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "t = %.2f s", t_s);
  std::string label = buf;
  label.append("  |  ").append(camera);
  for (const auto& e : run::EventNames(events)) label.append("  |  ").append(e);
  return label;
}

void CheckRenderConfig(const mjModel& model, const SnapshotConfig& snapshots,
                       const VideoConfig& video, const std::string& vehicle_body) {
  auto check = [&](const std::string& what, const std::string& camera, int w, int h) {
    try {
      CheckCameraName(model, camera, vehicle_body);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(what + ": " + e.what());
    }
    if (w > model.vis.global.offwidth || h > model.vis.global.offheight) {
      throw std::invalid_argument(what + ": " + std::to_string(w) + "x" + std::to_string(h) +
                                  " does not fit the world's offscreen buffer " +
                                  std::to_string(model.vis.global.offwidth) + "x" +
                                  std::to_string(model.vis.global.offheight));
    }
  };
  if (snapshots.enabled) {
    for (const auto& c : snapshots.cameras) {
      check("snapshots.cameras", c, snapshots.width, snapshots.height);
    }
  }
  if (video.enabled) check("video.camera", video.camera, video.width, video.height);
}

struct RunRenderer::Impl {
  SnapshotConfig snap;
  VideoConfig video;
  fs::path out_dir, snap_dir;
  unsigned event_mask = 0;
  std::vector<double> times;  // given times, sorted; consumed from the front
  std::size_t next_time = 0;
  double next_periodic = std::numeric_limits<double>::infinity();
  double next_frame = std::numeric_limits<double>::infinity();
  // Rendering state: made at the first look.
  bool tried = false;
  std::string status = "skipped";  // produced | skipped | failed
  std::string reason = "the run ended before the first frame";
  std::string video_status = "skipped";
  std::string video_reason = "not requested";
  std::unique_ptr<EglContext> gl;
  std::unique_ptr<Renderer> renderer;
  std::unique_ptr<FfmpegPipe> ffmpeg;
  int video_frames = 0;
  nlohmann::json images = nlohmann::json::array();
  std::vector<RgbImage> thumbs;
  double render_ms_sum = 0.0;

  bool Ready(const run::RunView& view) {
    if (!tried) {
      tried = true;
      try {
        gl = EglContext::Create();
        renderer = std::make_unique<Renderer>(*view.model, *gl);
        status = snap.enabled ? "produced" : "skipped";
        reason = snap.enabled ? "" : "not requested";
        if (video.enabled) {
          ffmpeg = std::make_unique<FfmpegPipe>(out_dir / "video.mp4", video.width, video.height,
                                                video.fps);
          video_status = "recording";
          video_reason.clear();
        }
      } catch (const RenderUnavailable& e) {
        reason = std::string("rendering unavailable: ") + e.what();
        video_reason = reason;
      } catch (const std::exception& e) {
        if (renderer) {  // the renderer works; the video could not start
          video_status = "failed";
          video_reason = e.what();
        } else {
          status = "failed";
          reason = e.what();
          video_reason = reason;
        }
      }
    }
    return renderer != nullptr;
  }

  void Snapshot(const run::RunView& view, unsigned events) {
    const Overlays overlays = OverlaysOf(view, snap.overlays);
    for (const std::string& camera : snap.cameras) {
      if (static_cast<int>(images.size()) >= snap.max_images) return;
      const auto t0 = std::chrono::steady_clock::now();
      const RgbImage image = renderer->Render(*view.data, camera, snap.width, snap.height, overlays,
                                              FrameLabel(view.t_s, camera, events));
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      char index[8];
      std::snprintf(index, sizeof index, "%03zu", images.size());
      const auto names = run::EventNames(events);
      std::string file = std::string(index) + "_" + TimeTag(view.t_s) + "_" +
                         (names.empty() ? std::string("scheduled") : names.front()) + "_" + camera +
                         ".png";
      std::replace_if(
          file.begin(), file.end(), [](char c) { return c == '/' || c == ' '; }, '-');
      WritePng(snap_dir / file, image);
      thumbs.push_back(Downscale(image, snap.contact_sheet_thumb_width));
      render_ms_sum += ms;
      images.push_back({{"file", file},
                        {"t_s", view.t_s},
                        {"events", names},
                        {"camera", camera},
                        {"width", image.width},
                        {"height", image.height},
                        {"renderer", renderer->gl_info().renderer},
                        {"render_ms", ms}});
    }
  }

  void Finish() {
    if (ffmpeg) {
      try {
        ffmpeg->Finish();
        video_status = "produced";
      } catch (const std::exception& e) {
        video_status = "failed";
        video_reason = e.what();
      }
      video_frames = ffmpeg->frames();
      ffmpeg.reset();
    }
    if (!snap.enabled) return;
    std::error_code ec;
    fs::create_directories(snap_dir, ec);
    if (status == "produced" && !thumbs.empty()) {
      try {
        WritePng(snap_dir / "contact_sheet.png",
                 ContactSheet(thumbs, snap.contact_sheet_columns, snap.contact_sheet_thumb_width));
      } catch (const std::exception& e) {
        status = "failed";
        reason = e.what();
      }
    }
    nlohmann::json j = Summary();
    j["images"] = images;
    j["contact_sheet"] = status == "produced" && !thumbs.empty() ? "contact_sheet.png" : "";
    WriteFileAtomically(snap_dir / "snapshots.json", j.dump(2) + "\n");
  }

  nlohmann::json Summary() const {
    nlohmann::json j;
    j["status"] = status;
    j["reason"] = reason;
    j["count"] = status == "produced" ? images.size() : 0;
    j["gl"] = renderer ? GlJson(renderer->gl_info()) : nlohmann::json(nullptr);
    j["mean_render_ms"] = images.empty() ? 0.0 : render_ms_sum / images.size();
    return j;
  }
};

RunRenderer::RunRenderer(const SnapshotConfig& snapshots, const VideoConfig& video,
                         const fs::path& out_dir)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.snap = snapshots;
  s.video = video;
  s.out_dir = out_dir;
  s.snap_dir = out_dir / "snapshots";
  if (s.snap.enabled) {
    std::error_code ec;
    fs::remove_all(s.snap_dir, ec);  // a stale folder of an earlier run must not survive
    fs::create_directories(s.snap_dir, ec);
    if (ec) throw std::runtime_error(s.snap_dir.string() + ": cannot create the folder");
    for (const auto& e : s.snap.events) s.event_mask |= run::EventFromName(e);
    s.times = s.snap.times_s;
    std::sort(s.times.begin(), s.times.end());
    if (s.snap.every_s > 0) s.next_periodic = 0.0;
  }
  if (s.video.enabled) {
    s.next_frame = 0.0;
    std::error_code ec;
    fs::remove(out_dir / "video.mp4", ec);  // nor a stale video
  }
  if (!s.snap.enabled) s.reason = "not requested";
}

RunRenderer::~RunRenderer() = default;

double RunRenderer::NextTime_s() const {
  const Impl& s = *impl_;
  const double given =
      s.next_time < s.times.size() ? s.times[s.next_time] : std::numeric_limits<double>::infinity();
  return std::min({given, s.next_periodic, s.next_frame});
}

void RunRenderer::Observe(const run::RunView& view) {
  Impl& s = *impl_;
  constexpr double kEps = 1e-9;
  bool scheduled = false;
  while (s.next_time < s.times.size() && s.times[s.next_time] <= view.t_s + kEps) {
    scheduled = true;
    ++s.next_time;
  }
  if (s.next_periodic <= view.t_s + kEps) {
    scheduled = true;
    while (s.next_periodic <= view.t_s + kEps) s.next_periodic += s.snap.every_s;
  }
  const bool frame = s.next_frame <= view.t_s + kEps;
  if (frame) {
    while (s.next_frame <= view.t_s + kEps) s.next_frame += 1.0 / s.video.fps;
  }
  const unsigned events = view.events & s.event_mask;
  const bool end = (view.events & run::kEventEnd) != 0;
  const bool snapshot = s.snap.enabled && (scheduled || events != 0);
  if ((snapshot || frame || end) && s.Ready(view)) {
    if (snapshot && s.status == "produced") {
      try {
        s.Snapshot(view, events);
      } catch (const std::exception& e) {  // the run goes on; the report says what failed
        s.status = "failed";
        s.reason = e.what();
      }
    }
    if (frame && s.ffmpeg) {
      try {
        s.ffmpeg->Write(s.renderer->Render(*view.data, s.video.camera, s.video.width,
                                           s.video.height, OverlaysOf(view, s.video.overlays)));
      } catch (const std::exception& e) {
        s.video_status = "failed";
        s.video_reason = e.what();
        s.video_frames = s.ffmpeg->frames();
        s.ffmpeg.reset();
      }
    }
  }
  if (end) {
    s.Finish();
    s.next_time = s.times.size();
    s.next_periodic = s.next_frame = std::numeric_limits<double>::infinity();
  }
}

nlohmann::json RunRenderer::Report() const {
  const Impl& s = *impl_;
  nlohmann::json j;
  j["snapshots"] = s.Summary();
  j["video"] = {{"status", s.video_status},
                {"reason", s.video_reason},
                {"file", s.video_status == "produced" ? "video.mp4" : ""},
                {"frames", s.video_frames},
                {"fps", s.video.fps},
                {"camera", s.video.camera}};
  return j;
}

}  // namespace dwa3d::sim::render
