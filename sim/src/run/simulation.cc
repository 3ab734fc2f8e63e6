#include "dwa3d/sim/run/simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iterator>
#include <limits>
#include <optional>
#include <stdexcept>

#include "dwa3d/localization/height_fusion.h"
#include "dwa3d/sim/mujoco_handle.h"
#include "dwa3d/sim/run/clearance.h"
#include "dwa3d/sim/sensors/embree_scene.h"

namespace dwa3d::sim::run {
namespace {

void Require(bool ok, const std::string& field, const std::string& reason) {
  if (!ok) throw std::invalid_argument("SimulationConfig." + field + ": " + reason);
}

bool Positive(double v) { return std::isfinite(v) && v > 0.0; }

// A whole number of physics steps per period (the loop is lockstep on the physics clock).
int StepsPer(double period_s, double timestep_s, const char* field) {
  const double n = period_s / timestep_s;
  const long r = std::lround(n);
  Require(r >= 1 && std::abs(n - static_cast<double>(r)) < 1e-6, field,
          "must be a whole number of physics steps");
  return static_cast<int>(r);
}

// Height of the body origin above the floor point hit by the rangefinder ray (m), from the range
// and the rangefinder pose X_WR; roll and pitch are the IMU's, i.e. true.
double BodyHeightAboveFloor(double range_m, const Eigen::Vector3d& direction_R,
                            const Eigen::Isometry3d& X_WR, const Eigen::Vector3d& p_WB) {
  const Eigen::Vector3d d_W = X_WR.linear() * direction_R;
  return -range_m * d_W.z() + (p_WB.z() - X_WR.translation().z());
}

}  // namespace

const char* ToString(Outcome o) {
  switch (o) {
    case Outcome::kSuccess:
      return "success";
    case Outcome::kCollision:
      return "collision";
    case Outcome::kTimeout:
      return "timeout";
    case Outcome::kStuck:
      return "stuck";
    case Outcome::kDiverged:
      return "diverged";
    case Outcome::kError:
      return "error";
  }
  return "?";
}

namespace {
constexpr std::pair<unsigned, const char*> kEventNames[] = {
    {kEventStart, "start"},
    {kEventFirstObstacle, "first_obstacle"},
    {kEventEmergencyBrake, "emergency_brake"},
    {kEventCollision, "collision"},
    {kEventGoalReached, "goal_reached"},
    {kEventEnd, "end"}};
}  // namespace

std::vector<std::string> EventNames(unsigned events) {
  std::vector<std::string> names;
  for (const auto& [bit, name] : kEventNames) {
    if (events & bit) names.push_back(name);
  }
  return names;
}

unsigned EventFromName(const std::string& name) {
  for (const auto& [bit, n] : kEventNames) {
    if (name == n) return bit;
  }
  return 0;
}

void SimulationConfig::Validate() const {
  Require(!world_mjcf.empty(), "world_mjcf", "is empty");
  Require(start_p_W.allFinite() && std::isfinite(start_yaw_rad), "start", "must be finite");
  Require(std::isfinite(ground_z_m) && ground_z_m <= start_p_W.z(), "ground_z_m",
          "must be finite and below the start");
  Require(!goals_W.empty(), "goals_W", "the mission has no goal");
  for (const auto& g : goals_W) Require(g.allFinite(), "goals_W", "must be finite");
  Require(Positive(navigator_period_s), "navigator_period_s", "must be finite and > 0");
  Require(std::isfinite(initial_hover_s) && initial_hover_s >= 0, "initial_hover_s",
          "must be >= 0");
  // At most 1e6 s: the step count (time / timestep) must fit a long (docs/hardening.md).
  Require(Positive(time_limit_s) && time_limit_s <= 1e6, "time_limit_s", "must be in (0, 1e6] s");
  Require(Positive(clearance_range_m), "clearance_range_m", "must be finite and > 0");
  Require(std::isfinite(clearance_tolerance_m) && clearance_tolerance_m >= 0.0 &&
              clearance_tolerance_m <= 0.05,
          "clearance_tolerance_m", "must be in [0, 0.05] m");
  Require(Positive(stuck_after_s), "stuck_after_s", "must be finite and > 0");
  const auto nav_errors = navigator.Validate();
  Require(nav_errors.empty(), "navigator", nav_errors.empty() ? "" : nav_errors.front());
  vehicle.Validate();
  lidar.Validate();
  rangefinder.Validate();
  localization.Validate();
  faults.Validate();
  for (const auto& m : movers) m.script.Validate();
}

struct Simulation::Impl {
  SimulationConfig config;
  std::unique_ptr<vehicle::VehicleSim> vehicle;
  std::unique_ptr<sensors::EmbreeScene> scene;
  std::unique_ptr<sensors::LidarEmulator> lidar;
  std::unique_ptr<sensors::Rangefinder> rangefinder;
  int rangefinder_site = -1;
  std::unique_ptr<Navigator> navigator;
  std::unique_ptr<ClearanceProbe> clearance;
  bool drift = false;  // localization.mode == kDrift
  std::unique_ptr<sensors::OdometryEmulator> odometry;
  std::optional<HeightFusion> height_fusion;
  std::vector<char> is_drone_geom;
  std::vector<char> is_obstacle_geom;  // not the drone, the ground plane or the arena shell
  std::vector<Mover> movers;
  std::vector<int> mover_mocap_ids;
  int physics_per_nav = 1;
  int physics_per_lidar = 1;
};

Simulation::Simulation(const SimulationConfig& config) : impl_(std::make_unique<Impl>()) {
  config.Validate();
  Impl& s = *impl_;
  s.config = config;
  ModelPtr model = LoadModelFile(config.world_mjcf);
  const int body = mj_name2id(model.get(), mjOBJ_BODY, config.vehicle_body.c_str());
  Require(body >= 0, "vehicle_body", "no body '" + config.vehicle_body + "' in the world");
  Require(mj_name2id(model.get(), mjOBJ_SITE, config.lidar_site.c_str()) >= 0, "lidar_site",
          "no site '" + config.lidar_site + "' in the world");
  s.is_drone_geom.assign(static_cast<size_t>(model->ngeom), 0);
  s.is_obstacle_geom.assign(static_cast<size_t>(model->ngeom), 0);
  const int arena = mj_name2id(model.get(), mjOBJ_BODY, "arena");
  for (int g = 0; g < model->ngeom; ++g) {
    const int root = model->body_rootid[model->geom_bodyid[g]];
    s.is_drone_geom[static_cast<size_t>(g)] = root == body;
    s.is_obstacle_geom[static_cast<size_t>(g)] =
        root != body && model->geom_bodyid[g] != arena && model->geom_type[g] != mjGEOM_PLANE;
  }
  for (const auto& mb : config.movers) {
    const int id = mj_name2id(model.get(), mjOBJ_BODY, mb.body.c_str());
    Require(id >= 0 && model->body_mocapid[id] >= 0, "movers",
            "no mocap body '" + mb.body + "' in the world");
    s.movers.emplace_back(mb.script);
    s.mover_mocap_ids.push_back(model->body_mocapid[id]);
  }
  s.vehicle = std::make_unique<vehicle::VehicleSim>(std::move(model), config.vehicle);
  s.vehicle->ResetToHover(config.start_p_W, config.start_yaw_rad);
  sensors::SceneConfig scene_config;
  scene_config.excluded_root_body = config.vehicle_body;
  s.scene = std::make_unique<sensors::EmbreeScene>(s.vehicle->model(), scene_config);
  s.lidar = std::make_unique<sensors::LidarEmulator>(config.lidar, config.seed);
  s.clearance = std::make_unique<ClearanceProbe>(s.vehicle->model(), body);
  s.rangefinder = std::make_unique<sensors::Rangefinder>(config.rangefinder, config.seed);
  s.rangefinder_site = mj_name2id(&s.vehicle->model(), mjOBJ_SITE, config.rangefinder_site.c_str());
  Require(s.rangefinder_site >= 0, "rangefinder_site",
          "no site '" + config.rangefinder_site + "' in the world");
  s.drift = config.localization.mode == sensors::LocalizationMode::kDrift;
  if (s.drift) {
    s.odometry = std::make_unique<sensors::OdometryEmulator>(config.localization, config.seed);
    if (config.localization.height_fusion) {
      HeightFusionParams fusion;
      fusion.odometry_weight = config.localization.fusion_weight;
      s.height_fusion.emplace(fusion);
    }
  }
  SeedOmpl(static_cast<std::uint32_t>(config.seed));  // before any OMPL object exists
  NavigatorParams nav = config.navigator;
  nav.global.seed = static_cast<std::uint32_t>(config.seed);
  s.navigator = std::make_unique<Navigator>(nav, config.goals_W);
  s.navigator->setKeepEvaluation(config.record_evaluations);
  const double dt = s.vehicle->timestep_s();
  s.physics_per_nav = StepsPer(config.navigator_period_s, dt, "navigator_period_s");
  s.physics_per_lidar = StepsPer(config.lidar.period_s(), dt, "lidar.rate_hz");
}

Simulation::~Simulation() = default;

namespace {

using WallClock = std::chrono::steady_clock;

// Adds the wall time since the last Lap to *into (stage timing for reports only).
class Lap {
 public:
  void To(double* into) {
    const auto now = WallClock::now();
    *into += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }
  void Reset() { last_ = WallClock::now(); }

