#include "dwa3d/navigator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace dwa3d {
namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

OccupancyMapParams CheckedMapParams(const NavigatorParams& p) {
  const ValidationReport report = p.Validate();
  if (!report.ok()) throw std::invalid_argument(report.Summary("invalid NavigatorParams"));
  return p.map;
}

}  // namespace

const char* ToString(ReplanPolicy p) {
  switch (p) {
    case ReplanPolicy::kNever:
      return "never";
    case ReplanPolicy::kPeriodic:
      return "periodic";
    case ReplanPolicy::kWhenInvalid:
      return "when_invalid";
  }
  return "?";
}

bool ParseReplanPolicy(const std::string& text, ReplanPolicy* out) {
  for (ReplanPolicy p :
       {ReplanPolicy::kNever, ReplanPolicy::kPeriodic, ReplanPolicy::kWhenInvalid}) {
    if (text == ToString(p)) {
      *out = p;
      return true;
    }
  }
  return false;
}

const char* ToString(NavigatorState s) {
  switch (s) {
    case NavigatorState::kWaitingForMap:
      return "waiting_for_map";
    case NavigatorState::kPlanning:
      return "planning";
    case NavigatorState::kTracking:
      return "tracking";
    case NavigatorState::kGoalReached:
      return "goal_reached";
    case NavigatorState::kNoPath:
      return "no_path";
    case NavigatorState::kEmergencyBrake:
      return "emergency_brake";
    case NavigatorState::kSensorStale:
      return "sensor_stale";
    case NavigatorState::kEvading:
      return "evading";
  }
  return "?";
}

ValidationReport NavigatorParams::Validate() const {
  ValidationReport r;
  ValidationReport dwa_report = dwa3d::Validate(dwa);
  dwa_report.warnings.clear();  // the planner's own report (Dwa3dPlanner) carries them
  r.Merge("dwa", dwa_report);
  r.Merge("map", map.Validate());
  r.Merge("global", global.Validate());
  if (r.ok()) r.Merge("global", CheckGridSize(global, map.resolution_m));
  r.Merge("", RangeReport(*this));
  return r;
}

double YawOf(const Eigen::Isometry3d& X_WB) {
  const Eigen::Matrix3d R = X_WB.rotation();
  return std::atan2(R(1, 0), R(0, 0));
}

Navigator::Navigator(const NavigatorParams& params, std::vector<Eigen::Vector3d> goals_W)
    : params_(params),
      goals_(std::move(goals_W)),
      map_(CheckedMapParams(params)),
      motion_(params.motion_memory_s, params.motion_window_s, params.motion_min_speed_mps),
      dwa_(params.dwa),
      global_(MakeGlobalPlanner(params.global)) {
  if (goals_.empty()) throw std::invalid_argument("the mission has no goal");
  for (const Eigen::Vector3d& g : goals_) {
    if (!g.allFinite()) throw std::invalid_argument("a mission goal is not finite");
  }
}

Navigator::~Navigator() = default;

InsertStats Navigator::Observe(const PointCloud& cloud) {
  return map_.InsertScan(cloud.points_S, cloud.X_WS);
}

std::size_t Navigator::MarkTakeoffArea(const Eigen::Vector3d& axis_W, double radius_m,
                                       double z_min_m, double z_max_m) {
  return map_.MarkFreeIfUnknown(axis_W, radius_m, z_min_m, z_max_m);
}

bool Navigator::PlanTo(double t_s, const Eigen::Vector3d& p_W, NavigatorOutput* out) {
  const auto t0 = Clock::now();
  last_plan_t_s_ = t_s;
  last_check_t_s_ = t_s;
  GlobalPath path;
  const Eigen::Vector3d& goal = goals_[goal_index_];
  if (!params_.global.bounds_W.contains(p_W) || !params_.global.bounds_W.contains(goal)) {
    path.reason = "the drone or the goal is outside the planning bounds";
  } else {
    try {
      path = global_->Plan(map_, p_W, goal);
    } catch (const std::invalid_argument& e) {  // an endpoint it refuses: no path, retried
      path = GlobalPath{};
      path.reason = e.what();
    }
  }
  out->times.global_plan_s += Seconds(t0);
  out->replanned = true;
  out->plan_iterations = path.iterations;
  out->plan_ended_by = path.ended_by;
  if (!path.ok()) {
    no_path_ = true;
    return false;
  }
  path_ = std::move(path);
  have_path_ = true;
  no_path_ = false;
  waypoint_index_ = path_.waypoints_W.size() > 1 ? 1 : 0;  // waypoint 0 is where we are
  return true;
}

