// Scripted moving obstacles (the paper's ground robot carrying a cylinder): a MuJoCo mocap body
// moved along straight segments between waypoints at constant speed, in simulated time.
//
// Frames: W. Units: metres, seconds. The script starts at a simulated time, or once the drone
// starts moving (its horizontal speed first exceeds a threshold) plus a delay, and stops on
// arrival at its last waypoint or, with kWhenBlockingPath, once its centre comes within a
// horizontal distance of the drone's straight line to its current goal (the obstacle then stays
// there for the rest of the run). Not thread-safe; one Mover per body and run.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace dwa3d::sim::run {

enum class MoverStart { kAtTime, kWhenDroneMoves };
const char* ToString(MoverStart s);  // "time", "drone_moves"
enum class MoverStop { kOnArrival, kWhenBlockingPath };
const char* ToString(MoverStop s);  // "arrival", "blocking_path"

struct MoverScript {
  std::vector<Eigen::Vector3d> waypoints_W;  // >= 2; the first is the initial position
  double speed_mps = 0.3;                    // > 0
  MoverStart start = MoverStart::kWhenDroneMoves;
  double start_time_s = 0.0;            // kAtTime: simulated time; kWhenDroneMoves: delay after
  double drone_moving_speed_mps = 0.1;  // kWhenDroneMoves: the drone "moves" above this
  MoverStop stop = MoverStop::kOnArrival;
  double blocking_distance_m = 0.2;  // kWhenBlockingPath

  void Validate() const;  // throws std::invalid_argument naming the field
};

class Mover {
 public:
  explicit Mover(MoverScript script);  // validates

  // Advances the script to simulated time t_s (non-decreasing) given the drone's true position,
  // its horizontal speed and its current goal; returns the obstacle's position.
  const Eigen::Vector3d& Advance(double t_s, const Eigen::Vector3d& drone_p_W,
                                 double drone_speed_xy_mps, const Eigen::Vector3d& goal_W);

  const Eigen::Vector3d& position_W() const { return p_W_; }
  bool started() const { return started_; }
  bool stopped() const { return stopped_; }
  double start_time_s() const { return start_t_; }  // meaningful once started()

 private:
  MoverScript script_;
  Eigen::Vector3d p_W_;
  std::size_t segment_ = 0;  // moving from waypoints_W[segment_] to [segment_ + 1]
  double last_t_ = 0.0;
  double start_t_ = -1.0;  // < 0: not yet known
  bool started_ = false;
  bool stopped_ = false;
};

// Horizontal distance (m) from p to the segment a-b (a point when a == b in x, y).
double HorizontalDistanceToSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                   const Eigen::Vector3d& b);

}  // namespace dwa3d::sim::run
