// RunRenderer: the run observer that renders snapshots and the video of a closed-loop run.
//
//   <out>/snapshots/NNN_t<time>_<event>_<camera>.png   at the configured times, every N
//                                                       seconds and on the configured events
//   <out>/snapshots/contact_sheet.png                  thumbnails of them all
//   <out>/snapshots/snapshots.json                     status, the GL renderer, every image
//   <out>/video.mp4                                    the video camera (ffmpeg), when enabled
//
// The EGL context and renderer are made at the first look. When they cannot be had (no EGL, no
// GL) the run goes on and the snapshots and video are reported "skipped" with the reason, never
// as produced; a failure while rendering is reported "failed". Every file is written atomically
// (the video as a temporary file renamed when ffmpeg has finished).
//
// Frames use the true state; the overlays show what the planner has (its map, path, beam). Not
// thread-safe; one per run.
#pragma once

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "dwa3d/sim/render/render_config.h"
#include "dwa3d/sim/render/renderer.h"
#include "dwa3d/sim/run/simulation.h"

namespace dwa3d::sim::render {

// The overlays of `view` that `on` asks for (the LiDAR points in W from the frame's X_WS).
Overlays OverlaysOf(const run::RunView& view, const OverlayToggles& on);

// A frame's label: "t = 12.30 s  |  chase  |  emergency_brake" (run::RunEvent bits).
std::string FrameLabel(double t_s, const std::string& camera, unsigned events = 0);

// Throws std::invalid_argument naming the first camera of `snapshots`/`video` that `model`
// cannot give, or a size beyond its offscreen buffer (checked before a run starts).
void CheckRenderConfig(const mjModel& model, const SnapshotConfig& snapshots,
                       const VideoConfig& video, const std::string& vehicle_body = "hexarotor");

class RunRenderer : public run::RunObserver {
 public:
  RunRenderer(const SnapshotConfig& snapshots, const VideoConfig& video,
              const std::filesystem::path& out_dir);
  ~RunRenderer() override;

  double NextTime_s() const override;
  void Observe(const run::RunView& view) override;

  // After the run: {"snapshots": {status, reason, count, renderer, ...}, "video": {...}}, for
  // summary.json.
  nlohmann::json Report() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dwa3d::sim::render
