// PNG encoding of RGB images (libpng), to a file or to memory for data: URIs.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace sightline {

struct RgbImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;  // row-major RGB
  RgbImage(int w, int h) : width(w), height(h), pixels(static_cast<std::size_t>(w) * h * 3, 255) {}
  void set(int x, int y, std::uint32_t rgb) {
    auto* p = &pixels[(static_cast<std::size_t>(y) * width + x) * 3];
    p[0] = static_cast<std::uint8_t>(rgb >> 16), p[1] = static_cast<std::uint8_t>(rgb >> 8), p[2] = static_cast<std::uint8_t>(rgb);
  }
};

std::string encode_png(const RgbImage& image);          // throws Error(io_error) on failure
void write_png(const RgbImage& image, const std::string& path);
std::string base64(const std::string& bytes);

}  // namespace sightline
