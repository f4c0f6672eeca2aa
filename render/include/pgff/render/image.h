// An 8-bit RGBA raster (row 0 at the top), the currency between the GL renderer, cairo and PNG files.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

namespace pgff::render {

struct Rgba8 {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
  friend bool operator==(const Rgba8&, const Rgba8&) = default;
};

struct Image {
  int width = 0;
  int height = 0;
  std::vector<Rgba8> pixels;  ///< row-major, width * height, row 0 at the top

  Image() = default;
  Image(int w, int h, Rgba8 fill = {}) : width(w), height(h), pixels(static_cast<std::size_t>(w) * h, fill) {}
  Rgba8& At(int x, int y) { return pixels[static_cast<std::size_t>(y) * width + x]; }
  const Rgba8& At(int x, int y) const { return pixels[static_cast<std::size_t>(y) * width + x]; }
  bool Empty() const { return pixels.empty(); }
};

/// Box filter: each output pixel is the mean of a factor x factor block (supersampling antialiasing).
/// Requires width and height to be multiples of factor.
Image Downsample(const Image& image, int factor);

/// Number of pixels that differ from `background` by more than `tolerance` in any channel.
std::size_t CountPixelsUnlike(const Image& image, Rgba8 background, int tolerance = 0);

/// PNG through cairo; throws pgff::RuntimeError when the file cannot be written.
void WritePng(const std::filesystem::path& path, const Image& image);
/// PNG through cairo; throws pgff::InputError when the file cannot be read.
Image ReadPng(const std::filesystem::path& path);

}  // namespace pgff::render
