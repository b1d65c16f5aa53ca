#pragma once
// An 8-bit RGB image and its PNG encoding (libpng).
#include <cstdint>
#include <string>
#include <vector>

namespace silt {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // row-major from the top, 3 bytes per pixel

  const std::uint8_t* pixel(int x, int y) const { return &rgb[3 * (std::size_t(y) * width + x)]; }
};

std::string encodePng(const Image& image);
// Reads a PNG (any bit depth or colour type libpng converts to 8-bit RGB).
// Throws std::runtime_error naming the file.
Image readPng(const std::string& path);

}  // namespace silt