void Navigator::AdvanceWaypoint(const Eigen::Vector3d& p_W) {
  const auto& w = path_.waypoints_W;
  while (waypoint_index_ + 1 < w.size()) {
    const Eigen::Vector3d& current = w[waypoint_index_];
    const Eigen::Vector3d& next = w[waypoint_index_ + 1];
    const bool reached = (p_W - current).norm() <= params_.acceptance_radius_m;
    // Already closer to the next waypoint than the current one is: the current one is behind.
    const bool closer_to_next = (p_W - next).norm() < (current - next).norm();
    // Past the end of the segment being flown, measured along it: DWA-3D may keep the drone well
    // away from a waypoint placed near an obstacle (a path that is not size-aware), yet the drone
    // has made the progress the waypoint stood for.
    bool past_segment = false;
    if (waypoint_index_ > 0) {
      const Eigen::Vector3d d = current - w[waypoint_index_ - 1];
      past_segment =
          d.squaredNorm() > 0 && (p_W - w[waypoint_index_ - 1]).dot(d) >= d.squaredNorm();
    }
    if (!reached && !closer_to_next && !past_segment) break;
    ++waypoint_index_;
  }
}

bool Navigator::AcceptCloud(double t_s, const PointCloud& cloud) {
  if (!std::isfinite(t_s) || !std::isfinite(cloud.stamp_s) || !cloud.X_WS.matrix().allFinite()) {
    return false;
  }
  if (have_scan_ &&
      (cloud.stamp_s <= last_scan_stamp_s_ || (cloud.X_WS.matrix() == last_scan_X_WS_.matrix() &&
                                               cloud.points_S.size() == last_scan_points_))) {
    return false;  // a repeat: a frozen sensor or driver
  }
  have_scan_ = true;
  last_scan_t_s_ = t_s;
  last_scan_stamp_s_ = cloud.stamp_s;
  last_scan_X_WS_ = cloud.X_WS;
  last_scan_points_ = cloud.points_S.size();
  return true;
}