 private:
  WallClock::time_point last_ = WallClock::now();
};

}  // namespace

RunResult Simulation::Run(RunObserver* observer) {
  Impl& s = *impl_;
  const SimulationConfig& c = s.config;
  const auto wall_start = std::chrono::steady_clock::now();
  RunResult r;
  r.min_clearance_m = c.clearance_range_m;
  r.time_below_clearance_s.assign(std::size(kClearanceThresholds_m), 0.0);
  for (const auto& mb : c.movers) {
    r.movers.push_back({mb.body, -1.0, false, mb.script.waypoints_W.front(),
                        std::numeric_limits<double>::infinity()});
  }

  // Takeoff: the drone came up through the column below its start.
  s.navigator->markTakeoffArea(c.start_p_W, c.navigator.dwa.r_drone_m, c.ground_z_m,
                               c.start_p_W.z());

  const mjModel& m = s.vehicle->model();
  Twist command;
  std::optional<PointCloud> pending_cloud;
  // Fault state (sensors::LoopFaults): the frame a frozen LiDAR repeats, the reading a stuck
  // rangefinder repeats, an overrunning planner's late command.
  std::optional<PointCloud> frozen_cloud;
  std::optional<std::optional<double>> stuck_range;
  std::optional<Twist> late_command;
  long late_command_step = 0, planner_busy_until_step = 0;
  Eigen::Vector3d last_subgoal = Eigen::Vector3d::Zero();
  NavigatorState last_state = NavigatorState::kWaitingForMap;
  double cycle_clearance = c.clearance_range_m;
  double best_goal_distance = std::numeric_limits<double>::infinity();
  double best_goal_t = 0.0;
  std::size_t goal_index = 0;
  double t_good = 0.0;  // simulated time after the last step that did not diverge
  Eigen::Vector3d last_p = c.start_p_W;
  double speed_sum = 0.0;
  int speed_samples = 0;
  const long total_steps = std::lround(c.time_limit_s / s.vehicle->timestep_s());
  auto finish = [&](Outcome o, std::string reason) {
    r.outcome = o;
    r.reason = std::move(reason);
  };
  // Observer state: the latest frame (true sensor pose) and the events still to report.
  std::optional<PointCloud> observed_cloud;
  unsigned events = 0;
  bool started = false, obstacle_seen = false, braking = false;
  auto observe = [&](unsigned ev) {
    RunView view;
    view.t_s = s.vehicle->time_s();
    view.model = &m;
    view.data = &s.vehicle->data();
    view.navigator = s.navigator.get();
    view.trajectory = &r.trajectory;
    view.last_cloud = observed_cloud ? &*observed_cloud : nullptr;
    view.events = ev;
    observer->Observe(view);
  };

  ClearanceMonitor clearance_monitor(*s.clearance, c.clearance_tolerance_m);
  // Collision detection is most of a physics step and finds nothing while the drone is clear of
  // everything: skipped where the clearance (a lower bound, within the probe's 2 cm) exceeds the
  // geoms' margin by kCollisionSkipMargin_m. The steps are then exactly those with it.
  constexpr double kCollisionSkipMargin_m = 0.05;
  const double skip_collisions_above_m = s.vehicle->max_geom_margin_m() + kCollisionSkipMargin_m;
  double last_clearance = -std::numeric_limits<double>::infinity();
  LoopTimes loop_times;
  Lap lap;
  // An exception inside the loop (a sensor or planner error) ends the run as "error" and keeps
  // the trajectory so far.
  try {
    for (long step = 0;; ++step) {
      const double t = s.vehicle->time_s();
      lap.Reset();
      const bool navigating = t >= c.initial_hover_s - 1e-9;

      if (step % s.physics_per_lidar == 0) {
        s.scene->Update(s.vehicle->data());
        const sensors::LidarFrozen* frozen = sensors::ActiveAt(c.faults.lidar_frozen, t);
        std::optional<sensors::LidarFrame> frame;
        if (!frozen || !frozen_cloud) {
          frame =
              s.lidar->Scan(*s.scene, sensors::SiteMotion(m, s.vehicle->data(), c.lidar_site), t);
        }
        if (frame || (frozen && frozen_cloud)) {
          PointCloud cloud;
          if (frame) {
            cloud.X_WS = frame->X_WS;
            cloud.stamp_s = frame->stamp_s;
            cloud.points_S.reserve(frame->points.size());
            for (const auto& p : frame->points) cloud.points_S.push_back(p.p_S);
            if (!c.faults.lidar_frozen.empty()) frozen_cloud = cloud;
          } else {  // fault: the last frame again
            cloud = *frozen_cloud;
            if (frozen->restamp) cloud.stamp_s = t;
          }
          if (observer) {
            observed_cloud = cloud;
            for (std::size_t i = 0; frame && i < frame->points.size() && !obstacle_seen; ++i) {
              const int g = frame->points[i].geom_id;
              obstacle_seen = g >= 0 && s.is_obstacle_geom[static_cast<size_t>(g)];
              if (obstacle_seen) events |= kEventFirstObstacle;
            }
          }
          if (navigating || s.drift) {  // drift: inserted at the cycle, from the estimate
            pending_cloud = std::move(cloud);
          } else {
            s.navigator->observe(cloud);  // hover scan
          }
        }
        lap.To(&loop_times.lidar_s);
      }

      if (step % s.physics_per_nav == 0) {
        const vehicle::RigidBodyState x = s.vehicle->State();
        Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
        X_WB.linear() = x.q_WB.toRotationMatrix();
        X_WB.translation() = x.p_W;
        const double yaw = YawOf(X_WB);
        const double cy = std::cos(yaw), sy = std::sin(yaw);
        Twist measured;
        measured.vx_mps = cy * x.v_W.x() + sy * x.v_W.y();
        measured.vz_mps = x.v_W.z();
        measured.wz_radps = (x.q_WB * x.w_B).z();

        TrajectorySample row;
        row.t_s = t;
        row.truth = x;
        row.executed = measured;
        row.vy_mps = -sy * x.v_W.x() + cy * x.v_W.y();
        row.clearance_m = cycle_clearance;
        cycle_clearance = c.clearance_range_m;
        std::optional<sensors::SensorMotion> rf;
        std::optional<double> range;
        if (navigating) {
          rf = sensors::SiteMotion(m, s.vehicle->data(), c.rangefinder_site);
          range = s.rangefinder->Measure(*s.scene, rf->X_WS, t);
          if (sensors::ActiveAt(c.faults.rangefinder_stuck, t) && stuck_range) {
            range = *stuck_range;  // fault: the last reading again
          } else {
            stuck_range = range;
          }
        }
        // Ground truth: the true poses as they are (byte-identical runs); drift: the estimate and
        // its correction C_W applied to every sensor pose the navigator sees.
        Eigen::Isometry3d X_WB_nav = X_WB;
        Eigen::Isometry3d C_W = Eigen::Isometry3d::Identity();
        if (s.drift) {
          s.odometry->AdvanceTo(t);
          X_WB_nav = s.odometry->Estimate(X_WB);
          if (s.height_fusion) {
            std::optional<double> height_m;
            if (range) {
              height_m = BodyHeightAboveFloor(*range, c.rangefinder.direction_R, rf->X_WS, x.p_W);
            }
            X_WB_nav.translation().z() =
                s.height_fusion->Update(X_WB_nav.translation().z(), height_m);
          }
          C_W = X_WB_nav * X_WB.inverse();
          if (pending_cloud) pending_cloud->X_WS = C_W * pending_cloud->X_WS;
          if (!navigating && pending_cloud) {  // hover scan
            s.navigator->observe(*pending_cloud);
            pending_cloud.reset();
          }
        }
        // Fault: the estimate (and with it every sensor pose the navigator sees) jumps or is NaN.
        const sensors::PoseFault* pose_fault =
            navigating ? sensors::ActiveAt(c.faults.pose, t) : nullptr;
        if (pose_fault) {
          Eigen::Isometry3d F = Eigen::Isometry3d::Identity();
          if (pose_fault->nan) {
            F.matrix().setConstant(std::numeric_limits<double>::quiet_NaN());
          } else {
            F.translation() = pose_fault->offset_W;
          }
          X_WB_nav = F * X_WB_nav;
          C_W = F * C_W;
          if (pending_cloud) pending_cloud->X_WS = F * pending_cloud->X_WS;
        }
        row.X_WB_estimate = X_WB_nav;
        // Fault: a late command arrives (before this cycle's own, which replaces it).
        if (late_command && step >= late_command_step) {
          command = *late_command;
          late_command.reset();
        }
        if (navigating && step < planner_busy_until_step) {  // fault: this cycle is skipped
          pending_cloud.reset();                             // the busy planner drops the frame
          row.subgoal_W = last_subgoal;
          row.state = last_state;
        } else if (navigating) {
          const Eigen::Vector3d p_WR = s.drift || pose_fault
                                           ? Eigen::Vector3d(C_W * rf->X_WS.translation())
                                           : Eigen::Vector3d(rf->X_WS.translation());
          RangeReading reading{p_WR, range.value_or(0.0)};
          const NavigatorOutput out =
              s.navigator->update(t, X_WB_nav, measured, pending_cloud ? &*pending_cloud : nullptr,
                                  range ? &reading : nullptr);
          pending_cloud.reset();
          lap.Reset();  // the navigator times its own stages
          if (!std::isfinite(out.command.vx_mps) || !std::isfinite(out.command.vz_mps) ||
              !std::isfinite(out.command.wz_radps)) {
            throw std::logic_error("the navigator returned a non-finite command");
          }
          if (const sensors::PlannerOverrun* o = sensors::ActiveAt(c.faults.planner_overruns, t)) {
            late_command = out.command;  // fault: the command arrives late_cycles periods late
            late_command_step = step + static_cast<long>(o->late_cycles) * s.physics_per_nav;
            planner_busy_until_step = late_command_step;
          } else {
            command = out.command;
          }
          last_subgoal = out.subgoal_W;
          last_state = out.state;
          row.subgoal_W = out.subgoal_W;
          row.state = out.state;
          row.times = out.times;
          r.emergency_brakes += out.state == NavigatorState::kEmergencyBrake ? 1 : 0;
          r.replans += out.replanned ? 1 : 0;
          if (out.replanned && !s.navigator->path().empty() &&
              (r.paths.empty() || r.paths.back().waypoints_W != s.navigator->path())) {
            r.paths.push_back({t, s.navigator->path(), out.plan_iterations, out.plan_ended_by});
          }
          if (!started) events |= kEventStart;
          started = true;
          const bool brake = out.state == NavigatorState::kEmergencyBrake;
          if (brake && !braking) events |= kEventEmergencyBrake;
          braking = brake;
          if (out.goal_index != goal_index) {  // a new goal: progress is measured afresh
            if (out.goal_index < c.goals_W.size()) events |= kEventGoalReached;
            goal_index = out.goal_index;
            best_goal_distance = std::numeric_limits<double>::infinity();
          }
        }
        if (navigating) {
          const double speed = std::hypot(x.v_W.x(), x.v_W.y());
          speed_sum += speed;
          ++speed_samples;
          r.max_speed_xy_mps = std::max(r.max_speed_xy_mps, speed);
          r.path_length_m += (x.p_W - last_p).norm();
        }
        last_p = x.p_W;
        row.command = command;
        lap.To(&loop_times.record_s);
        row.loop = loop_times;
        loop_times = LoopTimes{};
        r.trajectory.push_back(row);

        if (s.navigator->missionComplete()) {
          r.time_to_goal_s = t - c.initial_hover_s;
          finish(Outcome::kSuccess, "every goal reached");
          break;
        }
        // Stuck: no progress toward the current goal for stuck_after_s.
        if (navigating) {
          const std::size_t gi = std::min(s.navigator->goals().size() - 1, goal_index);
          const double d = (x.p_W - s.navigator->goals()[gi]).norm();
          if (d < best_goal_distance - 0.1) {
            best_goal_distance = d;
            best_goal_t = t;
          } else if (t - best_goal_t > c.stuck_after_s) {
            finish(Outcome::kStuck, "no progress toward goal " + std::to_string(gi) + " for " +
                                        std::to_string(c.stuck_after_s) + " s");
            break;
          }
        }
        if (step >= total_steps) {
          finish(Outcome::kTimeout, "time limit reached");
          break;
        }
      }

      if (observer && (events != 0 || s.vehicle->time_s() >= observer->NextTime_s() - 1e-9)) {
        observe(events);
        events = 0;
      }
      lap.To(&loop_times.record_s);
      if (!s.movers.empty()) {
        const vehicle::RigidBodyState x = s.vehicle->State();
        const std::size_t gi = std::min(s.navigator->goals().size() - 1, goal_index);
        for (std::size_t k = 0; k < s.movers.size(); ++k) {
          const Eigen::Vector3d& p =
              s.movers[k].Advance(s.vehicle->time_s(), x.p_W, std::hypot(x.v_W.x(), x.v_W.y()),
                                  s.navigator->goals()[gi]);
          s.vehicle->SetMocapPosition(s.mover_mocap_ids[k], p);
          RunResult::MoverRecord& rec = r.movers[k];
          rec.start_t_s = s.movers[k].started() ? s.movers[k].start_time_s() : -1.0;
          rec.stopped = s.movers[k].stopped();
          rec.final_W = p;
          rec.min_distance_xy_m = std::min(rec.min_distance_xy_m, (p - x.p_W).head<2>().norm());
        }
      }
      lap.To(&loop_times.movers_s);
      // Movers move at most ~1 mm per step: far inside the margin above.
      s.vehicle->SetCollisionDetection(!(last_clearance > skip_collisions_above_m));
      if (!s.vehicle->Step({command.vx_mps, command.vz_mps, command.wz_radps})) {
        finish(Outcome::kDiverged, s.vehicle->divergence_reason());
        break;
      }
      t_good = s.vehicle->time_s();
      lap.To(&loop_times.physics_s);
      // Clearance every step (exact or its bound); a collision is MuJoCo's own contact between
      // the drone and anything.
      const mjData& d = s.vehicle->data();
      const double clearance = clearance_monitor.Sample(d, c.clearance_range_m);
      last_clearance = clearance;
      cycle_clearance = std::min(cycle_clearance, clearance);
      r.min_clearance_m = std::min(r.min_clearance_m, clearance);
      for (std::size_t k = 0; k < r.time_below_clearance_s.size(); ++k) {
        if (clearance < kClearanceThresholds_m[k]) r.time_below_clearance_s[k] += m.opt.timestep;
      }
      bool touching = false;
      for (int i = 0; i < d.ncon; ++i) {
        const mjContact& con = d.contact[i];
        const bool a = s.is_drone_geom[static_cast<size_t>(con.geom1)] != 0;
        const bool b = s.is_drone_geom[static_cast<size_t>(con.geom2)] != 0;
        touching = touching || (a != b && con.dist < 0);
      }
      lap.To(&loop_times.clearance_s);
      if (touching) {
        ++r.contacts;
        finish(Outcome::kCollision,
               "the drone touched an obstacle at t=" + std::to_string(s.vehicle->time_s()) + " s");
        break;
      }
    }
  } catch (const std::exception& e) {
    finish(Outcome::kError, std::string("internal error at t=") +
                                std::to_string(s.vehicle->time_s()) + " s: " + e.what());
  }
  if (observer) {
    if (r.outcome == Outcome::kSuccess) events |= kEventGoalReached;
    if (r.outcome == Outcome::kCollision) events |= kEventCollision;
    try {
      observe(events | kEventEnd);
    } catch (const std::exception& e) {
      if (r.outcome != Outcome::kError) {
        finish(Outcome::kError, std::string("internal error in the run's observer: ") + e.what());
      }
    }
  }
  // MuJoCo resets mjData (time included) on the instabilities that end a diverged run.
  r.sim_time_s = r.outcome == Outcome::kDiverged ? t_good : s.vehicle->time_s();
  r.mean_speed_xy_mps = speed_samples > 0 ? speed_sum / speed_samples : 0.0;
  r.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return r;
}

}  // namespace dwa3d::sim::run
