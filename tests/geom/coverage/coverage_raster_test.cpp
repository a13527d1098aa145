// geom/coverage/coverage_raster.hpp: every region's area in every pixel of the picture
// equals the independent exact integral of coverage_test_support.hpp (Green's theorem, no
// clipping), under the exact kernel; a flat-coloured mesh of jittered triangles (every
// interior edge shared, every interior vertex shared by six triangles) has no seam: every
// pixel inside its outline gets exactly its colour; a region with a hole; only the
// regions' boxes are visited; the rounded kernels measured against exact.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <utility>
#include <vector>

#include <sightline/fuzz/rng.hpp>
#include <sightline/geom/coverage/composite.hpp>
#include <sightline/geom/coverage/coverage_raster.hpp>
#include <sightline/geom/kernel/kernels.hpp>

#include "coverage_test_support.hpp"

namespace {

using namespace sightline;
using Q = mpq_class;
using P2 = Point2<Q>;
using covtest::frac;
using covtest::jittered_mesh;
using covtest::reference_signed;

TEST(CoverageRaster, EveryPixelOfEveryRegionMatchesTheIndependentIntegral) {
  Rng rng(1818);
  const int w = 23, h = 19;
  const auto tris = jittered_mesh(rng, 5, 3, 2, 1, 64);
  const ExactKernel k;
  const auto integers = coverage_integers(k, std::max(w, h));
  std::size_t nonzero = 0;
  for (const auto& t : tris) {
    std::map<std::pair<int, int>, Q> got;
    for_each_region_pixel(k, {t}, w, h, integers, [&](int x, int y, const Q& a) { EXPECT_TRUE(got.emplace(std::pair{x, y}, a).second); });
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const Q want = abs(reference_signed(t, Q(x), Q(y)));
        const auto it = got.find({x, y});
        ASSERT_EQ(it == got.end() ? Q(0) : it->second, want) << "pixel " << x << "," << y;
        nonzero += want != 0;
      }
  }
  EXPECT_GT(nonzero, 150u);
}

// Regions partly outside the picture are clipped to it; a clockwise region counts positively.
TEST(CoverageRaster, RegionsCrossingThePictureEdgeAndEitherOrientation) {
  const ExactKernel k;
  const int w = 6, h = 5;
  const auto integers = coverage_integers(k, 6);
  const std::vector<P2> tri{{frac(-7, 3), frac(-1, 2)}, {frac(15, 2), frac(3, 4)}, {frac(1, 5), frac(31, 4)}};
  for (const auto& ring : {tri, std::vector<P2>{tri.rbegin(), tri.rend()}}) {
    Q total = 0;
    for_each_region_pixel(k, {ring}, w, h, integers, [&](int x, int y, const Q& a) {
      ASSERT_TRUE(x >= 0 && x < w && y >= 0 && y < h);
      EXPECT_EQ(a, abs(reference_signed(ring, Q(x), Q(y))));
      total += a;
    });
    Q want = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) want += abs(reference_signed(ring, Q(x), Q(y)));
    EXPECT_EQ(total, want);
    EXPECT_GT(total, 0);
  }
}

TEST(CoverageRaster, AHoleIsSubtracted) {
  const ExactKernel k;
  // The square [1, 7]² counter-clockwise with the clockwise triangular hole inside.
  const std::vector<P2> outer{{1, 1}, {7, 1}, {7, 7}, {1, 7}};
  const std::vector<P2> hole{{frac(5, 2), frac(3, 2)}, {frac(9, 4), frac(11, 2)}, {frac(23, 4), frac(9, 2)}};
  ASSERT_LT(twice_signed_area(k, hole), 0);
  const auto integers = coverage_integers(k, 8);
  std::map<std::pair<int, int>, Q> got;
  for_each_region_pixel(k, {outer, hole}, 8, 8, integers, [&](int x, int y, const Q& a) { got[{x, y}] = a; });
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      const Q want = reference_signed(outer, Q(x), Q(y)) + reference_signed(hole, Q(x), Q(y));
      const Q have = got.count(std::pair{x, y}) ? got[std::pair{x, y}] : Q(0);
      EXPECT_EQ(have, want) << x << "," << y;
    }
}

// The seam test: one colour on a triangulated rectangle, every interior vertex jittered
// and shared by six triangles, so almost every pixel inside is cut by shared edges.
TEST(CoverageRaster, AFlatColouredMeshHasNoSeam) {
  Rng rng(36);
  const ExactKernel k;
  const int w = 40, h = 32;
  const long x0 = 3, y0 = 2, n = 8, s = 4;  // the rectangle [3, 35] × [2, 34] ∩ picture
  const Q colour = frac(3, 7), background = 1;
  std::vector<CoverageRegion<Q, 1>> regions;
  for (auto& t : jittered_mesh(rng, n, s, x0, y0, 1024)) regions.push_back({{t}, {colour}});
  const auto pic = rasterize_coverage(k, regions, w, h, {background});
  std::size_t inside = 0, cut = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t p = static_cast<std::size_t>(y) * w + x;
      const bool in = x >= x0 && x + 1 <= x0 + n * s && y >= y0 && y + 1 <= y0 + n * s;
      if (in) {
        ++inside;
        ASSERT_EQ(pic.covered[p], 1) << x << "," << y;
        ASSERT_EQ(pic.colour[p][0], colour) << "seam at " << x << "," << y;
      } else {
        ASSERT_EQ(pic.covered[p], 0) << x << "," << y;  // the outline is on pixel lines
        ASSERT_EQ(pic.colour[p][0], background);
      }
    }
  for (const auto& t : regions)
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const Q a = abs(reference_signed(t.rings[0], Q(x), Q(y)));
        cut += a != 0 && a != 1;
      }
  EXPECT_EQ(inside, 32u * 30u);
  EXPECT_GT(cut, 600u);  // shared edges cross most pixels inside
  // What OVER would have made of the same fragments: a seam at every cut pixel.
  std::size_t over_seams = 0;
  for (int y = y0; y < h; ++y)
    for (int x = x0; x < x0 + n * s; ++x) {
      std::vector<Q> cov;
      for (const auto& t : regions) {
        const Q a = abs(reference_signed(t.rings[0], Q(x), Q(y)));
        if (a != 0) cov.push_back(a);
      }
      over_seams += composite_over(k, cov).alpha != 1;
    }
  EXPECT_GT(over_seams, 500u);
}

