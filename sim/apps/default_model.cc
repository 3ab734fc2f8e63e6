// The default vehicle model: installed beside the program, else in the source tree it was built
// from (commands.h).
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "commands.h"

namespace dwa3d::sim::apps {

namespace fs = std::filesystem;

std::string DefaultVehicleModel() {
  constexpr const char* kName = "hexarotor_f550.xml";
  std::vector<fs::path> tried;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    tried.push_back(
        (exe.parent_path() / ".." / "share" / "dwa3d" / "models" / kName).lexically_normal());
  }
  // The same string as the build tree always used, so that world.xml does not change.
  tried.push_back(fs::path(DWA3D_SOURCE_DIR) / "models" / kName);
  for (const fs::path& p : tried) {
    if (fs::is_regular_file(p, ec)) return p.string();
  }
  std::string places;
  for (const fs::path& p : tried) places += (places.empty() ? "" : ", ") + p.string();
  throw std::runtime_error("the default vehicle model " + std::string(kName) + " is in none of " +
                           places +
                           " (install dwa3d-sim with its share/dwa3d/models, or name a model)");
}

bool DefaultModelUnlessGiven(const CLI::App& cmd, const char* option, const char* command,
                             std::string* model) {
  if (cmd.count(option) != 0) return true;
  try {
    *model = DefaultVehicleModel();
    return true;
  } catch (const std::runtime_error& e) {
    std::cerr << "dwa3d-sim " << command << ": " << e.what() << "\n";
    return false;
  }
}

}  // namespace dwa3d::sim::apps
