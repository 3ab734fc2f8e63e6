#include "dwa3d/test/run_command.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iterator>

namespace dwa3d::testing {

std::string Slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

CommandResult RunCommand(const std::filesystem::path& exe, const std::string& args) {
  static int counter = 0;
  const auto err = std::filesystem::temp_directory_path() /
                   ("dwa3d_stderr_" + std::to_string(::getpid()) + "_" + std::to_string(++counter));
  const std::string cmd = exe.string() + " " + args + " 2>" + err.string() + " </dev/null";
  CommandResult r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) r.out.append(buf, n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = Slurp(err);
  std::filesystem::remove(err);
  return r;
}

std::filesystem::path WriteTemp(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() /
                 ("dwa3d_" + std::to_string(::getpid()) + "_" + name + ".json");
  std::ofstream(p) << text;
  return p;
}

std::filesystem::path FreshTempPath(const std::string& name) {
  const auto p =
      std::filesystem::temp_directory_path() / ("dwa3d_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(p);
  return p;
}

std::filesystem::path FreshTempDir(const std::string& name) {
  const auto p = FreshTempPath(name);
  std::filesystem::create_directories(p);
  return p;
}

}  // namespace dwa3d::testing
