#include "dwa3d/sim/run/simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iterator>
#include <limits>
#include <optional>
#include <stdexcept>

#include "dwa3d/sim/mujoco_handle.h"
#include "dwa3d/sim/run/clearance.h"
#include "dwa3d/sim/run/loop.h"
#include "dwa3d/sim/sensors/embree_scene.h"

namespace dwa3d::sim::run {
namespace {

void Require(bool ok, const std::string& field, const std::string& reason) {
  if (!ok) throw std::invalid_argument("SimulationConfig." + field + ": " + reason);
}

bool Positive(double v) { return std::isfinite(v) && v > 0.0; }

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
  // The parts' reports: the first error of each, under the part's name.
  const auto part = [](const char* name, const ValidationReport& r) {
    Require(r.ok(), name, r.ok() ? "" : r.errors.front().ToString());
  };
  part("navigator", navigator.Validate());
  vehicle.Validate();
  part("lidar", lidar.Validate());
  part("rangefinder", rangefinder.Validate());
  part("localization", localization.Validate());
  part("faults", faults.Validate());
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
  std::optional<Estimator> estimator;
  std::optional<SensorSchedule> schedule;
  std::vector<char> is_drone_geom;
  std::vector<char> is_obstacle_geom;  // not the drone, the ground plane or the arena shell
  std::vector<int> mover_mocap_ids;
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
  s.estimator.emplace(config.localization, config.rangefinder.direction_R, config.faults.pose,
                      config.seed, config.faults.odometry_z_drift);
  SeedOmpl(static_cast<std::uint32_t>(config.seed));  // before any OMPL object exists
  NavigatorParams nav = config.navigator;
  nav.global.seed = static_cast<std::uint32_t>(config.seed);
  s.navigator = std::make_unique<Navigator>(nav, config.goals_W);
  s.navigator->SetKeepEvaluation(config.record_evaluations);
  s.schedule.emplace(config.navigator_period_s, config.lidar.period_s(), s.vehicle->timestep_s());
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
  RunMetrics metrics(&r, c.clearance_range_m, c.start_p_W);
  ProgressWatch progress(c.stuck_after_s);
  EventTracker events(s.is_obstacle_geom);
  LidarFeed lidar_feed(c.faults.lidar_frozen);
  RangeFeed range_feed(c.faults.rangefinder_stuck);
  CommandLink link(c.faults.planner_overruns, s.schedule->physics_per_nav);
  MoverStage movers(c.movers);
  PhysicsStage physics(s.vehicle.get(), *s.clearance, c.clearance_tolerance_m, c.clearance_range_m,
                       s.is_drone_geom);
  const std::vector<Eigen::Vector3d>& goals_W = s.navigator->goals();

  // Takeoff: the drone came up through the column below its start.
  s.navigator->MarkTakeoffArea(c.start_p_W, c.navigator.dwa.r_drone_m, c.ground_z_m,
                               c.start_p_W.z());

  const mjModel& m = s.vehicle->model();
  std::optional<PointCloud> pending_cloud;  // the latest frame, for the next navigator cycle
  Eigen::Vector3d last_subgoal = Eigen::Vector3d::Zero();
  NavigatorState last_state = NavigatorState::kWaitingForMap;
  double t_good = 0.0;  // simulated time after the last step that did not diverge
  const long total_steps = std::lround(c.time_limit_s / s.vehicle->timestep_s());
  auto finish = [&](Outcome o, std::string reason) {
    r.outcome = o;
    r.reason = std::move(reason);
  };
  std::optional<PointCloud> observed_cloud;  // the latest frame with its true pose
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

