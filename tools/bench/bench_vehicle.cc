// Vehicle simulation speed: physics + controller steps per second at 1 kHz physics (the
// controller and mixer run every 4th step, at 250 Hz), and the pieces alone for comparison.
// Run: build/bin/bench_vehicle (items_per_second = simulated physics steps per wall second).
#include <benchmark/benchmark.h>

#include "dwa3d/sim/mujoco_handle.h"
#include "dwa3d/sim/vehicle/vehicle_sim.h"
#include "dwa3d/sim/world/world_builder.h"

namespace {

using namespace dwa3d::sim;
using namespace dwa3d::sim::vehicle;

const char* const kModel = DWA3D_SOURCE_DIR "/models/hexarotor_f550.xml";

// The full vehicle step: mj_step1, controller (every 4th), motors, wind, forces, mj_step2, checks.
void BM_VehicleStep(benchmark::State& state) {
  VehicleSimConfig config;
  config.wind.random.enabled = true;  // gusts on: the costliest configuration
  VehicleSim sim(LoadModelFile(kModel), config);
  const VelocityCommand cmd{0.3, 0.1, 0.2};
  for (auto _ : state) {
    if (!sim.Step(cmd)) state.SkipWithError(sim.divergence_reason().c_str());
    if (sim.time_s() > 30.0) {  // stay in the flight envelope, away from the ground
      state.PauseTiming();
      sim.ResetToHover(Eigen::Vector3d(0.0, 0.0, 1.0), 0.0);
      state.ResumeTiming();
    }
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_VehicleStep);

// MuJoCo alone (mj_step with no forces) on the same model.
void BM_PhysicsOnly(benchmark::State& state) {
  ModelPtr model = LoadModelFile(kModel);
  DataPtr data = MakeData(*model);
  for (auto _ : state) {
    if (data->time > 0.3) mj_resetData(model.get(), data.get());  // before it hits the ground
    mj_step(model.get(), data.get());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PhysicsOnly);

// Flight controller + mixer alone (one 250 Hz control update).
void BM_ControllerAndMixer(benchmark::State& state) {
  FlightController controller(FlightControllerConfig{}, AirframeInfo{});
  const Mixer mixer(F550Geometry(), MotorParams{});
  RigidBodyState s;
  s.p_W = Eigen::Vector3d(0, 0, 1);
  s.v_W = Eigen::Vector3d(0.1, 0.0, 0.0);
  controller.Reset(s);
  for (auto _ : state) {
    const ControlOutput out = controller.Update(s, VelocityCommand{0.3, 0.1, 0.2});
    benchmark::DoNotOptimize(mixer.Allocate(out.wrench));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ControllerAndMixer);

// The vehicle in the wall arena (scenarios/wall_lateral.yaml's world), hovering 1 m clear of
// everything: 100 physics steps (one navigator cycle) with MuJoCo's collision detection on
// (arg 1, as before) and skipped (arg 0, what the loop does while the clearance exceeds the geoms'
// margin by 5 cm: no contact can appear, the steps are the same).
void BM_CycleInTheWallArena(benchmark::State& state) {
  const auto scenario = world::LoadScenario(DWA3D_SOURCE_DIR "/scenarios/wall_lateral.yaml");
  VehicleSim sim(LoadModelString(world::BuildWorldMjcf(scenario, kModel)), VehicleSimConfig{});
  sim.ResetToHover(Eigen::Vector3d(-2.0, 0.0, 1.0), 0.0);
  sim.SetCollisionDetection(state.range(0) != 0);
  for (auto _ : state) {
    for (int i = 0; i < 100; ++i) {
      if (!sim.Step({0.0, 0.0, 0.0})) state.SkipWithError(sim.divergence_reason().c_str());
    }
    if (sim.time_s() > 20.0) {
      state.PauseTiming();
      sim.ResetToHover(Eigen::Vector3d(-2.0, 0.0, 1.0), 0.0);
      state.ResumeTiming();
    }
  }
  state.SetLabel(state.range(0) ? "collision detection on" : "collision detection skipped");
  state.SetItemsProcessed(100 * state.iterations());
}
BENCHMARK(BM_CycleInTheWallArena)
    ->Arg(1)
    ->Arg(0)
    ->ArgName("collisions")
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
