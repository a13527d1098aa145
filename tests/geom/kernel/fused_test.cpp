// geom/kernel/fused.hpp: a fused multiply-add rounds once. The reference is the exact
// rational a b + c, rounded once by hand (float: the nearest binary32 of the exact value).
#include <gtest/gtest.h>

#include <gmpxx.h>

#include <sightline/geom/kernel/double_kernel.hpp>
#include <sightline/geom/kernel/exact_kernel.hpp>
#include <sightline/geom/kernel/float_kernel.hpp>
#include <sightline/geom/kernel/fused.hpp>

namespace sightline {
namespace {

TEST(FusedMultiplyAdd, BinaryKernelsRoundOnceWhereMultiplyThenAddRoundsTwice) {
  // a = 1 + 2^-12: a a = 1 + 2^-11 + 2^-24 exactly; minus (1 + 2^-11) leaves 2^-24, which
  // the unfused product loses (it rounds 2^-24 away, binary32 keeps 23 fraction bits).
  const FloatKernel f;
  const float a = 1.0f + 0x1p-12f, c = -(1.0f + 0x1p-11f);
  EXPECT_EQ(fused_multiply_add(f, a, a, c), 0x1p-24f);
  volatile float product = a * a;  // rounded on its own, as the unfused order does
  EXPECT_EQ(product + c, 0.0f);
  const DoubleKernel d;
  const double ad = 1.0 + 0x1p-27, cd = -(1.0 + 0x1p-26);
  EXPECT_EQ(fused_multiply_add(d, ad, ad, cd), 0x1p-54);
}

TEST(FusedMultiplyAdd, ExactKernelGivesTheExactValue) {
  const ExactKernel e;
  const mpq_class a(1, 3), b(3, 7), c(-2, 5);
  EXPECT_EQ(fused_multiply_add(e, a, b, c), mpq_class(1, 7) - mpq_class(2, 5));
}

}  // namespace
}  // namespace sightline
