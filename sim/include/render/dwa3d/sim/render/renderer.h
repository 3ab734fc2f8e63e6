// Renderer: MuJoCo's offscreen renderer (mjr) in an EglContext, with the testbed's overlays drawn
// into the MuJoCo scene, to RgbImage.
//
// Cameras (by name): "chase" (behind and above the drone, along its heading), "top" (straight
// down over the whole world), "side" (from -y, the x-z plane), "forward" (the drone's own
// camera, the model's `fpv` camera: first-person view), or any camera of the model by name
// (e.g. those a scenario's world.cameras adds).
//
// Overlays (world frame W, metres): the flown trajectory coloured by speed, the current global
// path, the tracked subgoal, the mission goals, the occupied OctoMap voxels coloured by height,
// the latest LiDAR points, and the DWA-3D beam of the chosen command (rays that met something in
// red, the others in green).
//
// Sizes: an image must fit the model's offscreen buffer (<visual><global offwidth offheight/>);
// a larger request is an error, never a silent crop.
//
// Ownership: the model must outlive the renderer; the renderer owns its mjvScene, mjrContext and
// a private mjData copy (Render never writes the caller's data). Thread safety: none; it renders
// in the EGL context current on its thread.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dwa3d/local/terms.h"
#include "dwa3d/map/occupancy_map.h"
#include "dwa3d/sim/render/egl_context.h"
#include "dwa3d/sim/render/image.h"

namespace dwa3d::sim::render {

struct Voxel {
  Eigen::Vector3d center_W = Eigen::Vector3d::Zero();
  double size_m = 0.1;  // edge
};

// The occupied leaves of the map (a pruned leaf keeps its size), at most `max_voxels` (the
// lowest first when there are more, so the floor-level view stays complete).
std::vector<Voxel> OccupiedVoxels(const OccupancyMap& map, std::size_t max_voxels = 200000);

struct Overlays {
  std::vector<Eigen::Vector3d> trajectory_W;  // flown positions, in order
  std::vector<double> speed_mps;              // at each trajectory point (colour)
  double speed_max_mps = 1.0;                 // the top of the colour scale
  std::vector<Eigen::Vector3d> global_path_W;
  std::optional<Eigen::Vector3d> subgoal_W;
  std::vector<Eigen::Vector3d> goals_W;
  std::vector<Voxel> voxels;
  std::vector<Eigen::Vector3f> lidar_points_W;  // drawn at most kMaxLidarPoints (evenly thinned)
  std::vector<BeamRay> beam;

  static constexpr std::size_t kMaxLidarPoints = 8000;
  std::size_t geom_count() const;  // scene geoms these overlays need
};

// The colours the overlays use (RGBA in [0, 1]); tests look for them in the image.
struct OverlayColors {
  static constexpr float kGoal[4] = {0.1f, 0.9f, 0.2f, 1.0f};
  static constexpr float kSubgoal[4] = {1.0f, 0.85f, 0.0f, 1.0f};
  static constexpr float kPath[4] = {0.2f, 0.4f, 1.0f, 1.0f};
  static constexpr float kRayHit[4] = {1.0f, 0.1f, 0.1f, 1.0f};
  static constexpr float kRayFree[4] = {0.2f, 0.9f, 0.4f, 0.35f};
  static constexpr float kLidar[4] = {0.9f, 0.9f, 0.95f, 1.0f};
};

// Throws std::invalid_argument when `model` cannot give `camera` (a named camera it lacks, the
// forward camera without the vehicle's `fpv` camera, the chase camera without `vehicle_body`).
void CheckCameraName(const mjModel& model, const std::string& camera,
                     const std::string& vehicle_body = "hexarotor");

class Renderer {
 public:
  // Makes the MuJoCo render context for `model` in `gl` (made current). `vehicle_body` is the
  // body the chase camera follows. Throws RenderUnavailable when MuJoCo cannot render in it.
  Renderer(const mjModel& model, const EglContext& gl,
           const std::string& vehicle_body = "hexarotor");
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;
  ~Renderer();

  // One frame of `data`'s state from `camera`, `width` x `height` pixels, with the overlays and
  // (when not empty) a text label in the top-left corner. Throws std::invalid_argument for an
  // unknown camera or a size beyond the offscreen buffer.
  RgbImage Render(const mjData& data, const std::string& camera, int width, int height,
                  const Overlays& overlays, const std::string& label = "");

  // Throws std::invalid_argument when `camera` is not one Render can use (for early checks).
  void CheckCamera(const std::string& camera) const;
  // The pixel (x right, y down, from the top-left corner) where p_W appeared in the last
  // Render; nullopt when it was behind the camera or there was no render yet.
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p_W) const;

  int buffer_width() const;  // the offscreen buffer: the largest image
  int buffer_height() const;
  const GlInfo& gl_info() const { return gl_.info(); }

 private:
  struct Impl;
  const EglContext& gl_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dwa3d::sim::render
