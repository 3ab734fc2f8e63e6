// Plain types shared by the planner's API. Frames: W is the world (z up), B the body (x forward,
// z up), S the sensor. Units: metres, seconds, radians.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace dwa3d {

// The state DWA-3D works with: position in W and yaw about W's z axis.
struct Pose {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
};

// The paper's control vector v = (v_x, v_z, w_z): forward speed along the heading (m/s), vertical
// speed in W (m/s, up positive), yaw rate (rad/s, counter-clockwise seen from above positive).
// Used both for the current velocity and for commands.
struct Twist {
  double vx_mps = 0.0;
  double vz_mps = 0.0;
  double wz_radps = 0.0;
};

// One LiDAR frame: points in the sensor frame S and the pose of S in W when it was taken.
struct PointCloud {
  std::vector<Eigen::Vector3f> points_S;
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  double stamp_s = 0.0;
};

// One reading of the downward 1D LiDAR: the sensor's position in W and the range measured along
// its axis (straight down when the drone is level).
struct RangeReading {
  Eigen::Vector3d origin_W = Eigen::Vector3d::Zero();
  double range_m = 0.0;
};

// A moving obstacle as tracked at some time t (MotionTracker), assumed to move on at constant
// velocity: at t + s it is the vertical cylinder of radius_m around p_W + s v_W between z_min_m
// and z_max_m.
struct MovingObstacle {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  // m/s
  double radius_m = 0.0;
  double z_min_m = 0.0;
  double z_max_m = 0.0;
};

// Wraps an angle to [-pi, pi].
double WrapAngle(double angle_rad);

}  // namespace dwa3d
