// `dwa3d-sim fly`: flies piecewise-constant velocity commands from hover at 1 m and writes the
// true state at 100 Hz. Exit 0 flown, 1 diverged (the state up to divergence is still written),
// 2 bad input (nothing written).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "dwa3d/sim/atomic_file.h"
#include "dwa3d/sim/mujoco_handle.h"
#include "dwa3d/sim/vehicle/command_file.h"
#include "dwa3d/sim/vehicle/vehicle_sim.h"

namespace dwa3d::sim::apps {
namespace {

namespace fs = std::filesystem;
using vehicle::InputError;

constexpr double kSamplePeriod_s = 0.01;  // 100 Hz output

struct FlyOptions {
  std::string commands;
  std::string out;
  std::string model;                 // --model, else DefaultVehicleModel()
  std::vector<double> wind;          // x,y,z m/s world
  std::vector<std::string> gusts;    // start,rise,hold,vx,vy,vz
  std::vector<double> random_gusts;  // min,max m/s
  std::uint64_t seed = 1;
};

std::vector<double> ParseNumbers(const std::string& text, size_t count, const std::string& what) {
  std::vector<double> values;
  size_t begin = 0;
  while (begin <= text.size()) {
    const size_t comma = std::min(text.find(',', begin), text.size());
    const std::string field = text.substr(begin, comma - begin);
    size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(field, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (field.empty() || used != field.size() || !std::isfinite(v)) {
      throw InputError(what + ": '" + field + "' is not a finite number");
    }
    values.push_back(v);
    begin = comma + 1;
  }
  if (values.size() != count) {
    throw InputError(what + ": expected " + std::to_string(count) + " comma-separated numbers");
  }
  return values;
}

vehicle::WindConfig MakeWind(const FlyOptions& o) {
  vehicle::WindConfig wind;
  if (!o.wind.empty()) {
    if (o.wind.size() != 3) throw InputError("--wind: expected X,Y,Z in m/s");
    wind.constant_W_mps = Eigen::Vector3d(o.wind[0], o.wind[1], o.wind[2]);
  }
  for (const std::string& g : o.gusts) {
    const std::vector<double> v = ParseNumbers(g, 6, "--gust START,RISE,HOLD,VX,VY,VZ");
    vehicle::DiscreteGust gust;
    gust.start_s = v[0];
    gust.rise_s = v[1];
    gust.hold_s = v[2];
    gust.amplitude_W_mps = Eigen::Vector3d(v[3], v[4], v[5]);
    wind.gusts.push_back(gust);
  }
  if (!o.random_gusts.empty()) {
    if (o.random_gusts.size() != 2) throw InputError("--random-gusts: expected MIN,MAX in m/s");
    wind.random.enabled = true;
    wind.random.speed_min_mps = o.random_gusts[0];
    wind.random.speed_max_mps = o.random_gusts[1];
    wind.random.seed = o.seed;
  }
  const ValidationReport report = wind.Validate();
  if (!report.ok()) throw InputError("wind options: " + report.errors.front().ToString());
  return wind;
}

void WriteRow(std::ostream& out, const vehicle::VehicleSim& sim) {
  const vehicle::RigidBodyState s = sim.State();
  const Eigen::Matrix3d r = s.q_WB.toRotationMatrix();
  const double yaw = std::atan2(r(1, 0), r(0, 0));  // ZYX Euler angles
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  const double roll = std::atan2(r(2, 1), r(2, 2));
  // Horizontal velocity in the heading frame; yaw rate = world z component of the body rate.
  const double vx = std::cos(yaw) * s.v_W.x() + std::sin(yaw) * s.v_W.y();
  const double vy = -std::sin(yaw) * s.v_W.x() + std::cos(yaw) * s.v_W.y();
  const double wz = (r * s.w_B).z();
  char buf[512];
  const vehicle::RotorVector t = sim.Thrusts_N();
  std::snprintf(buf, sizeof(buf),
                "%.3f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.4f,%.4f,%.4f,%.4f,%.4f,"
                "%.4f\n",
                std::round(sim.time_s() / kSamplePeriod_s) * kSamplePeriod_s, s.p_W.x(), s.p_W.y(),
                s.p_W.z(), roll, pitch, yaw, vx, vy, s.v_W.z(), wz, t[0], t[1], t[2], t[3], t[4],
                t[5]);
  out << buf;
}

int Fly(const FlyOptions& o) {
  vehicle::CommandSchedule schedule;
  vehicle::VehicleSimConfig config;
  ModelPtr model;
  try {
    schedule = vehicle::LoadCommandCsv(o.commands);
    config.wind = MakeWind(o);
    model = LoadModelFile(o.model);
  } catch (const std::exception& e) {  // InputError, MujocoError
    std::cerr << "dwa3d-sim fly: " << OneLine(e.what()) << "\n";
    return 2;
  }
  std::unique_ptr<vehicle::VehicleSim> sim;
  try {
    sim = std::make_unique<vehicle::VehicleSim>(std::move(model), config);
  } catch (const std::exception& e) {
    std::cerr << "dwa3d-sim fly: " << o.model << ": " << OneLine(e.what()) << "\n";
    return 2;
  }
  const double dt = sim->timestep_s();
  const long per_sample = std::lround(kSamplePeriod_s / dt);
  if (per_sample < 1 || std::abs(per_sample * dt - kSamplePeriod_s) > 1e-9) {
    std::cerr << "dwa3d-sim fly: " << o.model << ": timestep must divide 10 ms\n";
    return 2;
  }

  const fs::path out_path(o.out);
  std::error_code ec;
  if (!fs::is_directory(out_path.has_parent_path() ? out_path.parent_path() : fs::path("."), ec)) {
    std::cerr << "dwa3d-sim fly: " << o.out << ": the directory does not exist\n";
    return 2;  // before flying, not after
  }
  std::ostringstream out;
  out << "t,x,y,z,roll,pitch,yaw,vx,vy,vz,wz,thrust_1,thrust_2,thrust_3,thrust_4,thrust_5,"
         "thrust_6\n";
  sim->ResetToHover(Eigen::Vector3d(0.0, 0.0, 1.0), 0.0);
  WriteRow(out, *sim);
  const long steps = std::lround(schedule.end_s / dt);
  for (long k = 1; k <= steps; ++k) {
    if (!sim->Step(schedule.At((k - 1) * dt))) break;
    if (k % per_sample == 0) WriteRow(out, *sim);
  }
  try {
    WriteFileAtomically(o.out, out.str());
  } catch (const std::runtime_error& e) {
    std::cerr << "dwa3d-sim fly: " << e.what() << "\n";
    return 2;
  }
  if (sim->diverged()) {
    std::cerr << "dwa3d-sim fly: " << sim->divergence_reason() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

void AddFlyCommand(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<FlyOptions>();
  CLI::App* fly = app.add_subcommand(
      "fly", "Fly piecewise-constant (vx, vz, wz) commands from hover at 1 m; state CSV at 100 Hz");
  fly->add_option("--commands", options->commands, "CSV with header t,vx,vz,wz")->required();
  fly->add_option("--out", options->out, "state CSV to write")->required();
  fly->add_option("--model", options->model,
                  "MJCF model (default: hexarotor_f550.xml from share/dwa3d/models)");
  fly->add_option("--wind", options->wind, "constant wind X,Y,Z (m/s, world)")
      ->delimiter(',')
      ->expected(3);
  fly->add_option("--gust", options->gusts,
                  "1-cos gust START,RISE,HOLD,VX,VY,VZ (s, s, s, m/s world); repeatable")
      ->take_all();
  fly->add_option("--random-gusts", options->random_gusts,
                  "random 1-cos gusts with speeds MIN,MAX (m/s), seeded by --seed")
      ->delimiter(',')
      ->expected(2);
  fly->add_option("--seed", options->seed, "seed of the random gusts")
      ->check(SeedText())
      ->capture_default_str();
  fly->callback([fly, options, &exit_code] {
    try {
      if (fly->count("--model") == 0) options->model = DefaultVehicleModel();
      exit_code = Fly(*options);
    } catch (const std::exception& e) {
      std::cerr << "dwa3d-sim fly: " << e.what() << "\n";
      exit_code = 2;
    }
  });
}

}  // namespace dwa3d::sim::apps
