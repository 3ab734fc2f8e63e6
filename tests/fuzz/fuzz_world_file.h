// The harnesses for files that MuJoCo reads inside our world (meshes, the MJCF include): the
// world is built once, as `dwa3d-sim run` builds it (ParseScenario, BuildWorldMjcf with the real
// vehicle model), around a file of the scratch folder; each input replaces that file and goes
// through LoadModelFile and the Embree scene (our reading of MuJoCo's meshes and geoms). Bad
// input: MujocoError (MuJoCo's refusal), sensors::SceneError, world::ScenarioError.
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

// `scenario_yaml` names `file_name` (relative to the scratch folder).
inline int FuzzWorldFile(const char* harness, const char* file_name, const char* scenario_yaml,
                         const std::uint8_t* data, std::size_t size) {
  namespace world = dwa3d::sim::world;
  static const std::filesystem::path world_file = [&] {
    const std::filesystem::path dir = ScratchDir(harness);
    WriteBytes(dir / file_name, "", 0);  // the scenario checks that the file exists
    CopyFile(SourceDir() / "tests/fuzz/files/cube.stl", dir / "cube.stl");  // for includes
    const world::Scenario s = world::ParseScenario(scenario_yaml, "fuzz.yaml", dir);
    const std::string mjcf =
        world::BuildWorldMjcf(s, SourceDir() / "models" / "hexarotor_f550.xml");
    WriteBytes(dir / "world.xml", mjcf.data(), mjcf.size());
    return dir / "world.xml";
  }();
  WriteBytes(world_file.parent_path() / file_name, data, size);
  ExpectOnly<sim::MujocoError, sim::sensors::SceneError, world::ScenarioError>(harness, [&] {
    const sim::ModelPtr model = sim::LoadModelFile(world_file);
    const sim::sensors::EmbreeScene scene(*model);
  });
  sim::TakeMujocoWarnings();  // per thread; they would pile up
  return 0;
}

}  // namespace dwa3d::fuzz