TEST(CoverageRaster, APixelHalfCoveredIsTheExactBlend) {
  const ExactKernel k;
  // The triangle (0, 0), (4, 0), (0, 4): pixels on the diagonal x + y = 4 are cut in half
  // (the line through two corners), the pixel (0, 0) fully covered.
  const std::vector<CoverageRegion<Q, 2>> regions{{{{{0, 0}, {4, 0}, {0, 4}}}, {frac(1, 5), frac(2, 3)}}};
  const auto pic = rasterize_coverage(k, regions, 5, 5, {Q(1), Q(0)});
  for (int x = 0; x < 4; ++x) {
    const auto& c = pic.colour[static_cast<std::size_t>(3 - x) * 5 + x];
    EXPECT_EQ(c[0], frac(1, 5) * frac(1, 2) + frac(1, 2));  // by hand: (1/5 + 1) / 2 = 3/5
    EXPECT_EQ(c[0], frac(3, 5));
    EXPECT_EQ(c[1], frac(1, 3));
  }
  EXPECT_EQ(pic.colour[0][0], frac(1, 5));
  EXPECT_EQ(pic.colour[24][0], 1);
  EXPECT_EQ(pic.fragments, 10u);  // 6 full pixels below the diagonal, 4 halves
}

TEST(CoverageRaster, OnlyTheRegionsBoxesAreVisited) {
  const ExactKernel k;
  const std::vector<CoverageRegion<Q, 1>> regions{{{{{frac(1001, 2), frac(301, 3)}, {frac(1013, 2), frac(301, 3)}, {frac(1001, 2), frac(313, 3)}}}, {Q(0)}},
                                                   {{{{-5, -5}, {-1, -5}, {-1, -1}}}, {Q(0)}}};
  const auto pic = rasterize_coverage(k, regions, 1024, 512, {Q(1)});
  // The triangle's box is [500.5, 506.5] × [100.33, 104.33]: 7 columns, 5 rows at most; the
  // second region is outside the picture.
  EXPECT_LE(pic.pixel_visits, 35u);
  EXPECT_GT(pic.fragments, 10u);
  Q total = 0;
  for (const Q& c : pic.covered) total += c;
  EXPECT_EQ(total, 12);  // 6 × 4 / 2
}

TEST(CoverageRaster, RoundedKernelsMeasuredAgainstExact) {
  Rng rng(77);
  const int w = 64, h = 48;
  const auto tris = jittered_mesh(rng, 12, 5, 1, 1, 1 << 20);
  std::vector<CoverageRegion<Q, 1>> exact;
  for (const auto& t : tris) exact.push_back({{t}, {Q(1)}});
  const auto want = rasterize_coverage(ExactKernel{}, exact, w, h, {Q(0)});
  auto measure = [&](const auto& k) {
    using FT = typename std::decay_t<decltype(k)>::FT;
    std::vector<CoverageRegion<FT, 1>> regions;
    for (const auto& t : tris) {
      CoverageRing<FT> ring;
      for (const auto& p : t) ring.push_back({k.number(p.x), k.number(p.y)});
      regions.push_back({{ring}, {k.one()}});
    }
    const auto got = rasterize_coverage(k, regions, w, h, {k.zero()});
    double worst = 0;
    for (std::size_t p = 0; p < got.covered.size(); ++p) worst = std::max(worst, std::fabs(k.to_double(got.covered[p]) - want.covered[p].get_d()));
    return worst;
  };
  const double d = measure(DoubleKernel{}), f = measure(FloatKernel{});
  std::printf("max |covered − exact| over %d × %d pixels: double %.3g, float %.3g\n", w, h, d, f);
  EXPECT_LT(d, 1e-12);
  EXPECT_LT(f, 1e-4);
}

TEST(CoverageRaster, Errors) {
  const ExactKernel k;
  const auto integers = coverage_integers(k, 4);
  EXPECT_EQ(covtest::error_code([&] { for_each_region_pixel(k, {{{0, 0}, {1, 0}}}, 4, 4, integers, [](int, int, const Q&) {}); }), ErrorCode::wrong_arity);
  EXPECT_EQ(covtest::error_code([&] { for_each_region_pixel(k, {{{0, 0}, {1, 0}, {0, 1}}}, 8, 4, integers, [](int, int, const Q&) {}); }), ErrorCode::bad_argument);
  const std::vector<CoverageRegion<Q, 1>> big{{{{{0, 0}, {4, 0}, {0, 4}}}, {Q(0)}}};
  EXPECT_EQ(covtest::error_code([&] { rasterize_coverage(k, big, 0, 4, {Q(1)}); }), ErrorCode::bad_argument);
  EXPECT_EQ(covtest::error_code([&] { rasterize_coverage(k, big, 4, 4, {Q(1)}, {3}); }), ErrorCode::limit_exceeded);
}

}  // namespace
