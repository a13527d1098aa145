// Rasterization through the depth buffer as an op of the differential oracle: raster
// (docs/depth.md "Rasterization", docs/eval.md "raster").
#pragma once

#include <array>
#include <vector>

#include <sightline/fuzz/engine/op.hpp>

namespace sightline {

void add_raster_ops(std::vector<OpPtr>& ops);

namespace raster_camera {

// A camera as `sightline render` and the raster op take it, its frame computed once in
// double (the view matrix a CPU uploads): every kernel then receives the same numbers.
struct Frame {
  std::array<double, 3> eye{}, right{}, up{}, forward{};
  double tan_x = 1, tan_y = 1;  // half extents of the picture at distance 1
  int width = 1, height = 1;
};

// forward = unit(target - eye), right = unit(forward x up), up = right x forward,
// tan_y = tan(fov / 2), tan_x = tan_y * width / height. Throws Error(bad_argument) for a
// field of view outside (0, 180) degrees, Error(degenerate) when eye = target or up is zero
// or parallel to the view direction.
Frame frame(const std::array<double, 3>& eye, const std::array<double, 3>& target, const std::array<double, 3>& up, double fov_degrees,
            int width, int height);

}  // namespace raster_camera

}  // namespace sightline
