#include "dwa3d/sim/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace dwa3d::sim {

std::string ByteSize(std::size_t bytes) {
  if (bytes % (1u << 20) == 0) return std::to_string(bytes >> 20) + " MiB";
  if (bytes % (1u << 10) == 0) return std::to_string(bytes >> 10) + " KiB";
  return std::to_string(bytes) + " bytes";
}

std::string ReadInputFile(const std::filesystem::path& path, std::size_t max_bytes) {
  // A FIFO is read as a stream: open waits for its writer, as for any reader.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputFileError("cannot open");
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw InputFileError("cannot open");
  if (S_ISDIR(st.st_mode)) throw InputFileError("is a folder, not a file");
  const std::string too_big = "larger than " + ByteSize(max_bytes) + " (the input limit)";
  if (S_ISREG(st.st_mode) && static_cast<std::size_t>(st.st_size) > max_bytes) {
    throw InputFileError(too_big);
  }
  std::string out;
  char buf[65536];
  while (true) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputFileError(std::string("cannot read: ") + std::strerror(errno));
    if (n == 0) break;
    if (out.size() + static_cast<std::size_t>(n) > max_bytes) throw InputFileError(too_big);
    out.append(buf, static_cast<std::size_t>(n));
  }
  return out;
}

}  // namespace dwa3d::sim
