#include "dwa3d/sim/run/recorder.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "dwa3d/sim/atomic_file.h"

namespace dwa3d::sim::run {
namespace {

struct Stats {
  double mean = 0, median = 0, p95 = 0, max = 0;
};

Stats Summarise(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  auto at = [&v](double q) {
    return v[std::min(v.size() - 1,
                      static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5))];
  };
  s.median = at(0.5);
  s.p95 = at(0.95);
  s.max = v.back();
  return s;
}

nlohmann::json ToJson(const Stats& s, std::size_t cycles) {
  return {
      {"mean", s.mean}, {"median", s.median}, {"p95", s.p95}, {"max", s.max}, {"cycles", cycles}};
}

}  // namespace

std::string TrajectoryCsvHeader() {
  return "t,x,y,z,roll,pitch,yaw,est_x,est_y,est_z,est_yaw,cmd_vx,cmd_vz,cmd_wz,vx,vy,vz,wz,"
         "subgoal_x,subgoal_y,subgoal_z,clearance,state";
}

std::string TimingCsv(const RunResult& r) {
  std::string out =
      "t,state,map_insert_s,global_plan_s,dwa_s,lidar_s,physics_s,clearance_s,movers_s,record_s\n";
  char line[320];
  for (const TrajectorySample& s : r.trajectory) {
    std::snprintf(line, sizeof line, "%.3f,%s,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n", s.t_s,
                  ToString(s.state), s.times.map_insert_s, s.times.global_plan_s, s.times.dwa_s,
                  s.loop.lidar_s, s.loop.physics_s, s.loop.clearance_s, s.loop.movers_s,
                  s.loop.record_s);
    out += line;
  }
  return out;
}

std::string TrajectoryCsv(const RunResult& r) {
  std::string out = TrajectoryCsvHeader() + "\n";
  char line[1024];
  for (const TrajectorySample& s : r.trajectory) {
    // ZYX Euler angles (roll, pitch, yaw) of the true attitude.
    const Eigen::Matrix3d R = s.truth.q_WB.toRotationMatrix();
    const double roll = std::atan2(R(2, 1), R(2, 2));
    const double pitch = -std::asin(std::clamp(R(2, 0), -1.0, 1.0));
    const double yaw = std::atan2(R(1, 0), R(0, 0));
    std::snprintf(line, sizeof line,
                  "%.3f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.4f,%.4f,%.4f,%.5f,%.5f,"
                  "%.5f,%.5f,%.4f,%.4f,%.4f,%.4f,%s\n",
                  s.t_s, s.truth.p_W.x(), s.truth.p_W.y(), s.truth.p_W.z(), roll, pitch, yaw,
                  s.X_WB_estimate.translation().x(), s.X_WB_estimate.translation().y(),
                  s.X_WB_estimate.translation().z(), YawOf(s.X_WB_estimate), s.command.vx_mps,
                  s.command.vz_mps, s.command.wz_radps, s.executed.vx_mps, s.vy_mps,
                  s.executed.vz_mps, s.executed.wz_radps, s.subgoal_W.x(), s.subgoal_W.y(),
                  s.subgoal_W.z(), s.clearance_m, ToString(s.state));
    out += line;
  }
  return out;
}

