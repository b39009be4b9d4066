/// \file Png.hpp
/// \brief Minimal PNG writer (8-bit RGB, zlib-compressed) for plots and renders.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace grainlab {
namespace io {

/// \brief An 8-bit RGB image, row-major from the top-left corner.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;  ///< 3 * width * height bytes
  RgbImage() = default;
  RgbImage(int w, int h, uint8_t r = 255, uint8_t g = 255, uint8_t b = 255);
  void set(int x, int y, uint8_t r, uint8_t g, uint8_t b) {
    if (x < 0 || y < 0 || x >= width || y >= height) return;
    uint8_t* p = &rgb[3 * (static_cast<size_t>(y) * width + x)];
    p[0] = r;
    p[1] = g;
    p[2] = b;
  }
};

/// \brief Encode an image as PNG bytes.
std::vector<uint8_t> encode_png(const RgbImage& img);
/// \brief Write an image as a PNG file (temporary name, then rename).
void write_png(const std::string& path, const RgbImage& img);

}  // namespace io
}  // namespace grainlab
