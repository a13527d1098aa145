// geom/depth/llvmpipe_depth.hpp: under the exact kernel every operation of llvmpipe's order
// is exact, so the model must give the exact window depth of the triangle's plane at each
// pixel centre, however clipping cut the triangle into pieces; the reference is the plane
// met by a rational ray (written here, sharing no code with the model). Mesa's own values
// are the business of tests/fuzz/ops/raster_mesa_test.cpp.
#include <gtest/gtest.h>

#include <array>
#include <optional>

#include <gmpxx.h>

#include <sightline/geom/depth/llvmpipe_depth.hpp>
#include <sightline/geom/kernel/exact_kernel.hpp>

namespace sightline {
namespace {

using Q = mpq_class;
using Tri = std::array<std::array<Q, 3>, 3>;

// The window depth of the plane of `tri` on the ray through pixel (i, j) of a w x h picture
// (tan_x = tan_y = 1, row 0 at the top): D from n·(D s) = n·a with s = (sx, sy, -1), then
// the encoding's window value (hyperbolic-signed: 0.5 (f + n)/(f - n) - f n /((f - n) D) + 0.5).
Q distance(const Tri& tri, int i, int j, int w, int h) {
  const Q sx = Q(2 * i + 1 - w, w), sy = Q(h - 2 * j - 1, h);
  Q u[3], v[3], nn[3];
  for (int k = 0; k < 3; ++k) u[k] = tri[1][k] - tri[0][k], v[k] = tri[2][k] - tri[0][k];
  nn[0] = u[1] * v[2] - u[2] * v[1], nn[1] = u[2] * v[0] - u[0] * v[2], nn[2] = u[0] * v[1] - u[1] * v[0];
  return (nn[0] * tri[0][0] + nn[1] * tri[0][1] + nn[2] * tri[0][2]) / (nn[0] * sx + nn[1] * sy - nn[2]);
}

Q reference(const Tri& tri, int i, int j, int w, int h, const Q& n, const Q& f, bool signed_range) {
  const Q sx = Q(2 * i + 1 - w, w), sy = Q(h - 2 * j - 1, h);
  Q u[3], v[3], nn[3];
  for (int k = 0; k < 3; ++k) u[k] = tri[1][k] - tri[0][k], v[k] = tri[2][k] - tri[0][k];
  nn[0] = u[1] * v[2] - u[2] * v[1], nn[1] = u[2] * v[0] - u[0] * v[2], nn[2] = u[0] * v[1] - u[1] * v[0];
  const Q d = (nn[0] * tri[0][0] + nn[1] * tri[0][1] + nn[2] * tri[0][2]) / (nn[0] * sx + nn[1] * sy - nn[2]);
  const Q hyperbolic = f * (d - n) / (d * (f - n));
  if (!signed_range) return hyperbolic;
  const Q ndc = (f + n) / (f - n) - 2 * f * n / ((f - n) * d);
  return ndc / 2 + Q(1, 2);
}

LlvmpipeTriangleDepth<ExactKernel> model(const ExactKernel& e, const Tri& t, DepthEncoding enc, const Q& n, const Q& f, int w, int h) {
  const RasterDepth<Q> range{enc, n, f};
  const auto row = depth_row(e, enc, n, f);
  const RasterCamera<Q> cam{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, -1}, Q(1), Q(1), w, h};
  auto p = [](const std::array<Q, 3>& a) { return Point3<Q>{a[0], a[1], a[2]}; };
  return LlvmpipeTriangleDepth<ExactKernel>(e, row, range, cam, p(t[0]), p(t[1]), p(t[2]));
}

TEST(LlvmpipeDepth, ExactArithmeticGivesThePlanesWindowDepthAtEveryCentreOfAClippedTriangle) {
  const ExactKernel e;
  const int w = 12, h = 10;
  const Q n(1, 2), f(1000);
  // Larger than the view volume on three sides (clipped into a fan of pieces), tilted in x
  // and y so that a wrong clip vertex moves the plane of its piece.
  const Tri tri{{{Q(-9), Q(-7), Q(-3)}, {Q(11), Q(-6), Q(-5)}, {Q(1), Q(13), Q(-4)}}};
  for (const DepthEncoding enc : {DepthEncoding::hyperbolic_signed, DepthEncoding::hyperbolic}) {
    const auto m = model(e, tri, enc, n, f, w, h);
    int checked = 0;
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i) {
        const auto z = m.at(static_cast<std::size_t>(i), static_cast<std::size_t>(j), Q(0), Q(0));
        ASSERT_TRUE(z.has_value()) << "pixel " << i << ", " << j << " is inside the triangle";
        EXPECT_EQ(*z, reference(tri, i, j, w, h, n, f, enc == DepthEncoding::hyperbolic_signed)) << "pixel " << i << ", " << j;
        ++checked;
      }
    EXPECT_EQ(checked, w * h);
  }
}

