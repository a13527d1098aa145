// Reads a PNG as RGBA with libpng's simplified API (the tests' view of render's pictures).
#pragma once

#include <png.h>

#include <string>
#include <vector>

namespace sightline {

struct Image {
  int w = 0, h = 0;
  std::vector<unsigned char> rgba;
};

inline Image read_png(const std::string& path) {
  Image img;
  png_image p{};
  p.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&p, path.c_str())) return img;
  p.format = PNG_FORMAT_RGBA;
  img.w = int(p.width), img.h = int(p.height);
  img.rgba.resize(PNG_IMAGE_SIZE(p));
  if (!png_image_finish_read(&p, nullptr, img.rgba.data(), 0, nullptr)) img.w = img.h = 0;
  return img;
}

}  // namespace sightline
