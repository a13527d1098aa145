// Rasterization through the depth buffer as an op of the differential oracle: raster
// (docs/depth.md "Rasterization", docs/eval.md "raster").
#pragma once

#include <array>
#include <vector>

#include <gmpxx.h>

#include <sightline/fuzz/engine/op.hpp>
#include <sightline/fuzz/engine/request.hpp>
#include <sightline/geom/kernel/concept.hpp>
#include <sightline/predicates/depth_format.hpp>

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

// A request's camera and picture, as `sightline render` takes them: "eye", "target" and
// "up" (default [0, 1, 0]; doubles, since the frame is computed in double), "fov" (full
// vertical degrees, default 60) and "size" ([width, height], 1 to limits::raster_side).
Frame read_frame(io::Args& req);

}  // namespace raster_camera

// The depth buffer of a rounding format, for geom/depth/raster.hpp: each window depth stored
// as the format stores it (predicates/depth_format.hpp), compared exactly.
template <Kernel C>
struct FormatDepthStorage {
  using Stored = mpq_class;
  const C& c;
  DepthFormat format;
  Stored store(const typename C::FT& v) const { return store_depth(c.to_rational(v), format).value; }
  Sign compare(const Stored& a, const Stored& b) const { return sign_of(cmp(a, b)); }
  static Sign sign_of(int x) { return x < 0 ? Sign::negative : (x > 0 ? Sign::positive : Sign::zero); }
};


}  // namespace sightline
