// geom/coverage/abuffer.hpp, csaa.hpp and alpha_to_coverage.hpp: hand-derived resolves.
#include <gtest/gtest.h>

#include <cstdint>
#include <numeric>
#include <vector>

#include <sightline/geom/coverage/abuffer.hpp>
#include <sightline/geom/coverage/alpha_to_coverage.hpp>
#include <sightline/geom/coverage/csaa.hpp>
#include <sightline/geom/coverage/sample_coverage.hpp>
#include <sightline/geom/kernel/kernels.hpp>

#include "coverage_test_support.hpp"

namespace {

using namespace sightline;
using Q = mpq_class;
using P2 = Point2<Q>;
using covtest::frac;

std::uint32_t bits(const std::vector<P2>& poly, const SamplePattern& p) {
  const auto m = sample_coverage(ExactKernel{}, poly, P2{0, 0}, p).mask;
  std::uint32_t b = 0;
  for (std::size_t s = 0; s < m.size(); ++s) b |= m[s] ? (1u << s) : 0u;
  return b;
}

TEST(Abuffer, SharedEdgeFragmentsResolveToTheUnion) {
  const auto p = sample_patterns::abuffer();
  const std::vector<P2> below{{0, 0}, {1, 0}, {1, 1}}, above{{0, 0}, {1, 1}, {0, 1}};
  const std::uint32_t a = bits(below, p), b = bits(above, p);
  EXPECT_EQ(a & b, 0u);  // the fill rule: disjoint masks
  const auto r = abuffer_resolve(ExactKernel{}, std::vector<AbufferFragment<Q>>{{a, Q(1)}, {b, Q(1)}});
  EXPECT_EQ(r.coverage, 1);
  EXPECT_EQ(r.colour, 1);
}

TEST(Abuffer, FrontFragmentsHideTheSubpixelsBehindThem) {
  // Front: the left half (columns 0-3), colour 1; behind: the whole pixel, colour 1/2.
  std::uint32_t left = 0;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) left |= 1u << (8 * r + c);
  const auto px = abuffer_resolve(ExactKernel{}, std::vector<AbufferFragment<Q>>{{left, Q(1)}, {0xffffffffu, frac(1, 2)}});
  EXPECT_EQ(px.coverage, 1);
  EXPECT_EQ(px.colour, frac(3, 4));  // 16/32 · 1 + 16/32 · 1/2
  // Alone, the half fragment covers 16/32.
  EXPECT_EQ(abuffer_resolve(ExactKernel{}, std::vector<AbufferFragment<Q>>{{left, Q(1)}}).coverage, frac(1, 2));
}

TEST(Csaa, FourFragmentsFitFiveLoseCoverage) {
  // Four fragments of 4 samples each: every sample kept.
  const std::vector<std::uint16_t> four{0x000f, 0x00f0, 0x0f00, 0xf000};
  EXPECT_EQ(csaa_resolve(four).covered(), 0xffff);
  EXPECT_EQ(csaa_resolve(four).evictions, 0u);
  // Five fragments (3, 3, 3, 3, 4 samples): the fifth covers more than the least-covered
  // slot, evicts it, and that slot's 3 samples show the background.
  const std::vector<std::uint16_t> five{0x0007, 0x0038, 0x01c0, 0x0e00, 0xf000};
  const auto p = csaa_resolve(five);
  EXPECT_EQ(p.evictions, 1u);
  EXPECT_EQ(std::popcount(p.covered()), 13);
  // A fifth fragment with fewer samples than every slot is dropped.
  const std::vector<std::uint16_t> small{0x000f, 0x00f0, 0x0f00, 0x7000, 0x8000};
  const auto q = csaa_resolve(small);
  EXPECT_EQ(q.dropped, 1u);
  EXPECT_EQ(std::popcount(q.covered()), 15);
  // A fragment that takes over all of a slot's samples reuses that slot: no loss.
  const std::vector<std::uint16_t> overwrite{0x000f, 0x00f0, 0x0f00, 0xf000, 0x000f};
  EXPECT_EQ(csaa_resolve(overwrite).covered(), 0xffff);
}

TEST(AlphaToCoverage, CorrelatedMasksUnderestimateOver) {
  std::vector<std::size_t> order(16);
  std::iota(order.begin(), order.end(), 0);
  const auto half = alpha_to_coverage(ExactKernel{}, frac(1, 2), order);
  EXPECT_EQ(half.covered, 8u);
  // The same order for both fragments: the union is the same 8 samples, 1/2 (OVER: 3/4).
  std::size_t both = 0;
  for (std::size_t s = 0; s < 16; ++s) both += half.mask[s] || half.mask[s];
  EXPECT_EQ(both, 8u);
  // Complementary orders (the reversed order): the union is all 16.
  std::vector<std::size_t> reversed(order.rbegin(), order.rend());
  const auto other = alpha_to_coverage(ExactKernel{}, frac(1, 2), reversed);
  std::size_t u = 0;
  for (std::size_t s = 0; s < 16; ++s) u += half.mask[s] || other.mask[s];
  EXPECT_EQ(u, 16u);
  // Rounding: round(16 α), ties up.
  EXPECT_EQ(alpha_to_coverage(ExactKernel{}, frac(1, 32), order).covered, 1u);
  EXPECT_EQ(alpha_to_coverage(ExactKernel{}, frac(1, 33), order).covered, 0u);
  EXPECT_EQ(alpha_to_coverage(ExactKernel{}, Q(1), order).covered, 16u);
  EXPECT_EQ(alpha_to_coverage(ExactKernel{}, Q(0), order).covered, 0u);
  EXPECT_THROW(alpha_to_coverage(ExactKernel{}, frac(3, 2), order), Error);
}

}  // namespace
