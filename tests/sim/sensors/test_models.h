// Test helpers for the sensor tests (scenes in scene_models.h).
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "dwa3d/sim/mujoco_handle.h"
#include "scene_models.h"

namespace dwa3d::sim::sensors::testing {

// Fails the test on any MuJoCo warning recorded on this thread.
inline void ExpectNoMujocoWarnings() {
  for (const std::string& w : TakeMujocoWarnings()) ADD_FAILURE() << "MuJoCo warning: " << w;
}

}  // namespace dwa3d::sim::sensors::testing
