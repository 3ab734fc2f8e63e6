// PLACEHOLDER until the lidar subcommand lands: replace this whole file.
#include "commands.h"

namespace dwa3d::sim::apps {
void AddLidarCommand(CLI::App& app, int& exit_code) {
  app.add_subcommand("lidar", "(not built yet)")->callback([&exit_code] { exit_code = 2; });
}
}  // namespace dwa3d::sim::apps
