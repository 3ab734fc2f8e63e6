#include "dwa3d/sim/render/image.h"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "dwa3d/sim/atomic_file.h"

namespace dwa3d::sim::render {

RgbImage::RgbImage(int w, int h, std::uint8_t fill)
    : width(w), height(h), rgb(static_cast<std::size_t>(w) * h * 3, fill) {}

void WritePng(const std::filesystem::path& path, const RgbImage& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<std::size_t>(image.width) * image.height * 3) {
    throw std::runtime_error(path.string() + ": cannot write an empty or inconsistent image");
  }
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGB;
  png_alloc_size_t size = 0;
  const png_int_32 stride = image.width * 3;
  if (!png_image_write_to_memory(&png, nullptr, &size, 0, image.rgb.data(), stride, nullptr)) {
    throw std::runtime_error(path.string() + ": PNG encoding failed: " + png.message);
  }
  std::string bytes(size, '\0');
  if (!png_image_write_to_memory(&png, bytes.data(), &size, 0, image.rgb.data(), stride, nullptr)) {
    throw std::runtime_error(path.string() + ": PNG encoding failed: " + png.message);
  }
  bytes.resize(size);
  WriteFileAtomically(path, bytes);
}

RgbImage ReadPng(const std::filesystem::path& path) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) {
    throw std::runtime_error(path.string() + ": cannot read PNG: " + png.message);
  }
  png.format = PNG_FORMAT_RGB;
  RgbImage image(static_cast<int>(png.width), static_cast<int>(png.height));
  if (!png_image_finish_read(&png, nullptr, image.rgb.data(), image.width * 3, nullptr)) {
    png_image_free(&png);
    throw std::runtime_error(path.string() + ": cannot decode PNG: " + png.message);
  }
  return image;
}

double RmsDifference(const RgbImage& a, const RgbImage& b) {
  if (a.width != b.width || a.height != b.height) {
    throw std::invalid_argument("RmsDifference: " + std::to_string(a.width) + "x" +
                                std::to_string(a.height) + " against " + std::to_string(b.width) +
                                "x" + std::to_string(b.height));
  }
  double sum = 0.0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) {
    const double d = static_cast<double>(a.rgb[i]) - b.rgb[i];
    sum += d * d;
  }
  return a.rgb.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(a.rgb.size()));
}

RgbImage DifferenceImage(const RgbImage& a, const RgbImage& b) {
  RgbImage d(std::min(a.width, b.width), std::min(a.height, b.height));
  for (int y = 0; y < d.height; ++y) {
    for (int x = 0; x < d.width; ++x) {
      for (int c = 0; c < 3; ++c) {
        d.at(x, y)[c] = static_cast<std::uint8_t>(
            std::min(255, 4 * std::abs(static_cast<int>(a.at(x, y)[c]) - b.at(x, y)[c])));
      }
    }
  }
  return d;
}

double LuminanceStdDev(const RgbImage& image) {
  const std::size_t n = static_cast<std::size_t>(image.width) * image.height;
  if (n == 0) return 0.0;
  double sum = 0.0, sum2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* p = &image.rgb[3 * i];
    const double l = 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
    sum += l;
    sum2 += l * l;
  }
  const double mean = sum / static_cast<double>(n);
  return std::sqrt(std::max(0.0, sum2 / static_cast<double>(n) - mean * mean));
}

RgbImage Downscale(const RgbImage& image, int width) {
  width = std::clamp(width, 1, std::max(1, image.width));
  const int height = std::max(
      1, static_cast<int>(std::lround(static_cast<double>(image.height) * width / image.width)));
  RgbImage out(width, height);
  for (int y = 0; y < height; ++y) {
    const int y0 = y * image.height / height,
              y1 = std::max(y0 + 1, (y + 1) * image.height / height);
    for (int x = 0; x < width; ++x) {
      const int x0 = x * image.width / width, x1 = std::max(x0 + 1, (x + 1) * image.width / width);
      int sum[3] = {0, 0, 0};
      for (int sy = y0; sy < y1; ++sy) {
        for (int sx = x0; sx < x1; ++sx) {
          for (int c = 0; c < 3; ++c) sum[c] += image.at(sx, sy)[c];
        }
      }
      const int n = (y1 - y0) * (x1 - x0);
      for (int c = 0; c < 3; ++c) out.at(x, y)[c] = static_cast<std::uint8_t>(sum[c] / n);
    }
  }
  return out;
}

RgbImage ContactSheet(const std::vector<RgbImage>& images, int columns, int thumb_width) {
  constexpr int kGap = 4;
  if (images.empty()) return RgbImage(thumb_width, thumb_width * 9 / 16, 32);
  columns = std::clamp(columns, 1, static_cast<int>(images.size()));
  std::vector<RgbImage> thumbs;
  int cell_h = 1;
  for (const RgbImage& im : images) {
    thumbs.push_back(Downscale(im, thumb_width));
    cell_h = std::max(cell_h, thumbs.back().height);
  }
  const int rows = (static_cast<int>(thumbs.size()) + columns - 1) / columns;
  RgbImage sheet(columns * (thumb_width + kGap) + kGap, rows * (cell_h + kGap) + kGap, 32);
  for (std::size_t i = 0; i < thumbs.size(); ++i) {
    const int ox = kGap + static_cast<int>(i) % columns * (thumb_width + kGap);
    const int oy = kGap + static_cast<int>(i) / columns * (cell_h + kGap);
    const RgbImage& t = thumbs[i];
    for (int y = 0; y < t.height; ++y) {
      std::copy_n(t.at(0, y), static_cast<std::size_t>(t.width) * 3, sheet.at(ox, oy + y));
    }
  }
  return sheet;
}

}  // namespace dwa3d::sim::render