  LoopTimes loop_times;
  // Hover scans go into the map outside a navigator cycle: timed as the next row's map insertion,
  // not as the stage that happens to run them.
  double hover_insert_s = 0.0;
  Lap lap;
  // An exception inside the loop (a sensor or planner error) ends the run as "error" and keeps
  // the trajectory so far.
  try {
    for (long step = 0;; ++step) {
      const double t = s.vehicle->time_s();
      lap.Reset();
      const bool navigating = t >= c.initial_hover_s - 1e-9;

      // Sensors: the LiDAR frame (with its faults) for the next navigator cycle; before
      // navigating, with true poses, straight into the map (the hover scans).
      if (s.schedule->LidarAt(step)) {
        s.scene->Update(s.vehicle->data());
        std::optional<sensors::LidarFrame> frame;
        if (lidar_feed.NeedsScan(t)) {
          frame =
              s.lidar->Scan(*s.scene, sensors::SiteMotion(m, s.vehicle->data(), c.lidar_site), t);
        }
        std::optional<PointCloud> cloud = lidar_feed.Deliver(frame ? &*frame : nullptr, t);
        if (cloud) {
          if (observer) {
            observed_cloud = *cloud;
            if (frame) events.OnFrame(*frame);
          }
          if (navigating || s.estimator->drifts()) {  // drift: inserted at the cycle, corrected
            pending_cloud = std::move(cloud);
          } else {
            lap.To(&loop_times.lidar_s);
            s.navigator->Observe(*cloud);
            lap.To(&hover_insert_s);
          }
        }
        lap.To(&loop_times.lidar_s);
      }

      if (s.schedule->NavigatorAt(step)) {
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
        row.clearance_m = metrics.TakeCycleClearance();
        std::optional<sensors::SensorMotion> rf;
        std::optional<double> range;
        if (navigating) {
          rf = sensors::SiteMotion(m, s.vehicle->data(), c.rangefinder_site);
          range = range_feed.Deliver(s.rangefinder->Measure(*s.scene, rf->X_WS, t), t);
        }

        // The estimate, and every sensor pose the navigator sees corrected to agree with it.
        const PoseEstimate estimate =
            s.estimator->Estimate(t, X_WB, range, rf ? &rf->X_WS : nullptr, navigating);
        if (pending_cloud) pending_cloud->X_WS = estimate.Correct(pending_cloud->X_WS);
        if (!navigating && pending_cloud) {  // a hover scan, drifting
          lap.To(&loop_times.record_s);
          s.navigator->Observe(*pending_cloud);
          lap.To(&hover_insert_s);
          pending_cloud.reset();
        }
        row.X_WB_estimate = estimate.X_WB;

        // The navigator's cycle, and its command on its way to the drone.
        link.DeliverDue(step);
        if (navigating && link.PlannerBusy(step)) {  // fault: this cycle is skipped
          pending_cloud.reset();                     // the busy planner drops the frame
          row.subgoal_W = last_subgoal;
          row.state = last_state;
        } else if (navigating) {
          const Eigen::Vector3d p_WR = estimate.corrects()
                                           ? Eigen::Vector3d(estimate.C_W * rf->X_WS.translation())
                                           : Eigen::Vector3d(rf->X_WS.translation());
          RangeReading reading{p_WR, range.value_or(0.0)};
          const NavigatorOutput out = s.navigator->Update(t, estimate.X_WB, measured,
                                                          pending_cloud ? &*pending_cloud : nullptr,
                                                          range ? &reading : nullptr);
          pending_cloud.reset();
          lap.Reset();  // the navigator times its own stages
          if (!std::isfinite(out.command.vx_mps) || !std::isfinite(out.command.vz_mps) ||
              !std::isfinite(out.command.wz_radps)) {
            throw std::logic_error("the navigator returned a non-finite command");
          }
          link.Send(out.command, t, step);
          last_subgoal = out.subgoal_W;
          last_state = out.state;
          row.subgoal_W = out.subgoal_W;
          row.state = out.state;
          row.times = out.times;
          metrics.OnOutput(out, s.navigator->path(), t);
          events.OnOutput(out, progress.OnGoalIndex(out.goal_index), goals_W.size());
        }
        metrics.OnCycle(x, navigating);
        row.command = link.flown();
        if (!navigating) {
          row.times.map_insert_s = hover_insert_s;
          hover_insert_s = 0.0;
        }
        lap.To(&loop_times.record_s);
        row.loop = loop_times;
        loop_times = LoopTimes{};
        r.trajectory.push_back(row);

        if (s.navigator->MissionComplete()) {
          r.time_to_goal_s = t - c.initial_hover_s;
          finish(Outcome::kSuccess, "every goal reached");
          break;
        }
        if (navigating) {
          const std::size_t gi = progress.CurrentGoal(goals_W.size());
          if (progress.Stuck(t, (x.p_W - goals_W[gi]).norm())) {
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

      if (observer &&
          (events.pending() != 0 || s.vehicle->time_s() >= observer->NextTime_s() - 1e-9)) {
        observe(events.Take());
      }
      lap.To(&loop_times.record_s);
      if (!movers.empty()) {
        const vehicle::RigidBodyState x = s.vehicle->State();
        const std::vector<Eigen::Vector3d>& p_W =
            movers.Advance(s.vehicle->time_s(), x.p_W, std::hypot(x.v_W.x(), x.v_W.y()),
                           goals_W[progress.CurrentGoal(goals_W.size())]);
        for (std::size_t k = 0; k < p_W.size(); ++k) {
          s.vehicle->SetMocapPosition(s.mover_mocap_ids[k], p_W[k]);
        }
      }
      lap.To(&loop_times.movers_s);
      if (!physics.Step(link.flown())) {
        finish(Outcome::kDiverged, s.vehicle->divergence_reason());
        break;
      }
      t_good = s.vehicle->time_s();
      lap.To(&loop_times.physics_s);
      const PhysicsStage::Contact contact = physics.Measure();
      metrics.OnStep(contact.clearance_m, m.opt.timestep);
      lap.To(&loop_times.clearance_s);
      if (contact.touching) {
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
  r.movers = movers.records();
  if (observer) {
    if (r.outcome == Outcome::kSuccess) events.Add(kEventGoalReached);
    if (r.outcome == Outcome::kCollision) events.Add(kEventCollision);
    try {
      observe(events.Take() | kEventEnd);
    } catch (const std::exception& e) {
      if (r.outcome != Outcome::kError) {
        finish(Outcome::kError, std::string("internal error in the run's observer: ") + e.what());
      }
    }
  }
  // MuJoCo resets mjData (time included) on the instabilities that end a diverged run.
  r.sim_time_s = r.outcome == Outcome::kDiverged ? t_good : s.vehicle->time_s();
  metrics.Finish();
  r.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return r;
}

}  // namespace dwa3d::sim::run
