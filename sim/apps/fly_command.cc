// PLACEHOLDER until the fly subcommand lands: replace this whole file.
#include "commands.h"

namespace dwa3d::sim::apps {
void AddFlyCommand(CLI::App& app, int& exit_code) {
  app.add_subcommand("fly", "(not built yet)")->callback([&exit_code] { exit_code = 2; });
}
}  // namespace dwa3d::sim::apps
