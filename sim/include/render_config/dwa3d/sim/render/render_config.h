// What a run renders: snapshots (at times, every N seconds, on events) and a video. Plain
// structs with defaults, read from a scenario's `snapshots:` and `video:` sections
// (world/scenario.h) and set by `dwa3d-sim run --snapshots / --video`. No GL here.
#pragma once

#include <string>
#include <vector>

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
};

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
};

}  // namespace dwa3d::sim::render
