// Atomic file output: every result file of the simulator is written through a temporary file in
// the same folder and renamed into place, so that a reader (or a resumed batch) never sees a
// half-written file. A target that exists and is not a regular file (a character device such as
// /dev/null, a FIFO) is written to directly: renaming over it would replace the device.
#pragma once

#include <filesystem>
#include <string>

namespace dwa3d::sim {

// Throws std::runtime_error naming `path`: the folder does not exist, or writing failed.
void WriteFileAtomically(const std::filesystem::path& path, const std::string& contents);

}  // namespace dwa3d::sim
