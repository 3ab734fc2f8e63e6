// RgbImage, PNG files and the image comparisons (no GL).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "dwa3d/sim/render/image.h"

namespace dwa3d::sim::render {
namespace {

namespace fs = std::filesystem;

fs::path TempDir() {
  const fs::path d = fs::temp_directory_path() / ("test_image_" + std::to_string(getpid()));
  fs::create_directories(d);
  return d;
}

RgbImage Gradient(int w, int h) {
  RgbImage im(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = im.at(x, y);
      p[0] = static_cast<std::uint8_t>(x * 255 / (w - 1));
      p[1] = static_cast<std::uint8_t>(y * 255 / (h - 1));
      p[2] = static_cast<std::uint8_t>((x + y) % 256);
    }
  }
  return im;
}

TEST(Image, PngRoundTripIsExactAndTopRowFirst) {
  const fs::path dir = TempDir();
  const RgbImage im = Gradient(37, 21);
  WritePng(dir / "g.png", im);
  const RgbImage back = ReadPng(dir / "g.png");
  EXPECT_EQ(back.width, 37);
  EXPECT_EQ(back.height, 21);
  EXPECT_EQ(back.rgb, im.rgb);
  EXPECT_EQ(back.at(0, 20)[1], 255);  // the last row is the bottom one
  // A PNG signature, and no temporary file left behind.
  std::ifstream f(dir / "g.png", std::ios::binary);
  char sig[8];
  f.read(sig, 8);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1);
  fs::remove_all(dir);
}

TEST(Image, WriteAndReadErrorsNameTheFile) {
  try {
    WritePng("/nonexistent-dir/x.png", Gradient(4, 4));
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.png"), std::string::npos);
  }
  EXPECT_THROW(WritePng("/tmp/empty.png", RgbImage()), std::runtime_error);
  const fs::path dir = TempDir();
  std::ofstream(dir / "bad.png") << "not a png";
  try {
    ReadPng(dir / "bad.png");
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.png"), std::string::npos);
  }
  fs::remove_all(dir);
}

TEST(Image, RmsDifferenceAndDifferenceImage) {
  RgbImage a(10, 10, 100), b(10, 10, 100);
  EXPECT_DOUBLE_EQ(RmsDifference(a, b), 0.0);
  b.at(3, 4)[0] = 200;  // one channel of one pixel off by 100
  EXPECT_NEAR(RmsDifference(a, b), std::sqrt(100.0 * 100.0 / 300.0), 1e-12);
  const RgbImage d = DifferenceImage(a, b);
  EXPECT_EQ(d.at(3, 4)[0], 255);  // 4 x 100, clamped
  EXPECT_EQ(d.at(0, 0)[0], 0);
  EXPECT_THROW(RmsDifference(a, RgbImage(5, 5)), std::invalid_argument);
}

TEST(Image, BlankImagesHaveNoLuminanceSpread) {
  EXPECT_DOUBLE_EQ(LuminanceStdDev(RgbImage(16, 16, 77)), 0.0);
  EXPECT_GT(LuminanceStdDev(Gradient(16, 16)), 20.0);
}

TEST(Image, DownscaleAveragesAndKeepsTheAspect) {
  RgbImage im(4, 2, 0);
  im.at(0, 0)[0] = im.at(1, 0)[0] = im.at(0, 1)[0] = im.at(1, 1)[0] = 200;
  const RgbImage s = Downscale(im, 2);
  ASSERT_EQ(s.width, 2);
  ASSERT_EQ(s.height, 1);
  EXPECT_EQ(s.at(0, 0)[0], 200);
  EXPECT_EQ(s.at(1, 0)[0], 0);
}

TEST(Image, ContactSheetLaysThumbnailsOutInAGrid) {
  const std::vector<RgbImage> images(5, Gradient(64, 36));
  const RgbImage sheet = ContactSheet(images, 2, 32);
  EXPECT_EQ(sheet.width, 2 * (32 + 4) + 4);
  EXPECT_EQ(sheet.height, 3 * (18 + 4) + 4);
  EXPECT_EQ(sheet.at(4, 4)[0], Downscale(images[0], 32).at(0, 0)[0]);  // the first thumbnail
}

}  // namespace
}  // namespace dwa3d::sim::render
