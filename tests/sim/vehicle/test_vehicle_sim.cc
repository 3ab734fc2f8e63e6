// Closed-loop flight of the hexarotor in simulated time: hover hold, step responses to the
// planner's three commands, tilt limit, gust rejection, thrust limits, yaw from rotor drag, and
// divergence handling. Every physics step is checked; figures are printed for the closing note.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>

#include "dwa3d/sim/vehicle/vehicle_sim.h"

namespace dwa3d::sim::vehicle {
namespace {

using ::testing::HasSubstr;

const char* const kModel = DWA3D_SOURCE_DIR "/models/hexarotor_f550.xml";
constexpr double kDeg = std::numbers::pi / 180.0;

struct Sample {
  double t_s;
  RigidBodyState s;
  double vx_H, vy_H, wz, tilt_rad;
};

double TiltOf(const Eigen::Quaterniond& q) {
  return std::acos(std::clamp(q.toRotationMatrix()(2, 2), -1.0, 1.0));
}

class VehicleFlight : public ::testing::Test {
 protected:
  void Make(const VehicleSimConfig& config = {}) {
    sim_ = std::make_unique<VehicleSim>(LoadModelFile(kModel), config);
    sim_->ResetToHover(Eigen::Vector3d(0.0, 0.0, 1.0), 0.0);
  }
  // Flies `command` for duration_s, recording every physics step and checking the invariants.
  void Fly(const VelocityCommand& command, double duration_s) {
    const MotorParams& m = sim_->config().motor;
    const long n = std::lround(duration_s / sim_->timestep_s());
    for (long k = 0; k < n; ++k) {
      ASSERT_TRUE(sim_->Step(command)) << sim_->divergence_reason();
      const RotorVector t = sim_->Thrusts_N();
      ASSERT_TRUE((t.array() >= m.thrust_min_N).all() && (t.array() <= m.thrust_max_N).all())
          << "t=" << sim_->time_s() << " thrusts " << t.transpose();
      Sample s;
      s.t_s = sim_->time_s();
      s.s = sim_->State();
      const double yaw = YawOf(s.s.q_WB);
      s.vx_H = std::cos(yaw) * s.s.v_W.x() + std::sin(yaw) * s.s.v_W.y();
      s.vy_H = -std::sin(yaw) * s.s.v_W.x() + std::cos(yaw) * s.s.v_W.y();
      s.wz = (s.s.q_WB * s.s.w_B).z();
      s.tilt_rad = TiltOf(s.s.q_WB);
      trace_.push_back(s);
    }
  }
  void TearDown() override { EXPECT_TRUE(TakeMujocoWarnings().empty()); }

  struct Step {
    double rise90_s = INFINITY, overshoot = 0.0, steady_error = 0.0;
  };
  // Step metrics of `value` from t0_s towards `target`; steady state = mean over [4, 5] s after.
  template <typename F>
  Step Measure(double t0_s, double target, F value) const {
    Step r;
    double peak = 0.0, sum = 0.0;
    int count = 0;
    for (const Sample& s : trace_) {
      if (s.t_s < t0_s) continue;
      const double v = value(s);
      if (v >= 0.9 * target && !std::isfinite(r.rise90_s)) r.rise90_s = s.t_s - t0_s;
      peak = std::max(peak, v);
      if (s.t_s - t0_s >= 4.0 && s.t_s - t0_s <= 5.0) {
        sum += v;
        ++count;
      }
    }
    r.overshoot = peak / target - 1.0;
    r.steady_error = std::abs(sum / count - target) / target;
    return r;
  }