nlohmann::json SummaryJson(const RunResult& r) {
  // Each stage over the cycles it ran in (a time of exactly 0 means it did not run: no new
  // frame, no plan, no DWA-3D cycle), so a plan made once is not averaged with zeros.
  std::vector<double> insert, global, dwa;
  for (const TrajectorySample& s : r.trajectory) {
    if (s.state == NavigatorState::kWaitingForMap) continue;
    if (s.times.map_insert_s > 0) insert.push_back(s.times.map_insert_s);
    if (s.times.global_plan_s > 0) global.push_back(s.times.global_plan_s);
    if (s.times.dwa_s > 0) dwa.push_back(s.times.dwa_s);
  }
  nlohmann::json j;
  j["outcome"] = ToString(r.outcome);
  // Diverged and error runs stopped early: their files hold the trajectory up to that point.
  j["complete"] = r.outcome != Outcome::kDiverged && r.outcome != Outcome::kError;
  j["reason"] = r.reason;
  j["sim_time_s"] = r.sim_time_s;
  j["time_to_goal_s"] = r.time_to_goal_s >= 0 ? nlohmann::json(r.time_to_goal_s) : nlohmann::json();
  j["path_length_m"] = r.path_length_m;
  j["mean_speed_xy_mps"] = r.mean_speed_xy_mps;
  j["max_speed_xy_mps"] = r.max_speed_xy_mps;
  j["min_clearance_m"] = r.min_clearance_m;
  nlohmann::json below = nlohmann::json::object();
  for (std::size_t k = 0; k < r.time_below_clearance_s.size(); ++k) {
    char key[32];
    std::snprintf(key, sizeof key, "%.2f", kClearanceThresholds_m[k]);
    below[key] = r.time_below_clearance_s[k];
  }
  j["time_below_clearance_s"] = below;
  j["moving_obstacles"] = nlohmann::json::array();
  for (const RunResult::MoverRecord& m : r.movers) {
    j["moving_obstacles"].push_back(
        {{"name", m.body},
         {"start_t_s", m.start_t_s >= 0 ? nlohmann::json(m.start_t_s) : nlohmann::json()},
         {"stopped", m.stopped},
         {"final_W", {m.final_W.x(), m.final_W.y(), m.final_W.z()}},
         {"min_distance_xy_m", m.min_distance_xy_m}});
  }
  j["contacts"] = r.contacts;
  j["emergency_brakes"] = r.emergency_brakes;
  j["replans"] = r.replans;
  // Global plans whose search the wall clock ended (not reproducible; 0 with an iteration budget
  // and the time limit as a safety net).
  j["plans_ended_by_time_limit"] =
      std::count_if(r.paths.begin(), r.paths.end(),
                    [](const PlannedPath& p) { return p.ended_by == Termination::kTimeLimit; });
  j["cycle_time_s"] = {{"map_insertion", ToJson(Summarise(insert), insert.size())},
                       {"global_plan", ToJson(Summarise(global), global.size())},
                       {"dwa3d", ToJson(Summarise(dwa), dwa.size())}};
  // The simulator's stages per navigator cycle (every cycle after the first: the rows before it
  // cover no physics steps).
  std::vector<double> lidar, physics, clearance, movers, record;
  for (std::size_t i = 1; i < r.trajectory.size(); ++i) {
    const LoopTimes& l = r.trajectory[i].loop;
    lidar.push_back(l.lidar_s);
    physics.push_back(l.physics_s);
    clearance.push_back(l.clearance_s);
    movers.push_back(l.movers_s);
    record.push_back(l.record_s);
  }
  j["loop_time_s"] = {{"lidar", ToJson(Summarise(lidar), lidar.size())},
                      {"physics", ToJson(Summarise(physics), physics.size())},
                      {"clearance", ToJson(Summarise(clearance), clearance.size())},
                      {"movers", ToJson(Summarise(movers), movers.size())},
                      {"recording", ToJson(Summarise(record), record.size())}};
  j["real_time_factor"] = r.real_time_factor();
  return j;
}

nlohmann::json PathsJson(const RunResult& r) {
  nlohmann::json all = nlohmann::json::array();
  for (const PlannedPath& p : r.paths) {
    nlohmann::json pts = nlohmann::json::array();
    for (const auto& w : p.waypoints_W) pts.push_back({w.x(), w.y(), w.z()});
    all.push_back({{"t", p.t_s},
                   {"waypoints", std::move(pts)},
                   {"iterations", p.iterations},
                   {"ended_by", ToString(p.ended_by)}});
  }
  return all;
}

void InvalidateRun(const std::filesystem::path& out_dir) {
  std::error_code ec;
  std::filesystem::remove(out_dir / "summary.json", ec);
  if (ec) throw std::runtime_error((out_dir / "summary.json").string() + ": cannot remove it");
}

void WriteRun(const std::filesystem::path& out_dir, const RunResult& r,
              const std::vector<std::pair<std::string, std::string>>& extra,
              const nlohmann::json& summary_extra) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw std::runtime_error(out_dir.string() + ": cannot create the folder");
  InvalidateRun(out_dir);  // a stale summary must not survive
  for (const auto& [name, text] : extra) WriteFileAtomically(out_dir / name, text);
  WriteFileAtomically(out_dir / "trajectory.csv", TrajectoryCsv(r));
  WriteFileAtomically(out_dir / "timing.csv", TimingCsv(r));
  WriteFileAtomically(out_dir / "paths.json", PathsJson(r).dump(1) + "\n");
  nlohmann::json summary = SummaryJson(r);
  if (summary_extra.is_object()) summary.update(summary_extra);
  WriteFileAtomically(out_dir / "summary.json", summary.dump(2) + "\n");
}

}  // namespace dwa3d::sim::run
