// Mesh obstacles (`type: mesh, file: X.stl`): the STL file read by MuJoCo's compiler inside
// the world, then by the Embree scene (fuzz_world_file.h).
#include "fuzz_world_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return dwa3d::fuzz::FuzzWorldFile(
      "fuzz_mesh_stl", "mesh.stl",
      "name: fuzz_mesh_stl\n"
      "world:\n"
      "  obstacles:\n"
      "    - {name: m, type: mesh, pos_W: [1, 0, 1], file: mesh.stl}\n"
      "mission: {goal_W: [2, 0, 1]}\n",
      data, size);
}
