#include "dwa3d/sim/atomic_file.h"

#include <unistd.h>

#include <fstream>
#include <stdexcept>

namespace dwa3d::sim {

void WriteFileAtomically(const std::filesystem::path& path, const std::string& contents) {
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw std::runtime_error(path.string() + ": the output folder does not exist");
  }
  // GCC 12 warns falsely (-Wrestrict) on "literal" + std::string; append instead.
  std::string name = std::string(".").append(path.filename().string()).append(".tmp");
  name.append(std::to_string(::getpid()));
  const std::filesystem::path tmp = dir / name;
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << contents;
    out.close();
    if (!out) {
      std::filesystem::remove(tmp, ec);
      throw std::runtime_error(path.string() + ": cannot write the file");
    }
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error(path.string() + ": cannot move the finished file into place");
  }
}

}  // namespace dwa3d::sim
