#include "dwa3d/sim/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <fstream>
#include <stdexcept>

namespace dwa3d::sim {

namespace {

// A device or FIFO (/dev/null, /dev/stdout, a pipe): written to, never replaced by a rename.
void WriteToDevice(const std::filesystem::path& path, const std::string& contents) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) throw std::runtime_error(path.string() + ": cannot open for writing");
  std::size_t done = 0;
  while (done < contents.size()) {
    const ssize_t n = ::write(fd, contents.data() + done, contents.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ::close(fd);
      throw std::runtime_error(path.string() + ": cannot write the file");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) throw std::runtime_error(path.string() + ": cannot write the file");
}

}  // namespace

void WriteFileAtomically(const std::filesystem::path& path, const std::string& contents) {
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (!ec && std::filesystem::exists(st) && !std::filesystem::is_regular_file(st) &&
      !std::filesystem::is_directory(st)) {
    WriteToDevice(path, contents);
    return;
  }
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
