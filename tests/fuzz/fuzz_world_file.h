// The harnesses for files that MuJoCo reads inside our world (meshes, the MJCF include), as
// `dwa3d-sim run` reads them: each input becomes a file of the scratch folder that a fixed
// scenario names; then ParseScenario (its checks of the file), BuildWorldMjcf with the real
// vehicle model (its buffers made small), LoadModelFile, and the Embree scene (our reading of
// MuJoCo's meshes and geoms).
// Bad input: world::ScenarioError, MujocoError (MuJoCo's refusal), sensors::SceneError.
#pragma once

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "dwa3d/sim/mujoco_handle.h"
#include "dwa3d/sim/sensors/embree_scene.h"
#include "dwa3d/sim/world/world_builder.h"
#include "fuzz_support.h"

namespace dwa3d::fuzz {

// The world with small contact and constraint buffers: MuJoCo allocates and zeroes them (about
// 10 MB, njmax^2 doubles among them) for every model it compiles, which took 70 % of each
// input's time; the files under test are read the same way whatever the buffers' size.
inline std::string SmallBuffers(std::string mjcf) {
  const std::size_t at = mjcf.find("  <size ");
  if (at == std::string::npos) Finding("fuzz", "the world has no <size> element");
  const std::size_t end = mjcf.find("/>", at);
  mjcf.replace(at, end + 2 - at, "  <size nconmax=\"100\" njmax=\"50\"/>");
  return mjcf;
}

// `scenario_yaml` names `file_name` (relative to the scratch folder).
inline int FuzzWorldFile(const char* harness, const char* file_name, const char* scenario_yaml,
                         const std::uint8_t* data, std::size_t size) {
  namespace world = dwa3d::sim::world;
  static const std::filesystem::path dir = [&] {
    const std::filesystem::path d = ScratchDir(harness);
    CopyFile(SourceDir() / "tests/fuzz/files/cube.stl", d / "cube.stl");  // for includes
    return d;
  }();
  WriteBytes(dir / file_name, data, size);
  ExpectOnly<world::ScenarioError, sim::MujocoError, sim::sensors::SceneError>(harness, [&] {
    const world::Scenario s = world::ParseScenario(scenario_yaml, "fuzz.yaml", dir);
    const std::string mjcf =
        SmallBuffers(world::BuildWorldMjcf(s, SourceDir() / "models" / "hexarotor_f550.xml"));
    WriteBytes(dir / "world.xml", mjcf.data(), mjcf.size());
    const sim::ModelPtr model = sim::LoadModelFile(dir / "world.xml");
    const sim::sensors::EmbreeScene scene(*model);
  });
  sim::TakeMujocoWarnings();  // per thread; they would pile up
  return 0;
}

}  // namespace dwa3d::fuzz
