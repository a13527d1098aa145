// predicates/filtered.hpp det2_cyclic and the double kernel's edge_functions: every sign the
// filter certifies is the exact sign of its determinant (judged with GMP rationals), the
// values are the rounded ones bit for bit, and edge_functions' signs equal three det2_sign
// calls. The inputs are nearly parallel pairs (c = fl(s b), a = 3/4 c + an ulp), where the
// rounded value is mostly error and often 0 although the determinant is not: a filter that
// certified a zero value as the sign zero fails the certified-sign check (checked by
// mutation). (No error bound is needed on exact operands, see det2_cyclic's comment: with
// one, lowering it to 0 left these tests passing, as it must.)
#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cstdint>
#include <cmath>

#include <gmpxx.h>

#include <sightline/fuzz/rng.hpp>
#include <sightline/geom/kernel/double_kernel.hpp>
#include <sightline/predicates/filtered.hpp>

namespace sltest {
namespace {

using sightline::Rng;
using sightline::Sign;

Sign exact_det2(double ax, double ay, double bx, double by) {
  const mpq_class v = mpq_class(ax) * mpq_class(by) - mpq_class(ay) * mpq_class(bx);
  return sgn(v) > 0 ? Sign::positive : (sgn(v) < 0 ? Sign::negative : Sign::zero);
}

TEST(Det2Cyclic, CertifiedSignsAreExactAndValuesAreTheRoundedOnes) {
  Rng rng(41);
  long long certified = 0, undecided = 0;
  for (int i = 0; i < 300000; ++i) {
    const double e = std::ldexp(1.0, static_cast<int>(rng.uniform_int(-40, 40)));
    std::array<double, 6> p;
    for (double& x : p) x = rng.uniform(-1, 1) * e;
    // Make one or two of the pairs nearly parallel: c ~ s b, a ~ 3/4 c.
    const double s = rng.uniform(-2, 2);
    if (i % 2) p[4] = s * p[2], p[5] = s * p[3];  // rounded: the determinant is below an ulp of its products
    if (i % 3 == 0) p[0] = p[4] * 0.75, p[1] = std::nextafter(p[5] * 0.75, 1e300);
    if (i % 5 == 0) p[4] = p[2], p[5] = p[3];  // exactly parallel: the value is 0
    const double ax = p[0], ay = p[1], bx = p[2], by = p[3], cx = p[4], cy = p[5];
    double v[3];
    Sign sg[3];
    const unsigned undecided_mask = sightline::filtered::det2_cyclic(ax, ay, bx, by, cx, cy, v, sg);
    const std::array<std::array<double, 4>, 3> dets{{{bx, by, cx, cy}, {cx, cy, ax, ay}, {ax, ay, bx, by}}};
    for (int j = 0; j < 3; ++j) {
      const auto& d = dets[static_cast<std::size_t>(j)];
      const double l = d[0] * d[3], r = d[1] * d[2];
      ASSERT_EQ(std::bit_cast<std::uint64_t>(v[j]), std::bit_cast<std::uint64_t>(l - r)) << "case " << i << " edge " << j;
      if (undecided_mask & (1u << j)) {
        ++undecided;
      } else {
        ++certified;
        ASSERT_EQ(sg[j], exact_det2(d[0], d[1], d[2], d[3])) << "case " << i << " edge " << j;
      }
    }
    // The kernel's edge_functions: det2_sign's signs, the same values.
    const sightline::DoubleKernel k;
    std::array<double, 3> kv;
    std::array<Sign, 3> ks;
    k.edge_functions(ax, ay, bx, by, cx, cy, kv, ks);
    for (int j = 0; j < 3; ++j) {
      const auto& d = dets[static_cast<std::size_t>(j)];
      ASSERT_EQ(ks[static_cast<std::size_t>(j)], k.det2_sign(d[0], d[1], d[2], d[3])) << "case " << i;
      ASSERT_EQ(std::bit_cast<std::uint64_t>(kv[static_cast<std::size_t>(j)]), std::bit_cast<std::uint64_t>(v[j]));
    }
  }
  EXPECT_GT(certified, 500000);
  EXPECT_GT(undecided, 50000);  // the near-parallel pairs reach the exact path
}

// Finite operands whose products overflow: the values are infinite or NaN, which certify
// nothing (an infinite value minus an infinite one is NaN, and inf - x hides x), so every
// sign is left to det2, and the kernel still gives det2_sign's signs.
TEST(Det2Cyclic, OverflowedValuesAreUndecided) {
  double v[3];
  Sign sg[3];
  EXPECT_EQ(sightline::filtered::det2_cyclic(1e200, 1e200, 1e200, 2e200, 1, 1, v, sg), 7u);
  EXPECT_EQ(sightline::filtered::det2_cyclic(1e200, 3, 2, 1e200, 1, 1, v, sg), 7u);
  const sightline::DoubleKernel k;
  std::array<double, 3> kv;
  std::array<Sign, 3> ks;
  k.edge_functions(1e200, 1e200, 1e200, 2e200, 1, 1, kv, ks);
  EXPECT_EQ(ks[2], k.det2_sign(1e200, 1e200, 1e200, 2e200));
  EXPECT_EQ(ks[2], Sign::positive);
}

TEST(Det2Cyclic, NonFiniteOperandsThrowFromTheKernel) {
  const sightline::DoubleKernel k;
  std::array<double, 3> v;
  std::array<Sign, 3> s;
  EXPECT_THROW(k.edge_functions(1, 2, std::nan(""), 1, 3, 4, v, s), sightline::Error);
  EXPECT_THROW(k.edge_functions(1, 2, 3, 4, INFINITY, 1, v, s), sightline::Error);
}

}  // namespace
}  // namespace sltest