NavigatorOutput Navigator::Update(double t_s, const Eigen::Isometry3d& X_WB, const Twist& velocity,
                                  const PointCloud* cloud, const RangeReading* range) {
  NavigatorOutput out;
  if (cloud && !AcceptCloud(t_s, *cloud)) {
    out.cloud_rejected = true;
    cloud = nullptr;
  }
  if (cloud) {
    const auto t0 = Clock::now();
    const bool track = params_.dwa.predict_motion;
    out.insert = map_.InsertScan(cloud->points_S, cloud->X_WS, track ? &hit_in_free_ : nullptr);
    if (track) motion_.Update(t_s, hit_in_free_, map_);
    out.times.map_insert_s = Seconds(t0);
    map_ready_ = map_ready_ || out.insert.inserted > 0;
    map_changed_ = true;
  }
  out.goal_index = goal_index_;
  last_decision_.reset();
  last_evaluation_.reset();
  const Eigen::Vector3d p_W = X_WB.translation();
  out.pose_rejected = !X_WB.matrix().allFinite() || !std::isfinite(t_s) ||
                      !std::isfinite(velocity.vx_mps) || !std::isfinite(velocity.vz_mps) ||
                      !std::isfinite(velocity.wz_radps);
  if (params_.clear_own_volume && !out.pose_rejected) {
    const double half_h = 0.5 * params_.dwa.h_drone_m;
    const double r = params_.dwa.r_drone_m, z_lo = p_W.z() - half_h, z_hi = p_W.z() + half_h;
    if (params_.clear_own_volume_occupied) {
      map_.MarkFree(p_W, r, z_lo, z_hi);
    } else {
      map_.MarkFreeIfUnknown(p_W, r, z_lo, z_hi);
    }
  }
  if (range && range->origin_W.allFinite() && std::isfinite(range->range_m)) {
    const double bottom = range->origin_W.z() - range->range_m + params_.rangefinder_margin_m;
    if (bottom < range->origin_W.z()) {
      map_.MarkFreeIfUnknown(range->origin_W, params_.dwa.r_drone_m, bottom, range->origin_W.z());
    }
  }
  if (!map_ready_) {
    out.state = NavigatorState::kWaitingForMap;
    return out;
  }
  if (MissionComplete()) {
    out.state = NavigatorState::kGoalReached;
    return out;
  }
  // Stale or non-finite inputs: hover (a zero command, as DWA-3D's emergency brake) until they
  // are fresh again; the path and the map are kept.
  if (out.pose_rejected || t_s - last_scan_t_s_ > params_.scan_timeout_s) {
    out.state = NavigatorState::kSensorStale;
    return out;
  }

  // Goal reached: hover this cycle; the next goal is planned for on the next one.
  if ((p_W - goals_[goal_index_]).norm() <= params_.goal_tolerance_m) {
    ++goal_index_;
    have_path_ = false;
    no_path_ = false;
    out.goal_index = goal_index_;
    out.state = NavigatorState::kGoalReached;
    return out;
  }

  // Global planning and the replanning policy.
  bool plan_now = !have_path_ && (!no_path_ || t_s - last_plan_t_s_ >= params_.replan_period_s);
  if (have_path_ && params_.replan == ReplanPolicy::kPeriodic &&
      t_s - last_plan_t_s_ >= params_.replan_period_s) {
    plan_now = true;
  }
  if (have_path_ && params_.replan == ReplanPolicy::kWhenInvalid && map_changed_ &&
      t_s - last_check_t_s_ >= params_.validity_check_period_s) {
    last_check_t_s_ = t_s;
    map_changed_ = false;
    const auto t0 = Clock::now();
    // The segment being flown and every one after it.
    const auto& w = path_.waypoints_W;
    const std::size_t from = waypoint_index_ > 0 ? waypoint_index_ - 1 : 0;
    const std::vector<Eigen::Vector3d> ahead(w.begin() + static_cast<std::ptrdiff_t>(from),
                                             w.end());
    plan_now = !global_->PathValid(map_, ahead);
    out.times.global_plan_s += Seconds(t0);
  }
  if (plan_now && !PlanTo(t_s, p_W, &out) && !have_path_) {
    out.state = NavigatorState::kNoPath;
    return out;
  }
  if (!have_path_) {
    out.state = NavigatorState::kNoPath;
    return out;
  }

  AdvanceWaypoint(p_W);
  out.waypoint_index = waypoint_index_;
  out.subgoal_W = path_.waypoints_W[waypoint_index_];

  const auto t0 = Clock::now();
  final_approach_ = params_.goal_horizon && waypoint_index_ + 1 == path_.waypoints_W.size();
  approach_goal_W_ = out.subgoal_W;
  const RayHorizon horizon = ApproachHorizon();
  out.dwa = dwa_.Plan({p_W, YawOf(X_WB)}, velocity, out.subgoal_W, map_,
                      keep_evaluation_ ? &last_evaluation_.emplace() : nullptr,
                      final_approach_ ? &horizon : nullptr, &motion_.obstacles());
  out.times.dwa_s = Seconds(t0);
  out.command = out.dwa.command;
  last_decision_ = out.dwa;
  if (out.dwa.emergency_brake) {
    out.state = NavigatorState::kEmergencyBrake;
  } else if (out.dwa.evading) {
    out.state = NavigatorState::kEvading;
  } else {
    out.state = out.replanned ? NavigatorState::kPlanning : NavigatorState::kTracking;
  }
  return out;
}

RayHorizon Navigator::ApproachHorizon() const {
  // While the tracked waypoint is the mission goal, rays end just past it: what lies beyond the
  // goal must not make hovering at it score worse than flying past.
  return {approach_goal_W_, params_.dwa.r_drone_m};
}

std::vector<BeamRay> Navigator::ChosenBeam() const {
  if (!last_decision_ || last_decision_->emergency_brake) return {};
  const RayHorizon horizon = ApproachHorizon();
  return dwa_.BeamRays(last_decision_->predicted, last_decision_->command, map_,
                       final_approach_ ? &horizon : nullptr);
}

}  // namespace dwa3d
