// A scenario's `world.mjcf_include` (and, through the same <include>, `--vehicle`): the included
// MJCF read by MuJoCo's parser and compiler inside the world, then the Embree scene
// (fuzz_world_file.h).
#include "fuzz_world_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return dwa3d::fuzz::FuzzWorldFile("fuzz_mjcf_include", "include.xml",
                                    "name: fuzz_mjcf_include\n"
                                    "world: {mjcf_include: include.xml}\n"
                                    "mission: {goal_W: [2, 0, 1]}\n",
                                    data, size);
}
