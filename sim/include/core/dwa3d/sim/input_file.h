// Reading an input file whole, with a size cap read before parsing (docs/hardening.md, "Limits"):
// a regular file larger than the cap is refused from its size; anything else (a FIFO, /dev/zero,
// a terminal) is read up to the cap and refused past it, so no input takes unbounded memory.
#pragma once

#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace dwa3d::sim {

// Caps of the simulator's inputs, in bytes.
inline constexpr std::size_t kMaxTextFileBytes = 1u << 20;    // scenario, sweep, CSV, JSON: 1 MiB
inline constexpr std::size_t kMaxMeshFileBytes = 64u << 20;   // STL, OBJ: 64 MiB
inline constexpr std::size_t kMaxModelFileBytes = 16u << 20;  // MJCF (vehicle, include): 16 MiB

// The reason only ("cannot open", "is a folder", "larger than 4 MiB"); callers add file and key.
class InputFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The file's bytes; throws InputFileError.
std::string ReadInputFile(const std::filesystem::path& path,
                          std::size_t max_bytes = kMaxTextFileBytes);

// "4 MiB" for messages.
std::string ByteSize(std::size_t bytes);

}  // namespace dwa3d::sim
