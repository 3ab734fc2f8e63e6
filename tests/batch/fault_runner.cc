// dwa3d_fault_runner: TEST ONLY, built under tests/ and never installed. The program the sweep
// tests give `dwa3d-sim sweep --run-program`, which starts it as
//   dwa3d_fault_runner run SCENARIO --out DIR
// for every run. The runs named in DWA3D_FAULT_RUNNER="ID=crash,ID=hang" (ID: DIR's last path
// component, the run id) crash (a line on stderr, then SIGSEGV, no core file) or hang (a line on
// stderr, then wait until killed, i.e. the sweep's watchdog); every other run execs dwa3d-sim
// (DWA3D_SIM, compiled in) with the same arguments. Exit 2: a malformed DWA3D_FAULT_RUNNER.
#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>

namespace {

// DWA3D_FAULT_RUNNER: run id -> "crash" | "hang"; false on a malformed item.
bool Faults(std::map<std::string, std::string>* faults) {
  const char* env = std::getenv("DWA3D_FAULT_RUNNER");
  if (!env) return true;
  std::stringstream ss(env);
  for (std::string item; std::getline(ss, item, ',');) {
    const auto eq = item.find('=');
    const std::string action = eq == std::string::npos ? "" : item.substr(eq + 1);
    if (action != "crash" && action != "hang") {
      std::fprintf(stderr, "dwa3d_fault_runner: DWA3D_FAULT_RUNNER: '%s': expected ID=crash|hang\n",
                   item.c_str());
      return false;
    }
    (*faults)[item.substr(0, eq)] = action;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  std::map<std::string, std::string> faults;
  if (!Faults(&faults)) return 2;
  std::string out;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--out") == 0) out = argv[i + 1];
  }
  const auto fault = faults.find(std::filesystem::path(out).filename().string());
  if (fault != faults.end() && fault->second == "crash") {
    std::fprintf(stderr, "dwa3d_fault_runner: crashing on purpose (SIGSEGV)\n");
    std::fflush(stderr);
    const rlimit no_core{0, 0};
    ::setrlimit(RLIMIT_CORE, &no_core);
    std::signal(SIGSEGV, SIG_DFL);
    std::raise(SIGSEGV);
  }
  if (fault != faults.end()) {
    std::fprintf(stderr, "dwa3d_fault_runner: hanging on purpose\n");
    std::fflush(stderr);
    for (;;) ::pause();
  }
  char name[] = "dwa3d-sim";
  argv[0] = name;
  ::execv(DWA3D_SIM, argv);
  std::perror("dwa3d_fault_runner: " DWA3D_SIM);
  return 127;
}
