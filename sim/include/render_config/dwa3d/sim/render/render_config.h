// What a run renders: snapshots (at times, every N seconds, on events) and a video. Plain
// structs with defaults, read from a scenario's `snapshots:` and `video:` sections
// (world/scenario.h) and set by `dwa3d-sim run --snapshots / --video`. No GL here.
#pragma once

#include <string>
#include <vector>

#include "dwa3d/param_info.h"

namespace dwa3d::sim::render {

// The cameras every world has (renderer.h says what each shows).
inline constexpr const char* kBuiltInCameras[] = {"chase", "top", "side", "forward"};
inline bool IsBuiltInCamera(const std::string& name) {
  for (const char* c : kBuiltInCameras) {
    if (name == c) return true;
  }
  return false;
}

// Which overlays a frame carries (renderer.h).
struct OverlayToggles {
  bool trajectory = true;   // the flown path, coloured by speed
  bool global_path = true;  // the current global path
  bool subgoal = true;      // the tracked waypoint
  bool goals = true;        // the mission goals
  bool voxels = true;       // occupied OctoMap voxels, coloured by height
  bool lidar = true;        // the latest LiDAR frame
  bool beam = true;         // DWA-3D's beam of the chosen command

  // Every field once (param_info.h): `snapshots.overlays`, `video.overlays`.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(ParamInfo{"trajectory", "", "the flown path, coloured by speed"}, &trajectory);
    a->Visit(ParamInfo{"global_path", "", "the current global path"}, &global_path);
    a->Visit(ParamInfo{"subgoal", "", "the tracked waypoint"}, &subgoal);
    a->Visit(ParamInfo{"goals", "", "the mission goals"}, &goals);
    a->Visit(ParamInfo{"voxels", "", "occupied OctoMap voxels, coloured by height"}, &voxels);
    a->Visit(ParamInfo{"lidar", "", "the latest LiDAR frame"}, &lidar);
    a->Visit(ParamInfo{"beam", "", "DWA-3D's beam of the chosen command"}, &beam);
  }
};

// The image sizes a frame may have, in pixels (the offscreen buffer's limits).
inline constexpr int kMinImageSize = 16;
inline constexpr int kMaxImageSize = 8192;

struct SnapshotConfig {
  bool enabled = false;
  // chase, top, side, forward, or a camera of the world (world.cameras, an MJCF include).
  std::vector<std::string> cameras = {"chase"};
  std::vector<double> times_s;  // simulated times
  double every_s = 0.0;         // also every this many simulated seconds from t = 0; 0: never
  // start, first_obstacle, emergency_brake, collision, goal_reached, end (run::EventNames).
  std::vector<std::string> events = {"start",     "first_obstacle", "emergency_brake",
                                     "collision", "goal_reached",   "end"};
  int width = 1280;  // pixels; the world's offscreen buffer is made at least this large
  int height = 720;
  int max_images = 200;  // a run with many emergency brakes stops adding images here
  int contact_sheet_columns = 4;
  int contact_sheet_thumb_width = 320;
  OverlayToggles overlays;

  // Every field but the overlays once (param_info.h): `snapshots`; the reader adds the overlays
  // section, known camera and event names and at least one camera.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(ParamInfo{"enabled", "", "the run writes snapshots (also dwa3d-sim run --snapshots)"},
             &enabled);
    a->Visit(ParamInfo{"cameras", "", "chase, top, side, forward or a world.cameras name"},
             &cameras);
    a->Visit(ParamInfo{"times_s", "s", "at these simulated times", 0.0}, &times_s);
    a->Visit(ParamInfo{"every_s", "s",
                       "also every this many simulated seconds from t = 0 (0: never)", 0.0},
             &every_s);
    a->Visit(ParamInfo{"events", "",
                       "also at start, first_obstacle, emergency_brake, collision, goal_reached, "
                       "end"},
             &events);
    a->Visit(ParamInfo{"width", "", "in pixels", kMinImageSize, kMaxImageSize}, &width);
    a->Visit(ParamInfo{"height", "", "in pixels", kMinImageSize, kMaxImageSize}, &height);
    a->Visit(ParamInfo{"max_images", "", "a run stops adding images here", 1.0}, &max_images);
    a->Visit(ParamInfo{"contact_sheet_columns", "", "of contact_sheet.png", 1.0},
             &contact_sheet_columns);
    a->Visit(ParamInfo{"contact_sheet_thumb_width", "", "in pixels", 16.0, 4096.0},
             &contact_sheet_thumb_width);
  }
};

// An MP4 of one camera through ffmpeg, one frame every 1/fps simulated seconds: it plays in
// real time whatever the real-time factor.
struct VideoConfig {
  bool enabled = false;
  std::string camera = "chase";
  double fps = 25.0;
  int width = 1280;  // even (H.264 with 4:2:0 chroma)
  int height = 720;
  OverlayToggles overlays = [] {
    OverlayToggles o;
    o.voxels = false;  // the costliest overlay; on for snapshots
    o.lidar = false;
    return o;
  }();

  // Every field but the overlays once (param_info.h): `video`; the reader adds the overlays
  // section, a known camera and an even size.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(ParamInfo{"enabled", "", "the run writes video.mp4 (also dwa3d-sim run --video)"},
             &enabled);
    a->Visit(ParamInfo{"camera", "", "chase, top, side, forward or a world.cameras name"}, &camera);
    a->Visit(ParamInfo{"fps", "fps", "one frame every 1/fps simulated seconds", 0.0, 240.0, true},
             &fps);
    a->Visit(ParamInfo{"width", "", "in pixels, even (H.264, 4:2:0)", kMinImageSize, kMaxImageSize},
             &width);
    a->Visit(ParamInfo{"height", "", "in pixels, even", kMinImageSize, kMaxImageSize}, &height);
  }
};

}  // namespace dwa3d::sim::render
