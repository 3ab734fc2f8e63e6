// Shared by the libFuzzer harnesses (tests/fuzz/README.md): the rule every harness applies (the
// documented bad-input exception, the one the program turns into exit 2, is a normal outcome;
// any other exception is a finding) and a scratch folder per process for the parsers that take
// a path.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <typeinfo>

namespace dwa3d::fuzz {

// Prints the finding and aborts, so that libFuzzer (or the replay main) reports the input.
[[noreturn]] inline void Finding(const char* harness, const std::string& what) {
  std::fprintf(stderr, "%s: FINDING: %s\n", harness, what.c_str());
  std::fflush(stderr);
  std::abort();
}

// Runs f(). An exception of one of the BadInput types is the refusal the program reports with
// exit 2 and must be one non-empty line; any other exception is a finding. True when f returned.
template <typename... BadInput, typename F>
bool ExpectOnly(const char* harness, F&& f) {
  try {
    f();
    return true;
  } catch (const std::exception& e) {
    if (!(dynamic_cast<const BadInput*>(&e) || ...)) {
      Finding(harness, std::string("unexpected exception ") + typeid(e).name() + ": " + e.what());
    }
    const std::string_view what = e.what();
    if (what.empty() || what.find('\n') != std::string_view::npos) {
      Finding(harness, "the refusal is not one line: '" + std::string(what) + "'");
    }
    return false;
  } catch (...) {
    Finding(harness, "an exception not derived from std::exception");
  }
}

// What a loader returned passes its own Validate() (the loaders promise validated results).
// Validate() either returns a ValidationReport or throws.
template <typename T>
void ExpectValid(const char* harness, const T& value) {
  try {
    if constexpr (std::is_void_v<decltype(value.Validate())>) {
      value.Validate();
    } else {
      const auto report = value.Validate();
      if (!report.ok()) {
        Finding(harness, "an accepted input fails Validate(): " + report.Summary("Validate"));
      }
    }
  } catch (const std::exception& e) {
    Finding(harness, std::string("an accepted input fails Validate(): ") + e.what());
  }
}

// A folder of this process's own, removed at exit.
inline const std::filesystem::path& ScratchDir(const char* harness) {
  static const std::filesystem::path dir = [&] {
    const std::filesystem::path d =
        std::filesystem::temp_directory_path() /
        (std::string("dwa3d_") + harness + "_" + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(ScratchDir(""), ec);
    });
    return d;
  }();
  return dir;
}

inline void WriteBytes(const std::filesystem::path& path, const void* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) Finding("fuzz", "cannot write " + path.string());
}

inline void CopyFile(const std::filesystem::path& from, const std::filesystem::path& to) {
  std::filesystem::create_directories(to.parent_path());
  std::filesystem::copy_file(from, to, std::filesystem::copy_options::overwrite_existing);
}

// The source tree's folder (tests/fuzz/files: small files that fuzzed inputs may name).
inline std::filesystem::path SourceDir() { return DWA3D_SOURCE_DIR; }

}  // namespace dwa3d::fuzz