  std::unique_ptr<VehicleSim> sim_;
  std::vector<Sample> trace_;
};

TEST_F(VehicleFlight, HoverHoldsAltitudeAndPosition) {
  Make();
  Fly(VelocityCommand{}, 10.0);
  double dz = 0.0, dxy = 0.0;
  for (const Sample& s : trace_) {
    dz = std::max(dz, std::abs(s.s.p_W.z() - 1.0));
    dxy = std::max(dxy, s.s.p_W.head<2>().norm());
  }
  std::printf("[figure] hover 10 s: max |dz| = %.2e m, max |dxy| = %.2e m\n", dz, dxy);
  EXPECT_LT(dz, 0.02);
  EXPECT_LT(dxy, 0.05);
  // Level hover: every rotor near weight / 6 (~45 % of the maximum).
  EXPECT_NEAR(sim_->Thrusts_N().mean(), 3.65 * 9.81 / 6.0, 0.01);
}

TEST_F(VehicleFlight, ForwardVelocityStep) {
  Make();
  Fly(VelocityCommand{}, 1.0);
  Fly(VelocityCommand{0.3, 0.0, 0.0}, 6.0);
  const Step r = Measure(1.0, 0.3, [](const Sample& s) { return s.vx_H; });
  double drift = 0.0, dz = 0.0;
  for (const Sample& s : trace_) {
    drift = std::max(drift, std::abs(s.vy_H));
    dz = std::max(dz, std::abs(s.s.p_W.z() - 1.0));
  }
  std::printf(
      "[figure] vx 0.3 m/s step: rise90 %.3f s, overshoot %.2f %%, steady error %.2f %%, "
      "lateral drift %.2e m/s, altitude change %.2e m\n",
      r.rise90_s, 100 * r.overshoot, 100 * r.steady_error, drift, dz);
  EXPECT_LT(r.rise90_s, 1.5);
  EXPECT_LT(r.overshoot, 0.10);
  EXPECT_LT(r.steady_error, 0.05);
  EXPECT_LT(drift, 0.05);
}

TEST_F(VehicleFlight, VerticalVelocityStep) {
  Make();
  Fly(VelocityCommand{}, 1.0);
  Fly(VelocityCommand{0.0, 0.3, 0.0}, 6.0);
  const Step r = Measure(1.0, 0.3, [](const Sample& s) { return s.s.v_W.z(); });
  double drift = 0.0;
  for (const Sample& s : trace_) drift = std::max(drift, s.s.v_W.head<2>().norm());
  std::printf(
      "[figure] vz 0.3 m/s step: rise90 %.3f s, overshoot %.2f %%, steady error %.2f %%, "
      "lateral drift %.2e m/s\n",
      r.rise90_s, 100 * r.overshoot, 100 * r.steady_error, drift);
  EXPECT_LT(r.rise90_s, 1.5);
  EXPECT_LT(r.overshoot, 0.10);
  EXPECT_LT(r.steady_error, 0.05);
  EXPECT_LT(drift, 0.05);
}

TEST_F(VehicleFlight, YawRateStepTrackedAfterOneSecond) {
  Make();
  Fly(VelocityCommand{}, 1.0);
  const double wz = 45.0 * kDeg;
  Fly(VelocityCommand{0.0, 0.0, wz}, 4.0);
  double worst = 0.0, drift = 0.0;
  for (const Sample& s : trace_) {
    if (s.t_s >= 2.0) worst = std::max(worst, std::abs(s.wz - wz) / wz);
    drift = std::max(drift, s.s.v_W.norm());
  }
  const Step r = Measure(1.0, wz, [](const Sample& s) { return s.wz; });
  std::printf(
      "[figure] wz 45 deg/s step: rise90 %.3f s, overshoot %.2f %%, worst error after "
      "1 s %.2f %%, speed %.2e m/s\n",
      r.rise90_s, 100 * r.overshoot, 100 * worst, drift);
  EXPECT_LT(worst, 0.10);
  EXPECT_LT(drift, 0.05);
  // Yaw comes from rotor drag torque: a counter-clockwise yaw needs more thrust on the clockwise
  // rotors (even indices 2, 4, 6) than on the counter-clockwise ones.
  Make();
  Fly(VelocityCommand{0.0, 0.0, wz}, 0.05);
  const RotorVector t = sim_->Thrusts_N();
  EXPECT_GT(t[1] + t[3] + t[5], t[0] + t[2] + t[4] + 1.0);
}

// DWA-3D predicts that the velocity turns with the heading (no sideways motion): a coordinated
// turn at the narrow-gaps speed and the full yaw rate must keep the sideways velocity small.
TEST_F(VehicleFlight, VelocityTurnsWithTheHeadingInATurn) {
  Make();
  Fly(VelocityCommand{}, 1.0);
  Fly(VelocityCommand{0.75, 0.0, 0.0}, 4.0);
  Fly(VelocityCommand{0.75, 0.0, 45.0 * kDeg}, 4.0);
  double vy_peak = 0.0, vy_steady = 0.0, vx_min = 1.0;
  for (const Sample& s : trace_) {
    if (s.t_s < 5.0) continue;
    vy_peak = std::max(vy_peak, std::abs(s.vy_H));
    if (s.t_s >= 6.0) vy_steady = std::max(vy_steady, std::abs(s.vy_H));
    vx_min = std::min(vx_min, s.vx_H);
  }
  std::printf(
      "[figure] turn at 0.75 m/s and 45 deg/s: sideways peak %.3f m/s, after 1 s %.3f m/s, "
      "min forward %.3f m/s\n",
      vy_peak, vy_steady, vx_min);
  // Without the turn feedforward the heading-frame setpoint alone left 0.28 m/s sideways.
  EXPECT_LT(vy_peak, 0.08);
  EXPECT_LT(vy_steady, 0.08);
  EXPECT_GT(vx_min, 0.7);
}

TEST_F(VehicleFlight, NarrowGapsSpeedStepNeverTiltsPast25Degrees) {
  Make();
  Fly(VelocityCommand{}, 1.0);
  Fly(VelocityCommand{0.75, 0.0, 0.0}, 6.0);
  Fly(VelocityCommand{-0.75, 0.0, 0.0}, 6.0);  // and the reversal, twice the change
  double tilt = 0.0;
  for (const Sample& s : trace_) tilt = std::max(tilt, s.tilt_rad);
  const Step r = Measure(1.0, 0.75, [](const Sample& s) { return s.t_s < 7.0 ? s.vx_H : 0.75; });
  std::printf(
      "[figure] vx 0.75 m/s step: rise90 %.3f s, overshoot %.2f %%, max tilt %.2f deg "
      "(incl. reversal to -0.75)\n",
      r.rise90_s, 100 * r.overshoot, tilt / kDeg);
  EXPECT_LE(tilt, 25.0 * kDeg);
  EXPECT_LT(r.rise90_s, 1.5);
  EXPECT_LT(r.overshoot, 0.10);
}

TEST_F(VehicleFlight, AggressiveCommandsRespectTiltAndThrustLimits) {
  // Far beyond the planner's limits: saturates tilt, acceleration and yaw; Fly() checks the
  // thrust limits at every step.
  Make();
  Fly(VelocityCommand{5.0, 3.0, 2.0}, 3.0);
  Fly(VelocityCommand{-5.0, -3.0, -2.0}, 3.0);
  double tilt = 0.0;
  for (const Sample& s : trace_) tilt = std::max(tilt, s.tilt_rad);
  std::printf("[figure] aggressive +-5 m/s, +-3 m/s, +-2 rad/s: max tilt %.2f deg\n", tilt / kDeg);
  EXPECT_LE(tilt, 25.0 * kDeg);
}

TEST_F(VehicleFlight, TwoMetrePerSecondGustRejectedWithinThreeSeconds) {
  for (const Eigen::Vector3d& gust_W :
       {Eigen::Vector3d(0.0, 2.0, 0.0), Eigen::Vector3d(-2.0, 0.0, 0.0)}) {
    VehicleSimConfig config;
    DiscreteGust gust;  // 1-cos rise over 0.5 s to 2 m/s, then it stays
    gust.start_s = 4.0;
    gust.rise_s = 0.5;
    gust.hold_s = INFINITY;
    gust.amplitude_W_mps = gust_W;
    config.wind.gusts = {gust};
    Make(config);
    trace_.clear();
    const VelocityCommand cmd{0.3, 0.0, 0.0};
    Fly(cmd, 12.0);
    double peak = 0.0, last_out = 0.0;
    for (const Sample& s : trace_) {
      const double err = std::hypot(s.vx_H - cmd.vx_mps, s.vy_H, s.s.v_W.z());
      if (s.t_s < gust.start_s) continue;
      peak = std::max(peak, err);
      if (err > 0.05) last_out = s.t_s;
    }
    const double recovery = last_out - gust.start_s;
    std::printf(
        "[figure] 2 m/s gust (%g, %g, %g) at vx 0.3: peak velocity error %.3f m/s, back "
        "within 0.05 m/s %.2f s after onset\n",
        gust_W.x(), gust_W.y(), gust_W.z(), peak, recovery);
    EXPECT_GT(peak, 0.1);  // the gust did disturb the drone
    EXPECT_LT(recovery, 3.0);
  }
}

TEST_F(VehicleFlight, ConstantWindIsHeldAgainst) {
  VehicleSimConfig config;
  config.wind.constant_W_mps = Eigen::Vector3d(1.0, -1.0, 0.0);
  Make(config);
  Fly(VelocityCommand{}, 8.0);
  EXPECT_LT(sim_->State().v_W.norm(), 0.01);
  // Air moving along (+1, -1) pushes the drone that way; it leans the thrust the other way.
  const Eigen::Vector3d z_B = sim_->State().q_WB.toRotationMatrix().col(2);
  EXPECT_LT(z_B.x(), -0.01);
  EXPECT_GT(z_B.y(), 0.01);
}

TEST_F(VehicleFlight, WindBlowsOnlyInsideItsRegion) {
  VehicleSimConfig config;
  config.wind.constant_W_mps = Eigen::Vector3d(0.0, 2.0, 0.0);
  config.wind.region.enabled = true;
  config.wind.region.min_W = Eigen::Vector3d(2.0, -2.0, 0.0);  // ahead of the drone at x = 0
  config.wind.region.max_W = Eigen::Vector3d(4.0, 2.0, 3.0);
  Make(config);
  Fly(VelocityCommand{}, 3.0);  // hovering outside: calm
  EXPECT_EQ(sim_->Wind_W(), Eigen::Vector3d::Zero());
  EXPECT_LT(sim_->State().v_W.norm(), 1e-6);
  Fly(VelocityCommand{0.5, 0.0, 0.0}, 6.0);  // into the region at x = 2 after about 4.5 s
  EXPECT_GT(sim_->State().p_W.x(), 2.0);
  EXPECT_EQ(sim_->Wind_W(), Eigen::Vector3d(0.0, 2.0, 0.0));
  double vy_max = 0.0;
  for (const Sample& s : trace_) vy_max = std::max(vy_max, std::abs(s.vy_H));
  EXPECT_GT(vy_max, 0.05);  // the gust at the region's edge pushed it sideways
}

TEST_F(VehicleFlight, SeededGustsAreReproducible) {
  VehicleSimConfig config;
  config.wind.random.enabled = true;
  config.wind.random.seed = 11;
  Make(config);
  Fly(VelocityCommand{0.3, 0.0, 0.1}, 20.0);
  const RigidBodyState a = sim_->State();
  Make(config);
  Fly(VelocityCommand{0.3, 0.0, 0.1}, 20.0);
  const RigidBodyState b = sim_->State();
  EXPECT_EQ(a.p_W, b.p_W);
  EXPECT_EQ(a.v_W, b.v_W);
  config.wind.random.seed = 12;
  Make(config);
  Fly(VelocityCommand{0.3, 0.0, 0.1}, 20.0);
  EXPECT_NE(a.p_W, sim_->State().p_W);
}

TEST_F(VehicleFlight, NanCommandEndsTheRunAsDiverged) {
  Make();
  Fly(VelocityCommand{0.3, 0.0, 0.0}, 1.0);
  const RigidBodyState before = sim_->State();
  EXPECT_FALSE(sim_->Step(VelocityCommand{NAN, 0.0, 0.0}));
  EXPECT_TRUE(sim_->diverged());
  EXPECT_THAT(sim_->divergence_reason(), HasSubstr("diverged at t=1.000 s"));
  EXPECT_THAT(sim_->divergence_reason(), HasSubstr("non-finite command"));
  // It stays diverged: no further steps, no reset.
  EXPECT_FALSE(sim_->Step(VelocityCommand{}));
  EXPECT_EQ(sim_->State().p_W, before.p_W);
  EXPECT_NEAR(sim_->time_s(), 1.0, 1e-9);
}

// The real model with a stiff spring hung under it: explicit integration at 1 kHz explodes, MuJoCo
// flags bad accelerations and would silently reset. The run must end as diverged instead.
std::string DivergingModel() {
  std::ifstream in(kModel);
  std::stringstream text;
  text << in.rdbuf();
  std::string xml = text.str();
  const std::string anchor = "<freejoint name=\"hexarotor_root\"/>";
  const size_t at = xml.find(anchor);
  EXPECT_NE(at, std::string::npos);
  xml.insert(at + anchor.size(),
             "<body name=\"bad_spring\" pos=\"0 0 -0.2\"><joint name=\"bad\" type=\"slide\" "
             "axis=\"0 0 1\" stiffness=\"1e9\" springref=\"0.01\"/><geom type=\"sphere\" "
             "size=\"0.01\" mass=\"0.001\" "
             "contype=\"0\" conaffinity=\"0\"/></body>");
  return xml;
}

TEST_F(VehicleFlight, DivergingModelEndsAsDivergedNeverResets) {
  VehicleSim sim(LoadModelString(DivergingModel()), VehicleSimConfig{});
  sim.ResetToHover(Eigen::Vector3d(0.0, 0.0, 1.0), 0.0);
  int steps = 0;
  while (steps < 5000 && sim.Step(VelocityCommand{})) ++steps;
  ASSERT_TRUE(sim.diverged()) << "ran " << steps << " steps";
  EXPECT_LT(steps, 5000);
  EXPECT_THAT(sim.divergence_reason(), HasSubstr("diverged at t="));
  EXPECT_THAT(sim.divergence_reason(),
              ::testing::AnyOf(HasSubstr("mjWARN_BADQACC"), HasSubstr("non-finite")));
  std::printf("[figure] diverging model: %s\n", sim.divergence_reason().c_str());
  EXPECT_FALSE(sim.Step(VelocityCommand{}));
  TakeMujocoWarnings();
}

TEST(VehicleSimSetup, RejectsModelsWithoutTheVehicle) {
  EXPECT_THROW(VehicleSim(LoadModelString("<mujoco><worldbody/></mujoco>"), VehicleSimConfig{}),
               std::invalid_argument);
  VehicleSimConfig config;
  config.controller.rate_hz = 300.0;  // 3.33 physics steps per control period
  EXPECT_THROW(VehicleSim(LoadModelFile(kModel), config), std::invalid_argument);
  config = VehicleSimConfig{};
  config.rotor_spin[0] = 0;
  EXPECT_THROW(VehicleSim(LoadModelFile(kModel), config), std::invalid_argument);
}

}  // namespace
}  // namespace dwa3d::sim::vehicle
