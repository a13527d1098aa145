// fuzz/generators.hpp: every coordinate is a float, degenerate families are exactly
// degenerate, near-degenerate ones are close to it, and the draws are reproducible.
#include <gtest/gtest.h>

#include <sightline/fuzz/generators.hpp>
#include <sightline/geom/kernel/kernels.hpp>

namespace sightline {
namespace {

Point2<mpq_class> q2(const Point2<double>& p) { return {mpq_class(p.x), mpq_class(p.y)}; }
Point3<mpq_class> q3(const Point3<double>& p) { return {mpq_class(p.x), mpq_class(p.y), mpq_class(p.z)}; }

TEST(Generators, EveryCoordinateIsAFloat) {
  Rng rng(1);
  for (auto family : {gen::Family::random, gen::Family::degenerate, gen::Family::near_degenerate})
    for (int i = 0; i < 20000; ++i) {
      for (const auto& p : gen::points2(rng, family)) ASSERT_TRUE(gen::is_float(p.x) && gen::is_float(p.y));
      for (const auto& p : gen::points3(rng, family)) ASSERT_TRUE(gen::is_float(p.x) && gen::is_float(p.y) && gen::is_float(p.z));
    }
}

TEST(Generators, DegenerateIsExactlyDegenerate) {
  Rng rng(2);
  const ExactKernel exact;
  for (int i = 0; i < 20000; ++i) {
    const auto t = gen::collinear_2d(rng);
    ASSERT_EQ(exact.orient2d(q2(t[0]), q2(t[1]), q2(t[2])), Sign::zero);
    const auto c = gen::coplanar_3d(rng);
    ASSERT_EQ(exact.orient3d(q3(c[0]), q3(c[1]), q3(c[2]), q3(c[3])), Sign::zero);
  }
}

TEST(Generators, NearDegenerateIsMostlyNotDegenerateButClose) {
  Rng rng(3);
  const ExactKernel exact;
  int nonzero = 0;
  for (int i = 0; i < 20000; ++i) {
    const auto t = gen::nearly_collinear_2d(rng);
    nonzero += exact.orient2d(q2(t[0]), q2(t[1]), q2(t[2])) != Sign::zero;
  }
  EXPECT_GT(nonzero, 15000);  // a 1-4 ulp move leaves the line almost always
}

TEST(Generators, ScaledFamiliesSpanTheExponentRange) {
  Rng rng(4);
  int lo = 0, hi = 0;
  for (int i = 0; i < 20000; ++i) {
    const auto t = gen::points2(rng, gen::Family::degenerate);
    for (const auto& p : t)
      for (double c : {p.x, p.y})
        if (c != 0) lo = std::min(lo, std::ilogb(c)), hi = std::max(hi, std::ilogb(c));
  }
  EXPECT_LT(lo, -70);
  EXPECT_GT(hi, 70);
}

TEST(Generators, SameSeedSameCase) {
  Rng a = Rng::for_case(9, 1, 12345), b = Rng::for_case(9, 1, 12345), c = Rng::for_case(9, 1, 12346);
  const auto x = gen::points3(a, gen::Family::near_degenerate), y = gen::points3(b, gen::Family::near_degenerate);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(x[i].x == y[i].x && x[i].y == y[i].y && x[i].z == y[i].z);
  EXPECT_NE(a(), c());
}

TEST(Generators, FloatUlpsMovesByUlps) {
  EXPECT_EQ(gen::float_ulps(1.0, 1), static_cast<double>(std::nextafter(1.0f, 2.0f)));
  EXPECT_EQ(gen::float_ulps(1.0, -2), static_cast<double>(std::nextafter(std::nextafter(1.0f, 0.0f), 0.0f)));
  EXPECT_EQ(gen::float_ulps(0.5, 0), 0.5);
}

}  // namespace
}  // namespace sightline
