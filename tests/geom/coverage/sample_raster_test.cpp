// geom/coverage/sample_raster.hpp: every mask equals covers_sample's per-sample crossing
// test (sample_coverage.hpp, one sample at a time, no scanline) on every pattern, for
// jittered meshes whose vertices lie on sample positions and pixel corners (so samples sit
// on shared edges and vertices), for a region with a hole, and the fill rule tiles: every
// sample inside the mesh's rectangle is covered by exactly one triangle, none outside.
#include <gtest/gtest.h>

#include <map>
#include <utility>
#include <vector>

#include <sightline/fuzz/rng.hpp>
#include <sightline/geom/coverage/sample_raster.hpp>
#include <sightline/geom/kernel/kernels.hpp>

#include "coverage_test_support.hpp"

namespace {

using namespace sightline;
using Q = mpq_class;
using P2 = Point2<Q>;
using covtest::frac;
using covtest::jittered_mesh;

std::vector<SamplePattern> patterns() {
  return {sample_patterns::grid(1),     sample_patterns::grid(4),     sample_patterns::rotated_grid(4), sample_patterns::standard(2),
          sample_patterns::standard(8), sample_patterns::standard(16), sample_patterns::abuffer(),       sample_patterns::grid(16)};
}

// The reference: covers_sample for every sample of every pixel, rings combined even-odd.
SampleMaskBits reference_mask(const std::vector<std::vector<P2>>& rings, int x, int y, const SamplePattern& pattern) {
  const ExactKernel k;
  SampleMaskBits m;
  const auto samples = sample_points(k, P2{Q(x), Q(y)}, pattern);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    bool in = false;
    for (const auto& ring : rings) in ^= covers_sample(k, ring, samples[i]);
    m[i] = in;
  }
  return m;
}

void expect_matches_reference(const std::vector<std::vector<P2>>& rings, int w, int h, const SamplePattern& pattern) {
  const ExactKernel k;
  const auto integers = coverage_integers(k, std::max(w, h));
  std::map<std::pair<int, int>, SampleMaskBits> got;
  for_each_region_sample_mask(k, rings, w, h, pattern, integers, [&](int x, int y, const SampleMaskBits& m) { got[{x, y}] = m; });
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const SampleMaskBits have = got.count(std::pair{x, y}) ? got[std::pair{x, y}] : SampleMaskBits{};
      ASSERT_EQ(have, reference_mask(rings, x, y, pattern)) << pattern.name << " pixel " << x << "," << y;
    }
}

TEST(SampleRaster, MasksEqualThePerSampleCrossingTest) {
  Rng rng(5);
  // Denominator 16: vertices on the standard patterns' sixteenths, the grids' and the
  // A-buffer's centres, and on pixel corners.
  for (const auto& pattern : patterns()) {
    const auto tris = jittered_mesh(rng, 3, 3, 1, 2, 16);
    for (const auto& t : tris) expect_matches_reference({t}, 12, 12, pattern);
  }
}

TEST(SampleRaster, AHoleAndRingsOutsideThePicture) {
  const std::vector<P2> outer{{frac(-3, 2), frac(1, 2)}, {frac(19, 2), 0}, {9, frac(33, 4)}, {frac(1, 16), 9}};
  const std::vector<P2> hole{{frac(5, 2), frac(3, 2)}, {frac(9, 4), frac(11, 2)}, {frac(23, 4), frac(9, 2)}};
  for (const auto& pattern : patterns()) expect_matches_reference({outer, hole}, 8, 7, pattern);
}

TEST(SampleRaster, SharedEdgesGiveEverySampleToOneTriangle) {
  Rng rng(11);
  const ExactKernel k;
  const int w = 14, h = 14;
  const auto integers = coverage_integers(k, w);
  for (const auto& pattern : patterns()) {
    const auto tris = jittered_mesh(rng, 4, 3, 1, 1, 16);  // the rectangle [1, 13]²
    std::map<std::pair<int, int>, std::vector<int>> hits;
    for (const auto& t : tris)
      for_each_region_sample_mask(k, {t}, w, h, pattern, integers, [&](int x, int y, const SampleMaskBits& m) {
        auto& v = hits[{x, y}];
        v.resize(pattern.size());
        for (std::size_t i = 0; i < pattern.size(); ++i) v[i] += m[i];
      });
    // The fill rule's half-open rectangle: a sample on its left or top side x = 1, y = 13
    // belongs to the (absent) neighbour, one on its right or bottom side to the mesh.
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (std::size_t i = 0; i < pattern.size(); ++i) {
          const Q sx = x + frac(pattern.positions[i][0], pattern.denominator), sy = y + frac(pattern.positions[i][1], pattern.denominator);
          const int want = sx > 1 && sx <= 13 && sy >= 1 && sy < 13;
          const auto it = hits.find({x, y});
          const int covered = it == hits.end() ? 0 : it->second.at(i);
          ASSERT_EQ(covered, want) << pattern.name << " " << x << "," << y << " sample " << i;
        }
  }
}

TEST(SampleRaster, Errors) {
  const ExactKernel k;
  const auto integers = coverage_integers(k, 4);
  SamplePattern outside{"outside", 4, {{4, 1}}};
  try {
    for_each_region_sample_mask(k, {{{0, 0}, {1, 0}, {0, 1}}}, 4, 4, outside, integers, [](int, int, const SampleMaskBits&) {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::bad_argument);
  }
}

}  // namespace
