// Exact kernel laws (kernel_laws.hpp) for sightline's own exact kernels, and the few laws
// that hold in every kernel, rounded ones included.
#include <gtest/gtest.h>

#include <sightline/geom/kernel/kernels.hpp>

#include "kernel_constants.hpp"
#include "kernel_laws.hpp"

namespace sltest {
namespace {

using sightline::DoubleKernel;
using sightline::ExactKernel;
using sightline::FilteredKernel;
using sightline::FloatKernel;
using sightline::MpfrKernel;

using ExactKernels = ::testing::Types<ExactKernel, FilteredKernel>;
INSTANTIATE_TYPED_TEST_SUITE_P(Laws, KernelLaws, ExactKernels);

// Kernels are cheap values; MpfrKernel defaults to 53 bits.
template <class K>
class EveryKernel : public ::testing::Test {
 protected:
  using FT = typename K::FT;
  K k{};
  Point2<FT> P(const Point2<double>& p) const { return {k.number(p.x), k.number(p.y)}; }
  Point3<FT> P(const Point3<double>& p) const { return {k.number(p.x), k.number(p.y), k.number(p.z)}; }
};
using AllKernels = ::testing::Types<FloatKernel, DoubleKernel, FilteredKernel, ExactKernel, MpfrKernel>;
TYPED_TEST_SUITE(EveryKernel, AllKernels);

// A rounded evaluation still gets these exactly: when the first point repeats another, every
// product in the expression tree has an exactly-zero factor (or the two products are equal),
// so the rounded value is exactly zero.
TYPED_TEST(EveryKernel, RepeatedPivotIsZero) {
  Failures f;
  Rng rng(30);
  for (int i = 0; i < 3000; ++i) {
    const auto pts2 = gen::points2(rng, gen::Family::random, false);
    const auto pts3 = gen::points3(rng, gen::Family::random, false);
    const auto a = this->P(pts2[0]), b = this->P(pts2[1]);
    const auto A = this->P(pts3[0]), B = this->P(pts3[1]), C = this->P(pts3[2]);
    const auto at = [&] { return show(pts2) + " " + show(pts3); };
    f.equal(this->k.orient2d(a, a, b), Sign::zero, at);
    f.equal(this->k.orient2d(a, b, a), Sign::zero, at);
    f.equal(this->k.orient2d(b, a, a), Sign::zero, at);
    f.equal(this->k.orient3d(A, A, B, C), Sign::zero, at);
    f.equal(this->k.orient3d(A, B, A, C), Sign::zero, at);
    f.equal(this->k.orient3d(A, B, C, A), Sign::zero, at);
    f.equal(this->k.compare_squared_distance(a, b, b), Sign::zero, at);
    f.equal(this->k.compare_squared_distance(A, C, C), Sign::zero, at);
  }
  SL_EXPECT_NO_FAILURES(f);
}

// compare_coordinate never rounds, in any kernel: on float-representable coordinates (so
// that the float kernel holds them exactly) it is the comparison of the inputs.
TYPED_TEST(EveryKernel, CompareCoordinateIsExact) {
  Failures f;
  Rng rng(31);
  for (int i = 0; i < 20000; ++i) {
    const double unit = gen::uniform_coordinate(rng);  // one draw per statement: operand order is unspecified
    const float a = static_cast<float>(unit * gen::random_scale(rng, -100, 100));
    float b;
    switch (rng.uniform_int(0, 3)) {
      case 0: b = a; break;
      case 1: b = std::nextafter(a, INFINITY); break;
      case 2: b = std::nextafter(a, -INFINITY); break;
      default: b = static_cast<float>(gen::uniform_coordinate(rng)); break;
    }
    const Sign want = a < b ? Sign::negative : (b < a ? Sign::positive : Sign::zero);
    const auto at = [&] { return show_all(double{a}, double{b}); };
    f.equal(this->k.compare_coordinate(this->P(Point2<double>{a, 0}), this->P(Point2<double>{b, 1}), 0), want, at);
    f.equal(this->k.compare_coordinate(this->P(Point3<double>{0, 1, a}), this->P(Point3<double>{1, 0, b}), 2), want, at);
  }
  SL_EXPECT_NO_FAILURES(f);
  const auto p = this->P(Point2<double>{0, 0});
  SL_EXPECT_ERROR(sightline::ErrorCode::bad_argument, this->k.compare_coordinate(p, p, 7));
}

// zero, one and the unit roundoff, against 0, 1 and the roundoff found by halving.
TYPED_TEST(EveryKernel, Constants) { expect_kernel_constants(this->k); }

TEST(KernelConstants, UnitRoundoffValues) {
  EXPECT_EQ(FloatKernel{}.unit_roundoff(), 0x1p-24f);
  EXPECT_EQ(DoubleKernel{}.unit_roundoff(), 0x1p-53);
  EXPECT_EQ(FilteredKernel{}.unit_roundoff(), 0x1p-53);
  EXPECT_EQ(ExactKernel{}.unit_roundoff(), 0);
}

// mpfr:N's constants have N bits: 2^-N for the roundoff, and the halving agrees at every N.
TEST(KernelConstants, MpfrConstantsHaveTheKernelsPrecision) {
  for (int bits : {2, 11, 24, 53, 113, 1100, 4096}) {
    const MpfrKernel k(bits);
    expect_kernel_constants(k);
    EXPECT_EQ(k.zero().bits(), bits);
    EXPECT_EQ(k.one().bits(), bits);
    EXPECT_EQ(k.unit_roundoff().bits(), bits);
    mpz_class den;
    mpz_ui_pow_ui(den.get_mpz_t(), 2, static_cast<unsigned long>(bits));
    EXPECT_EQ(k.to_rational(k.unit_roundoff()), mpq_class(mpz_class(1), den));
  }
}

// Every kernel names itself and states its tag as the design's kernel table says.
TEST(KernelIdentity, NamesAndTags) {
  EXPECT_EQ(FloatKernel{}.name(), "float");
  EXPECT_EQ(DoubleKernel{}.name(), "double");
  EXPECT_EQ(FilteredKernel{}.name(), "filtered");
  EXPECT_EQ(ExactKernel{}.name(), "exact");
  EXPECT_EQ(MpfrKernel{}.name(), "mpfr:53");
  EXPECT_EQ(MpfrKernel{113}.name(), "mpfr:113");
  EXPECT_TRUE(FloatKernel::predicate_tag == sightline::PrecisionTag::inexact);
  EXPECT_TRUE(DoubleKernel::predicate_tag == sightline::PrecisionTag::inexact);
  EXPECT_TRUE(FilteredKernel::predicate_tag == sightline::PrecisionTag::filtered);
  EXPECT_TRUE(ExactKernel::predicate_tag == sightline::PrecisionTag::exact);
  EXPECT_TRUE(MpfrKernel::predicate_tag == sightline::PrecisionTag::inexact);
  EXPECT_TRUE(ExactKernel::exact_constructions);
  EXPECT_FALSE(FilteredKernel::exact_constructions);
}

}  // namespace
}  // namespace sltest
