// The simulator's file input and output: capped reads (input_file.h) and the atomic writer's
// handling of targets that are not regular files (atomic_file.h).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <future>
#include <sstream>
#include <string>

#include "dwa3d/sim/atomic_file.h"
#include "dwa3d/sim/input_file.h"

namespace {

namespace fs = std::filesystem;
using dwa3d::sim::InputFileError;
using dwa3d::sim::ReadInputFile;
using dwa3d::sim::WriteFileAtomically;

fs::path Fresh(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("dwa3d_test_files_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path p = dir / name;
  fs::remove_all(p);
  return p;
}

std::string Message(const fs::path& p, std::size_t cap) {
  try {
    ReadInputFile(p, cap);
  } catch (const InputFileError& e) {
    return e.what();
  }
  return "";
}

TEST(InputFile, ReadsAFileUpToItsCap) {
  const fs::path p = Fresh("small.txt");
  std::ofstream(p) << "0123456789";
  EXPECT_EQ(ReadInputFile(p, 10), "0123456789");
  EXPECT_EQ(Message(p, 9), "larger than 9 bytes (the input limit)");
}

TEST(InputFile, RefusesALargeFileFromItsSizeWithoutReadingIt) {
  const fs::path p = Fresh("sparse.bin");
  { std::ofstream(p) << ""; }
  fs::resize_file(p, std::uintmax_t{1} << 30);  // 1 GB, sparse: reading it would take seconds
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(Message(p, dwa3d::sim::kMaxTextFileBytes), "larger than 1 MiB (the input limit)");
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(100));
  fs::remove(p);
}

TEST(InputFile, ReadsADeviceWithNoEndOnlyUpToTheCap) {
  EXPECT_EQ(Message("/dev/zero", 1u << 20), "larger than 1 MiB (the input limit)");
}

TEST(InputFile, FoldersAndMissingFilesAreRefused) {
  EXPECT_EQ(Message(fs::temp_directory_path(), 100), "is a folder, not a file");
  EXPECT_EQ(Message("/nonexistent/file.yaml", 100), "cannot open");
}

TEST(InputFile, ReadsAFifo) {
  const fs::path p = Fresh("in.fifo");
  ASSERT_EQ(::mkfifo(p.c_str(), 0600), 0);
  auto writer = std::async(std::launch::async, [&] { std::ofstream(p) << "name: x\n"; });
  EXPECT_EQ(ReadInputFile(p, 100), "name: x\n");
  writer.get();
  fs::remove(p);
}

TEST(AtomicFile, ReplacesARegularFileWhole) {
  const fs::path p = Fresh("out.csv");
  std::ofstream(p) << "old contents, longer than the new\n";
  WriteFileAtomically(p, "new\n");
  std::stringstream ss;
  ss << std::ifstream(p).rdbuf();
  EXPECT_EQ(ss.str(), "new\n");
}

// A character device or FIFO (as /dev/null) is written to, never replaced by a rename.
TEST(AtomicFile, WritesIntoAFifoAndLeavesItAFifo) {
  const fs::path p = Fresh("out.fifo");
  ASSERT_EQ(::mkfifo(p.c_str(), 0600), 0);
  auto reader = std::async(std::launch::async, [&] {
    std::stringstream ss;
    ss << std::ifstream(p).rdbuf();
    return ss.str();
  });
  WriteFileAtomically(p, "t,x\n0,1\n");
  EXPECT_EQ(reader.get(), "t,x\n0,1\n");
  EXPECT_TRUE(fs::is_fifo(p));
  for (const auto& e : fs::directory_iterator(p.parent_path())) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }
  fs::remove(p);
}

}  // namespace
