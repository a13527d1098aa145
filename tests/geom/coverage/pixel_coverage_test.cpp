// geom/coverage/pixel_coverage.hpp under the exact kernel, judged by an independent exact
// computation that does not clip: Green's theorem with the integrand clamped to the pixel,
//   ∫∫_pixel w = −Σ_edges ∫_edge 1[x0 ≤ x ≤ x0 + 1] (clamp(y, y0, y0 + 1) − y0) dx,
// integrated exactly per edge (the integrand is linear between the points where the edge
// meets x = x0, x = x0 + 1, y = y0 or y = y0 + 1, so the trapezoid rule is exact there).
// Random star-shaped (simple, non-convex) polygons of both orientations, and the degenerate
// families of issue 18: edges through pixel corners, along pixel edges, slivers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <sightline/fuzz/rng.hpp>
#include <sightline/geom/coverage/pixel_coverage.hpp>
#include <sightline/geom/kernel/kernels.hpp>

#include "coverage_test_support.hpp"

namespace {

using namespace sightline;
using Q = mpq_class;
using P2 = Point2<Q>;
using covtest::frac;
using covtest::reference_signed;

Q shoelace_area(const std::vector<P2>& p) { return abs(Q(twice_signed_area(ExactKernel{}, p) / 2)); }

Q coverage(const std::vector<P2>& poly, long x, long y) { return pixel_coverage(ExactKernel{}, poly, P2{Q(x), Q(y)}).coverage; }

// A star-shaped (so simple, in general non-convex) polygon around c on a 1/den grid.
std::vector<P2> random_star(Rng& rng, int n, double cx, double cy, double rmax, long den) {
  std::vector<P2> r;
  for (int i = 0; i < n; ++i) {
    const double a = 6.283185307179586 * (i + rng.uniform(0.1, 0.9)) / n, rad = rng.uniform(0.1, rmax);
    r.push_back({frac(std::lround(den * (cx + rad * std::cos(a))), den), frac(std::lround(den * (cy + rad * std::sin(a))), den)});
  }
  return r;
}

void expect_matches_reference(const std::vector<P2>& poly, long x, long y) {
  const auto r = pixel_coverage(ExactKernel{}, poly, P2{Q(x), Q(y)});
  const Q want = reference_signed(poly, Q(x), Q(y));
  ASSERT_EQ(r.signed_coverage, want) << "pixel " << x << "," << y;
  ASSERT_EQ(r.coverage, abs(want));
  ASSERT_GE(r.coverage, 0);
  ASSERT_LE(r.coverage, 1);
}

TEST(PixelCoverage, KnownAreas) {
  // The pixel itself, both orientations: 1.
  const std::vector<P2> square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_EQ(coverage(square, 0, 0), 1);
  EXPECT_EQ(coverage({square.rbegin(), square.rend()}, 0, 0), 1);
  EXPECT_EQ(pixel_coverage(ExactKernel{}, {square.rbegin(), square.rend()}, P2{0, 0}).signed_coverage, -1);
  // The half-pixel triangle below the diagonal through two corners: 1/2.
  EXPECT_EQ(coverage({{0, 0}, {1, 0}, {1, 1}}, 0, 0), frac(1, 2));
  // A big triangle whose edge y = x + 2 passes through pixel (3, 5)'s corners (3, 5) and (4, 6).
  EXPECT_EQ(coverage({{-10, -8}, {20, -8}, {20, 22}}, 3, 5), frac(1, 2));
  // Outside, and touching only at a corner or along an edge: 0.
  EXPECT_EQ(coverage({{2, 2}, {3, 2}, {3, 3}}, 0, 0), 0);
  EXPECT_EQ(coverage({{1, 1}, {2, 1}, {2, 2}}, 0, 0), 0);
  EXPECT_EQ(coverage({{1, 0}, {2, 0}, {2, 1}, {1, 1}}, 0, 0), 0);
  // Covering the pixel entirely: 1; a polygon inside it: its own area.
  EXPECT_EQ(coverage({{-5, -5}, {7, -5}, {7, 7}, {-5, 7}}, 0, 0), 1);
  EXPECT_EQ(coverage({{frac(1, 4), frac(1, 4)}, {frac(3, 4), frac(1, 4)}, {frac(1, 4), frac(3, 4)}}, 0, 0), frac(1, 8));
  // A U shape (non-convex) entering the pixel twice: two 1/4 × 1 legs, the gap uncovered.
  const std::vector<P2> u{{0, -1}, {frac(1, 4), -1}, {frac(1, 4), frac(1, 2)}, {frac(3, 4), frac(1, 2)}, {frac(3, 4), -1},
                          {1, -1},  {1, 2},            {0, 2}};
  EXPECT_EQ(coverage(u, 0, 0), frac(3, 4));  // 1 − the notch 1/2 × 1/2
  const std::vector<P2> comb{{0, 0}, {frac(1, 4), 0}, {frac(1, 4), 2}, {frac(1, 2), 2}, {frac(1, 2), 0}, {frac(3, 4), 0}, {frac(3, 4), 3}, {0, 3}};
  EXPECT_EQ(coverage(comb, 0, 0), frac(1, 2));  // 3/4 minus the strip [1/4, 1/2] × [0, 1] is missing
}

// A vertex exactly on a pixel edge must be kept (the closed policy): a clip that drops
// on-line vertices loses the triangle (1/2, 0), (1, 1/2), (1/2, 1) against the right edge.
TEST(PixelCoverage, VerticesOnPixelEdgesAreKept) {
  EXPECT_EQ(coverage({{frac(1, 2), 0}, {1, frac(1, 2)}, {frac(1, 2), 1}}, 0, 0), frac(1, 4));
  EXPECT_EQ(coverage({{0, 0}, {1, frac(1, 2)}, {0, 1}}, 0, 0), frac(1, 2));
  EXPECT_EQ(coverage({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0, frac(1, 2)}}, 0, 0), 1);
}

