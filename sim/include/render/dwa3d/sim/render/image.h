// RgbImage: 8-bit RGB pixels, top row first; PNG files through libpng; the comparisons the
// golden-image tests use; contact sheets. Pure data, no GL: thread-compatible.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

namespace dwa3d::sim::render {

struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // width * height * 3, row-major, top row first

  RgbImage() = default;
  RgbImage(int w, int h, std::uint8_t fill = 0);
  std::uint8_t* at(int x, int y) { return &rgb[(static_cast<std::size_t>(y) * width + x) * 3]; }
  const std::uint8_t* at(int x, int y) const {
    return &rgb[(static_cast<std::size_t>(y) * width + x) * 3];
  }
};

// Writes a PNG atomically (temporary file, then rename). Throws std::runtime_error naming the
// file.
void WritePng(const std::filesystem::path& path, const RgbImage& image);
// Reads a PNG (any colour type, converted to RGB). Throws std::runtime_error naming the file.
RgbImage ReadPng(const std::filesystem::path& path);

// Root mean square difference over every channel, in [0, 255]. Sizes must match
// (std::invalid_argument otherwise).
double RmsDifference(const RgbImage& a, const RgbImage& b);
// |a - b| per channel, amplified 4x (clamped), to see where two images differ.
RgbImage DifferenceImage(const RgbImage& a, const RgbImage& b);
// Standard deviation of the luminance: ~0 for a blank (single-colour) image.
double LuminanceStdDev(const RgbImage& image);

// Box-filter downscale to `width` (height keeps the aspect ratio).
RgbImage Downscale(const RgbImage& image, int width);
// Thumbnails of `images` (each `thumb_width` wide) in a grid of `columns`, with a 4-pixel gap.
RgbImage ContactSheet(const std::vector<RgbImage>& images, int columns, int thumb_width);

}  // namespace dwa3d::sim::render
