// RAII owners for MuJoCo 2.2's C handles, and the process-wide error/warning handlers.
//
// MuJoCo's default error handler waits for Enter on stdin and exits; InstallMujocoHandlers()
// replaces it with one that throws MujocoError, and records warnings so that callers (and tests)
// can fail on them. Thread safety: the handlers are process-wide; the recorded warnings are
// per thread. Models and data are not thread-safe; one thread owns each.
#pragma once

#include <mujoco/mujoco.h>

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace dwa3d::sim {

// Thrown for mju_error calls and for models that fail to load or compile.
class MujocoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Idempotent. Called by every loader below; call it before any other MuJoCo use.
void InstallMujocoHandlers();

// Warnings MuJoCo reported through mju_warning on this thread since the last call; clears them.
std::vector<std::string> TakeMujocoWarnings();

struct ModelDeleter {
  void operator()(mjModel* m) const noexcept { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const noexcept { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// Loads and compiles an MJCF file. Throws MujocoError naming the file and MuJoCo's message.
ModelPtr LoadModelFile(const std::filesystem::path& mjcf_path);

// Compiles an MJCF document held in memory (through MuJoCo's VFS; nothing is written to disk).
// `virtual_name` is the file name MuJoCo sees; it appears in its messages. Relative asset paths
// resolve against the working directory: use LoadModelFile for models with mesh files.
ModelPtr LoadModelString(const std::string& mjcf_xml,
                         const std::string& virtual_name = "model.xml");

// mj_makeData with a null check.
DataPtr MakeData(const mjModel& model);

// Names of the mjtWarning counters that are non-zero in `data` (e.g. "mjWARN_BADQACC"), empty when
// the step was clean. MuJoCo resets the simulation silently on some of these: check every step.
std::vector<std::string> ActiveWarnings(const mjData& data);

}  // namespace dwa3d::sim
