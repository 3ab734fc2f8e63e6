// dwa3d-sim test-fault crash|hang: TEST ONLY, hidden from --help. It crashes (SIGSEGV, no core
// file) or hangs until killed, after a line on stderr, so that the sweep tests can check that a
// crash and a hang are recorded as such (sweep_command.cc runs it for the run ids named in
// DWA3D_TEST_FAULTS).
#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <memory>
#include <string>

#include "commands.h"

namespace dwa3d::sim::apps {

void AddTestFaultCommand(CLI::App& app, int& /*exit_code: it never returns*/) {
  auto action = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("test-fault", "test only: crash or hang on purpose");
  cmd->group("");  // hidden
  cmd->add_option("action", *action, "crash or hang")
      ->required()
      ->check(CLI::IsMember({"crash", "hang"}));
  cmd->callback([action] {
    if (*action == "crash") {
      std::fprintf(stderr, "dwa3d-sim test-fault: crashing on purpose (SIGSEGV)\n");
      std::fflush(stderr);
      const rlimit no_core{0, 0};
      ::setrlimit(RLIMIT_CORE, &no_core);
      std::signal(SIGSEGV, SIG_DFL);
      std::raise(SIGSEGV);
    }
    std::fprintf(stderr, "dwa3d-sim test-fault: hanging on purpose\n");
    std::fflush(stderr);
    for (;;) ::pause();
  });
}

}  // namespace dwa3d::sim::apps
