// Runs a program as a user would (stdin closed) and captures exit code, stdout and stderr; files
// in the temporary folder for the tests that need them.
#pragma once

#include <filesystem>
#include <string>

namespace dwa3d::testing {

struct CommandResult {
  int exit_code = -1;  // -1: killed by a signal, or the shell could not start
  std::string out;
  std::string err;
};

// The whole contents of `p` ("" if it cannot be read).
std::string Slurp(const std::filesystem::path& p);

// Runs `exe args` through /bin/sh (stdin from /dev/null), stdout and stderr captured.
CommandResult RunCommand(const std::filesystem::path& exe, const std::string& args);

// Writes `text` to a temporary file named after `name` and returns its path.
std::filesystem::path WriteTemp(const std::string& name, const std::string& text);

// A path in the temporary folder unique to this process and `name`, emptied: nothing is there.
std::filesystem::path FreshTempPath(const std::string& name);
// FreshTempPath(name), created: an empty folder.
std::filesystem::path FreshTempDir(const std::string& name);

}  // namespace dwa3d::testing