TEST(LlvmpipeDepth, TheNearPlaneCutsWhereTheDistanceIsTheNearDistanceInBothDepthRanges) {
  const ExactKernel e;
  const int w = 16, h = 16;
  const Q n(1, 2), f(100);
  // Steep in depth: from 0.2 to 5 in front of the eye, so the near plane (D = 1/2) crosses
  // the picture; a centre sees the plane where its distance is at least n.
  const Tri tri{{{Q(-1, 5), Q(-1, 5), Q(-1, 5)}, {Q(40), Q(-40), Q(-40)}, {Q(0), Q(50), Q(-5)}}};
  for (const DepthEncoding enc : {DepthEncoding::hyperbolic_signed, DepthEncoding::hyperbolic}) {
    const auto m = model(e, tri, enc, n, f, w, h);
    int cut = 0, seen = 0;
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i) {
        const Q d = distance(tri, i, j, w, h);
        const auto z = m.at(static_cast<std::size_t>(i), static_cast<std::size_t>(j), Q(0), Q(0));
        if (d <= 0 || d >= f) continue;  // outside the triangle's slab of the view: not this test's subject
        if (d < n) {
          EXPECT_FALSE(z.has_value()) << "pixel " << i << ", " << j << " sees the plane nearer than the near plane";
          ++cut;
        } else if (d > n && z) {
          EXPECT_EQ(*z, reference(tri, i, j, w, h, n, f, enc == DepthEncoding::hyperbolic_signed)) << "pixel " << i << ", " << j;
          ++seen;
        }
      }
    EXPECT_GT(cut, 0) << to_string(enc);
    EXPECT_GT(seen, 0) << to_string(enc);
  }
}

TEST(LlvmpipeDepth, ATriangleBehindTheEyeOrBeyondTheFarPlaneHasNoDepthAnywhere) {
  const ExactKernel e;
  const Q n(1, 2), f(100);
  const Tri behind{{{Q(-9), Q(-7), Q(3)}, {Q(11), Q(-6), Q(5)}, {Q(1), Q(13), Q(4)}}};
  const Tri beyond{{{Q(-900), Q(-700), Q(-300)}, {Q(1100), Q(-600), Q(-500)}, {Q(100), Q(1300), Q(-400)}}};
  for (const Tri& t : {behind, beyond}) {
    const auto m = model(e, t, DepthEncoding::hyperbolic_signed, n, f, 4, 4);
    for (std::size_t j = 0; j < 4; ++j)
      for (std::size_t i = 0; i < 4; ++i) EXPECT_FALSE(m.at(i, j, Q(0), Q(0)).has_value());
  }
}

TEST(LlvmpipeDepth, RefusesEncodingsThatAreNotAProjectionsDepth) {
  const ExactKernel e;
  const Tri tri{{{Q(-9), Q(-7), Q(-3)}, {Q(11), Q(-6), Q(-5)}, {Q(1), Q(13), Q(-4)}}};
  for (const DepthEncoding enc : {DepthEncoding::linear, DepthEncoding::linear_complementary, DepthEncoding::w}) {
    try {
      model(e, tri, enc, Q(1, 2), Q(100), 4, 4);
      ADD_FAILURE() << "accepted " << to_string(enc);
    } catch (const Error& err) {
      EXPECT_EQ(err.code(), ErrorCode::bad_argument);
    }
  }
}

}  // namespace
}  // namespace sightline
