#include "dwa3d/sim/mujoco_handle.h"

#include <array>
#include <cctype>
#include <exception>
#include <mutex>
#include <string>

namespace dwa3d::sim {
namespace {

thread_local std::vector<std::string> g_warnings;

void ThrowingErrorHandler(const char* msg) {
  // MuJoCo is C compiled with unwind tables (Debian's default on amd64), so this propagates.
  throw MujocoError(std::string("MuJoCo error: ") + (msg ? msg : "(no message)"));
}

void RecordingWarningHandler(const char* msg) { g_warnings.emplace_back(msg ? msg : ""); }

constexpr std::array<const char*, mjNWARNING> kWarningNames = {
    "mjWARN_INERTIA", "mjWARN_CONTACTFULL", "mjWARN_CNSTRFULL", "mjWARN_VGEOMFULL",
    "mjWARN_BADQPOS", "mjWARN_BADQVEL",     "mjWARN_BADQACC",   "mjWARN_BADCTRL"};

ModelPtr Compile(const char* filename, const mjVFS* vfs, const std::string& shown_name) {
  std::array<char, 1024> error{};
  ModelPtr model;
  try {
    model.reset(mj_loadXML(filename, vfs, error.data(), static_cast<int>(error.size())));
  } catch (const MujocoError&) {
    throw;
  } catch (const std::exception& e) {
    // MuJoCo 2.2's C++ parser lets its own exceptions out, e.g. std::out_of_range for a mesh
    // file name shorter than an extension (file="2"): the input is refused like any other.
    throw MujocoError(shown_name + ": MuJoCo could not read it (" + e.what() + ")");
  }
  if (!model) {
    std::string message = error[0] ? error.data() : "MuJoCo could not load it";
    // Compiler errors end with "\nObject name = ..., line = ...": a refusal is one line.
    while (!message.empty() && std::isspace(static_cast<unsigned char>(message.back()))) {
      message.pop_back();
    }
    for (std::size_t at; (at = message.find('\n')) != std::string::npos;) {
      message.replace(at, 1, "; ");
    }
    throw MujocoError(shown_name + ": " + message);
  }
  return model;
}

}  // namespace

void InstallMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = ThrowingErrorHandler;
    mju_user_warning = RecordingWarningHandler;
  });
}

std::vector<std::string> TakeMujocoWarnings() {
  std::vector<std::string> out;
  out.swap(g_warnings);
  return out;
}

ModelPtr LoadModelFile(const std::filesystem::path& mjcf_path) {
  InstallMujocoHandlers();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(mjcf_path, ec)) {
    throw MujocoError(mjcf_path.string() + ": no such model file");
  }
  return Compile(mjcf_path.c_str(), nullptr, mjcf_path.string());
}

ModelPtr LoadModelString(const std::string& mjcf_xml, const std::string& virtual_name) {
  InstallMujocoHandlers();
  struct VfsDeleter {
    void operator()(mjVFS* v) const noexcept {
      mj_deleteVFS(v);
      delete v;
    }
  };
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), virtual_name.c_str(), static_cast<int>(mjcf_xml.size())) !=
      0) {
    throw MujocoError(virtual_name + ": could not create the in-memory model file");
  }
  const int index = mj_findFileVFS(vfs.get(), virtual_name.c_str());
  if (index < 0) throw MujocoError(virtual_name + ": in-memory model file not found");
  std::copy(mjcf_xml.begin(), mjcf_xml.end(), static_cast<char*>(vfs->filedata[index]));
  return Compile(virtual_name.c_str(), vfs.get(), virtual_name);
}

DataPtr MakeData(const mjModel& model) {
  InstallMujocoHandlers();
  DataPtr data(mj_makeData(&model));
  if (!data) throw MujocoError("mj_makeData failed (out of memory?)");
  return data;
}

std::vector<std::string> ActiveWarnings(const mjData& data) {
  std::vector<std::string> names;
  for (int i = 0; i < mjNWARNING; ++i) {
    if (data.warning[i].number > 0) names.emplace_back(kWarningNames[static_cast<size_t>(i)]);
  }
  return names;
}

}  // namespace dwa3d::sim