TEST(PixelCoverage, RandomPolygonsMatchTheIndependentIntegral) {
  Rng rng(18);
  for (int trial = 0; trial < 400; ++trial) {
    const int n = static_cast<int>(rng.uniform_int(3, 9));
    const double radius = rng.uniform(0.3, 3), cy = rng.uniform(-1, 2), cx = rng.uniform(-1, 2);  // GCC's argument order
    auto poly = random_star(rng, n, cx, cy, radius, 64);
    if (rng.coin()) std::reverse(poly.begin(), poly.end());
    for (long x = -2; x <= 3; ++x)
      for (long y = -2; y <= 3; ++y) ASSERT_NO_FATAL_FAILURE(expect_matches_reference(poly, x, y)) << trial;
  }
}

// The pixels partition the plane: the coverages of a polygon over all pixels it meets sum
// to its shoelace area (an identity the clip cannot satisfy by accident if it loses or
// duplicates any piece along a pixel edge or corner).
TEST(PixelCoverage, CoveragesOverAllPixelsSumToTheArea) {
  Rng rng(36);
  for (int trial = 0; trial < 60; ++trial) {
    auto poly = random_star(rng, static_cast<int>(rng.uniform_int(3, 12)), 0.5, 0.5, 3.5, 4);  // a 1/4 grid: many vertices on pixel edges
    if (rng.coin()) std::reverse(poly.begin(), poly.end());
    Q sum = 0;
    for (long x = -5; x <= 5; ++x)
      for (long y = -5; y <= 5; ++y) sum += coverage(poly, x, y);
    ASSERT_EQ(sum, shoelace_area(poly)) << trial;
  }
}

// Degenerate families: edges through pixel corners, along pixel edges, and slivers.
TEST(PixelCoverage, DegenerateFamiliesMatchTheIndependentIntegral) {
  Rng rng(369);
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<P2> poly;
    const long px = rng.uniform_int(-3, 3), py = rng.uniform_int(-3, 3);
    switch (trial % 3) {
      case 0: {  // every edge on a line through two pixel corners (integer vertices, small slopes)
        for (int i = 0; i < 3; ++i) poly.push_back({Q(rng.uniform_int(-4, 4)), Q(rng.uniform_int(-4, 4))});
        break;
      }
      case 1: {  // a rectangle-like polygon with edges along pixel edge lines, plus a vertex mid-edge
        const long x0 = rng.uniform_int(-4, 1), y0 = rng.uniform_int(-4, 1), x1 = x0 + rng.uniform_int(1, 5), y1 = y0 + rng.uniform_int(1, 5);
        poly = {{Q(x0), Q(y0)}, {Q(x1), Q(y0)}, {Q(x1), frac(2 * y0 + 1, 2)}, {Q(x1), Q(y1)}, {Q(x0), Q(y1)}};
        break;
      }
      default: {  // a sliver: a long thin triangle through the pixel
        const Q w = frac(1, 1L << rng.uniform_int(4, 30));
        const long far = 1L << rng.uniform_int(2, 20);
        poly = {{Q(-far), Q(py) + frac(1, 3)}, {Q(far), Q(py) + frac(2, 3)}, {Q(far), Q(py) + frac(2, 3) + w}};
        break;
      }
    }
    if (Q(twice_signed_area(ExactKernel{}, poly)) == 0) continue;
    if (rng.coin()) std::reverse(poly.begin(), poly.end());
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy) ASSERT_NO_FATAL_FAILURE(expect_matches_reference(poly, px + dx, py + dy)) << trial;
  }
}

TEST(PixelCoverage, Errors) {
  try {
    pixel_coverage(ExactKernel{}, std::vector<P2>{{0, 0}, {1, 1}}, P2{0, 0});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::wrong_arity);
  }
  try {
    pixel_coverage(ExactKernel{}, std::vector<P2>{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, P2{0, 0}, {3});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::limit_exceeded);
  }
}

// The algorithm is generic: it runs under every kernel (the rounded ones are measured by
// the pixel_coverage op, not asserted here); on dyadic input with a small pixel it is exact.
TEST(PixelCoverage, RunsUnderEveryKernel) {
  const auto run = [](const auto& k) {
    using FT = typename std::decay_t<decltype(k)>::FT;
    std::vector<Point2<FT>> t{{k.number(0.0), k.number(0.0)}, {k.number(1.0), k.number(0.0)}, {k.number(1.0), k.number(1.0)}};
    return k.to_rational(pixel_coverage(k, t, Point2<FT>{k.zero(), k.zero()}).coverage);
  };
  EXPECT_EQ(run(FloatKernel{}), frac(1, 2));
  EXPECT_EQ(run(DoubleKernel{}), frac(1, 2));
  EXPECT_EQ(run(FilteredKernel{}), frac(1, 2));
  EXPECT_EQ(run(MpfrKernel{30}), frac(1, 2));
}

}  // namespace
