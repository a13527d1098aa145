// geom/coverage/sample_patterns.hpp and sample_coverage.hpp: the standard patterns' published
// positions, the rotated grid's one-sample-per-row-and-column property, and the fill rule:
// in a mesh every sample (on shared edges and vertices included) is covered by exactly one
// polygon, judged by counting over the mesh, and a sample strictly inside or outside is
// decided like the exact point-in-polygon answer computed independently (barycentric signs).
#include <gtest/gtest.h>

#include <set>
#include <vector>

#include <sightline/fuzz/rng.hpp>
#include <sightline/geom/coverage/sample_coverage.hpp>
#include <sightline/geom/kernel/kernels.hpp>

#include "coverage_test_support.hpp"

namespace {

using namespace sightline;
using Q = mpq_class;
using P2 = Point2<Q>;
using covtest::frac;

TEST(SamplePatterns, StandardPositionsAreTheVulkanTable) {
  // Vulkan's standard sample locations (Multisampling chapter), in sixteenths.
  const auto s8 = sample_patterns::standard(8);
  ASSERT_EQ(s8.size(), 8u);
  EXPECT_EQ(s8.positions[0], (std::array<int, 2>{9, 5}));     // (0.5625, 0.3125)
  EXPECT_EQ(s8.positions[7], (std::array<int, 2>{15, 1}));    // (0.9375, 0.0625)
  const auto s4 = sample_patterns::standard(4);
  EXPECT_EQ(s4.positions[0], (std::array<int, 2>{6, 2}));     // (0.375, 0.125)
  const auto s16 = sample_patterns::standard(16);
  EXPECT_EQ(s16.positions[12], (std::array<int, 2>{0, 8}));   // (0.0, 0.5)
  EXPECT_EQ(s16.positions[15], (std::array<int, 2>{1, 0}));   // (0.0625, 0.0)
  for (int n : {1, 2, 4, 8, 16}) {
    const auto p = sample_patterns::standard(n);
    std::set<std::array<int, 2>> distinct(p.positions.begin(), p.positions.end());
    EXPECT_EQ(distinct.size(), static_cast<std::size_t>(n));
    for (const auto& q : p.positions) EXPECT_TRUE(q[0] >= 0 && q[0] < 16 && q[1] >= 0 && q[1] < 16);
  }
  EXPECT_THROW(sample_patterns::standard(3), Error);
}

TEST(SamplePatterns, RotatedGridHasOneSamplePerRowAndColumn) {
  for (int m : {2, 3, 4}) {
    const auto p = sample_patterns::rotated_grid(m);
    std::set<int> xs, ys;
    for (const auto& q : p.positions) xs.insert(q[0]), ys.insert(q[1]);
    EXPECT_EQ(xs.size(), static_cast<std::size_t>(m * m)) << m;
    EXPECT_EQ(ys.size(), static_cast<std::size_t>(m * m)) << m;
    // A rotated grid, not a diagonal: some samples off the main diagonal.
    bool off_diagonal = false;
    for (const auto& q : p.positions) off_diagonal = off_diagonal || q[0] != q[1];
    EXPECT_TRUE(off_diagonal);
  }
  const auto g = sample_patterns::grid(4);
  std::set<int> xs;
  for (const auto& q : g.positions) xs.insert(q[0]);
  EXPECT_EQ(xs.size(), 4u);
  EXPECT_EQ(sample_patterns::abuffer().size(), 32u);
}

std::size_t covered(const std::vector<P2>& poly, long x, long y, const SamplePattern& p) {
  return sample_coverage(ExactKernel{}, poly, P2{Q(x), Q(y)}, p).covered;
}

TEST(SampleCoverage, KnownMasks) {
  const auto g4 = sample_patterns::grid(4);
  // Half the pixel below the diagonal: samples strictly below y = x (6 of the 16), plus
  // the 4 on the diagonal, which belong to the polygon on their left (above it) — not this one.
  EXPECT_EQ(covered({{0, 0}, {1, 0}, {1, 1}}, 0, 0, g4), 6u);
  EXPECT_EQ(covered({{0, 0}, {1, 1}, {0, 1}}, 0, 0, g4), 10u);
  // Both orientations give the same mask.
  EXPECT_EQ(covered({{0, 0}, {1, 1}, {1, 0}}, 0, 0, g4), 6u);
  // The whole pixel.
  EXPECT_EQ(covered({{-1, -1}, {2, -1}, {2, 2}, {-1, 2}}, 0, 0, g4), 16u);
  // A shared horizontal edge through the row of samples y = 3/8 gives that row to the
  // polygon above (the half-open rule a.y <= s.y < b.y), a shared vertical edge through the
  // column x = 5/8 to the polygon on the left.
  EXPECT_EQ(covered({{-1, -1}, {2, -1}, {2, frac(3, 8)}, {-1, frac(3, 8)}}, 0, 0, g4), 4u);
  EXPECT_EQ(covered({{-1, frac(3, 8)}, {2, frac(3, 8)}, {2, 2}, {-1, 2}}, 0, 0, g4), 12u);
  EXPECT_EQ(covered({{-1, -1}, {frac(5, 8), -1}, {frac(5, 8), 2}, {-1, 2}}, 0, 0, g4), 12u);
  EXPECT_EQ(covered({{frac(5, 8), -1}, {2, -1}, {2, 2}, {frac(5, 8), 2}}, 0, 0, g4), 4u);
}

// A mesh of triangles on a 1/8 lattice (so that its edges and vertices pass through grid
// samples), split along both diagonals, horizontals and verticals: the number of triangles
// covering each sample must be exactly 1 inside the mesh.
TEST(SampleCoverage, EverySampleOfAMeshIsCoveredOnce) {
  Rng rng(5);
  const auto pattern = sample_patterns::grid(4);  // samples at odd eighths
  for (int trial = 0; trial < 20; ++trial) {
    // A 4 × 4 lattice of cells of side 1/8 * k with a random diagonal in each, offset so
    // that lattice lines meet samples.
    const long k = rng.uniform_int(1, 3);
    const Q step = frac(k, 8), origin = frac(static_cast<long>(rng.uniform_int(-8, 0)) * 2 + 1, 8);
    std::vector<std::vector<P2>> mesh;
    for (int i = 0; i < 12; ++i)
      for (int j = 0; j < 12; ++j) {
        const P2 a{origin + i * step, origin + j * step}, b{origin + (i + 1) * step, origin + j * step},
            c{origin + (i + 1) * step, origin + (j + 1) * step}, d{origin + i * step, origin + (j + 1) * step};
        if (rng.coin()) {
          mesh.push_back({a, b, c});
          mesh.push_back(rng.coin() ? std::vector<P2>{a, c, d} : std::vector<P2>{d, c, a});
        } else {
          mesh.push_back({a, b, d});
          mesh.push_back({b, c, d});
        }
      }
    const Q hi = origin + 12 * step;
    for (long x = -1; x <= 1; ++x)
      for (long y = -1; y <= 1; ++y) {
        const auto pts = sample_points(ExactKernel{}, P2{Q(x), Q(y)}, pattern);
        std::vector<int> count(pts.size(), 0);
        for (const auto& t : mesh) {
          const auto m = sample_coverage(ExactKernel{}, t, P2{Q(x), Q(y)}, pattern).mask;
          for (std::size_t s = 0; s < m.size(); ++s) count[s] += m[s];
        }
        for (std::size_t s = 0; s < pts.size(); ++s) {
          const bool strictly_inside = pts[s].x > origin && pts[s].x < hi && pts[s].y > origin && pts[s].y < hi;
          const bool outside = pts[s].x < origin || pts[s].x > hi || pts[s].y < origin || pts[s].y > hi;
          if (strictly_inside) {
            ASSERT_EQ(count[s], 1) << "trial " << trial << " sample " << s << " pixel " << x << "," << y;
          }
          if (outside) {
            ASSERT_EQ(count[s], 0);
          }
          ASSERT_LE(count[s], 1);
        }
      }
  }
}

// Off the edges the mask is the exact point-in-triangle answer (barycentric signs computed
// here with rationals, independently of the crossing test).
TEST(SampleCoverage, StrictlyInsideAndOutsideSamplesMatchBarycentricSigns) {
  Rng rng(7);
  const auto pattern = sample_patterns::standard(16);
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<P2> t;
    for (int i = 0; i < 3; ++i) t.push_back({frac(rng.uniform_int(-40, 56), 16), frac(rng.uniform_int(-40, 56), 16)});
    auto det = [](const P2& a, const P2& b, const P2& c) { return Q((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)); };
    const Q area = det(t[0], t[1], t[2]);
    if (area == 0) continue;
    const auto pts = sample_points(ExactKernel{}, P2{0, 0}, pattern);
    const auto m = sample_coverage(ExactKernel{}, t, P2{0, 0}, pattern).mask;
    for (std::size_t s = 0; s < pts.size(); ++s) {
      const int s0 = sgn(det(t[0], t[1], pts[s])) * sgn(area), s1 = sgn(det(t[1], t[2], pts[s])) * sgn(area), s2 = sgn(det(t[2], t[0], pts[s])) * sgn(area);
      if (s0 > 0 && s1 > 0 && s2 > 0) {
        ASSERT_TRUE(m[s]) << trial;
      }
      if (s0 < 0 || s1 < 0 || s2 < 0) {
        ASSERT_FALSE(m[s]) << trial;
      }
    }
  }
}

}  // namespace
