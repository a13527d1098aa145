// geom/coverage/composite.hpp: Exercise 36.7 with exact numbers. Two fragments of one
// colour sharing an edge, their coverages computed by pixel_coverage, composited with OVER:
// hand-derived values 1 − t(1 − t) (3/4 for two halves), where the union covers 1.
#include <gtest/gtest.h>

#include <vector>

#include <sightline/geom/coverage/composite.hpp>
#include <sightline/geom/coverage/pixel_coverage.hpp>
#include <sightline/geom/kernel/kernels.hpp>

#include "coverage_test_support.hpp"

namespace {

using namespace sightline;
using Q = mpq_class;
using P2 = Point2<Q>;
using covtest::frac;

Q cov(const std::vector<P2>& p) { return pixel_coverage(ExactKernel{}, p, P2{0, 0}).coverage; }

TEST(CompositeOver, TwoHalvesOfOneColourGiveThreeQuarters) {
  const std::vector<P2> below{{0, 0}, {1, 0}, {1, 1}}, above{{0, 0}, {1, 1}, {0, 1}};
  const auto r = composite_over(ExactKernel{}, {cov(below), cov(above)});
  EXPECT_EQ(r.alpha, frac(3, 4));  // 1/2 + 1/2 · (1 − 1/2)
  EXPECT_EQ(r.sum, 1);             // what the union covers
  // Either order: OVER's coverage is 1 − Π(1 − a).
  EXPECT_EQ(composite_over(ExactKernel{}, {cov(above), cov(below)}).alpha, frac(3, 4));
}

TEST(CompositeOver, AVerticalSharedEdgeLeaksTTimesOneMinusT) {
  // The shared edge x = 1/3: coverages 1/3 and 2/3, OVER 1/3 + 2/3 · 2/3 = 7/9 (leak 2/9).
  const Q x = frac(1, 3);
  const std::vector<P2> left{{0, 0}, {x, 0}, {x, 1}, {0, 1}}, right{{x, 0}, {1, 0}, {1, 1}, {x, 1}};
  EXPECT_EQ(composite_over(ExactKernel{}, {cov(left), cov(right)}).alpha, frac(7, 9));
  // x = 1/4: 1/4 + 3/4 · 3/4 = 13/16.
  const Q y = frac(1, 4);
  EXPECT_EQ(composite_over(ExactKernel{}, {cov({{0, 0}, {y, 0}, {y, 1}, {0, 1}}), cov({{y, 0}, {1, 0}, {1, 1}, {y, 1}})}).alpha, frac(13, 16));
  // Three strips of 1/3: 1 − (2/3)³ = 19/27.
  EXPECT_EQ(composite_over(ExactKernel{}, {frac(1, 3), frac(1, 3), frac(1, 3)}).alpha, frac(19, 27));
}

TEST(CompositeOver, ANonOverlappingFragmentAloneIsExact) {
  EXPECT_EQ(composite_over(ExactKernel{}, {frac(2, 5)}).alpha, frac(2, 5));
  EXPECT_EQ(composite_over(ExactKernel{}, {}).alpha, 0);
  EXPECT_EQ(composite_over(ExactKernel{}, {Q(1), frac(1, 2)}).alpha, 1);
}

}  // namespace
