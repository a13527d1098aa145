// Input conversion and typed errors of every kernel (geom/kernel/*.hpp):
//  - NaN and infinite coordinates are rejected with ErrorCode::non_finite;
//  - a finite value a kernel cannot hold is ErrorCode::out_of_range (float's range);
//  - a rounded evaluation that overflows to NaN has no answer: ErrorCode::non_finite_result;
//  - conversions round to nearest and say when that was inexact.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <limits>

#include <sightline/geom/kernel/kernels.hpp>

#include "../../support/test_support.hpp"

namespace sltest {
namespace {

using sightline::DoubleKernel;
using sightline::ErrorCode;
using sightline::ExactKernel;
using sightline::FilteredKernel;
using sightline::FloatKernel;
using sightline::MpfrKernel;
using sightline::Vector2;
using sightline::Vector3;

template <class K>
class KernelInput : public ::testing::Test {
 protected:
  K k{};
};
using AllKernels = ::testing::Types<FloatKernel, DoubleKernel, FilteredKernel, ExactKernel, MpfrKernel>;
TYPED_TEST_SUITE(KernelInput, AllKernels);

TYPED_TEST(KernelInput, NonFiniteCoordinatesAreRejected) {
  bool inexact = false;
  for (const double bad : {kNaN, -kNaN, kInf, -kInf}) {
    SL_EXPECT_ERROR(ErrorCode::non_finite, this->k.number(bad));
    SL_EXPECT_ERROR(ErrorCode::non_finite, this->k.number(bad, &inexact));
  }
}

TYPED_TEST(KernelInput, FloatGridValuesConvertExactly) {
  sightline::Rng rng(50);
  for (int i = 0; i < 2000; ++i) {
    const double unit = sightline::gen::uniform_coordinate(rng);  // one draw per statement: operand order is unspecified
    const double x = unit * sightline::gen::random_scale(rng, -100, 100);
    bool inexact = true;
    const auto v = this->k.number(x, &inexact);
    EXPECT_FALSE(inexact) << hex(x);
    EXPECT_EQ(this->k.to_double(v), x);
    EXPECT_EQ(this->k.to_rational(v), mpq_class(x));
    inexact = true;
    const auto w = this->k.number(mpq_class(x), &inexact);
    EXPECT_FALSE(inexact) << hex(x);
    EXPECT_EQ(this->k.to_double(w), x);
  }
}

TEST(KernelInput, InexactConversionsAreReported) {
  bool inexact = false;
  EXPECT_EQ(DoubleKernel{}.number(mpq_class(1, 3), &inexact), 1.0 / 3.0);
  EXPECT_TRUE(inexact);
  EXPECT_EQ(FilteredKernel{}.number(mpq_class(1, 3), &inexact), 1.0 / 3.0);
  EXPECT_TRUE(inexact);
  EXPECT_EQ(DoubleKernel{}.number(0.1, &inexact), 0.1);
  EXPECT_FALSE(inexact);
  EXPECT_EQ(FloatKernel{}.number(0.1, &inexact), 0.1f);
  EXPECT_TRUE(inexact);
  EXPECT_EQ(FloatKernel{}.number(mpq_class(1, 3), &inexact), 1.0f / 3.0f);
  EXPECT_TRUE(inexact);
  EXPECT_EQ(ExactKernel{}.number(mpq_class(1, 3), &inexact), mpq_class(1, 3));
  EXPECT_FALSE(inexact);
  EXPECT_EQ(ExactKernel{}.number(0.1, &inexact), mpq_class(0.1));
  EXPECT_FALSE(inexact);
  // Below float's range a double underflows to zero (inexact), it does not throw.
  EXPECT_EQ(FloatKernel{}.number(1e-300, &inexact), 0.0f);
  EXPECT_TRUE(inexact);
  EXPECT_EQ(FloatKernel{}.number(0x1p-149, &inexact), std::numeric_limits<float>::denorm_min());
  EXPECT_FALSE(inexact);
}

TEST(KernelInput, ValuesOutsideTheNumberTypeAreOutOfRange) {
  SL_EXPECT_ERROR(ErrorCode::out_of_range, FloatKernel{}.number(1e300));
  SL_EXPECT_ERROR(ErrorCode::out_of_range, FloatKernel{}.number(-1e300));
  SL_EXPECT_ERROR(ErrorCode::out_of_range, FloatKernel{}.number(DBL_MAX));
  SL_EXPECT_ERROR(ErrorCode::out_of_range, FloatKernel{}.number(mpq_class(1e300)));
  // The largest float is fine; just above the midpoint to 2^128 rounds to infinity.
  EXPECT_EQ(FloatKernel{}.number(static_cast<double>(FLT_MAX)), FLT_MAX);
  SL_EXPECT_ERROR(ErrorCode::out_of_range, FloatKernel{}.number(0x1p128 - 0x1p103));
  EXPECT_EQ(FloatKernel{}.number(0x1p128 - 0x1p103 - 0x1p80), FLT_MAX);
  const mpq_class huge = mpq_class(mpz_class(1) << 1024);
  SL_EXPECT_ERROR(ErrorCode::out_of_range, DoubleKernel{}.number(huge));
  SL_EXPECT_ERROR(ErrorCode::out_of_range, FilteredKernel{}.number(-huge));
  SL_EXPECT_ERROR(ErrorCode::out_of_range, ExactKernel{}.to_double(huge));
  // MPFR's exponent range is far wider: no overflow there.
  EXPECT_EQ(MpfrKernel{53}.number(huge).to_rational(), huge);
  EXPECT_EQ(ExactKernel{}.number(huge), huge);
}

// A constructor argument out of its range is bad_argument: unknown_kernel belongs to eval's
// kernel-name parser (fuzz/engine/kernel_spec.cpp), not to the kernel.
TEST(KernelInput, MpfrPrecisionOutOfRangeIsABadArgument) {
  SL_EXPECT_ERROR(ErrorCode::bad_argument, MpfrKernel(1));
  SL_EXPECT_ERROR(ErrorCode::bad_argument, MpfrKernel(5000));
  EXPECT_EQ(MpfrKernel(2).bits(), 2);
  EXPECT_EQ(MpfrKernel(4096).bits(), 4096);
}

// Naive evaluations whose intermediates overflow to inf - inf (or 0 * inf) are NaN: the kernel
// has no answer and says so with non_finite_result, for every predicate that can overflow.
TEST(NaiveOverflow, DoubleEvaluationOverflowingToNaNThrows) {
  const DoubleKernel k;
  const double M = 1.7e308;
  using P2 = Point2<double>;
  using P3 = Point3<double>;
  // ux = uy = vx = inf, vy = 0: inf * 0.
  SL_EXPECT_ERROR(ErrorCode::non_finite_result, k.orient2d(P2{-M, -M}, P2{M, M}, P2{M, -M}));
  // ux * vy = inf, uy * vx = inf: inf - inf.
  SL_EXPECT_ERROR(ErrorCode::non_finite_result, k.orient2d(P2{-M, -M}, P2{M, M}, P2{M, M}));
  SL_EXPECT_ERROR(ErrorCode::non_finite_result, k.orient3d(P3{-M, -M, -M}, P3{M, M, M}, P3{M, -M, M}, P3{M, M, -M}));
  SL_EXPECT_ERROR(ErrorCode::non_finite_result, k.dot_sign(Vector2<double>{M, M}, Vector2<double>{M, -M}));
  SL_EXPECT_ERROR(ErrorCode::non_finite_result, k.dot_sign(Vector3<double>{M, M, 1}, Vector3<double>{M, -M, 1}));
  SL_EXPECT_ERROR(ErrorCode::non_finite_result, k.compare_squared_distance(P2{-M, 0}, P2{M, 0}, P2{M, 0}));
  SL_EXPECT_ERROR(ErrorCode::non_finite_result, k.side_of_plane(sightline::Plane3<double>{{M, M, 0}, 0}, P3{M, -M, 0}));
  // The exact and filtered kernels answer the same questions exactly.
  const FilteredKernel fk;
  const ExactKernel ek;
  auto E2 = [&](const P2& p) { return Point2<mpq_class>{ek.number(p.x), ek.number(p.y)}; };
  EXPECT_EQ(fk.orient2d(P2{-M, -M}, P2{M, M}, P2{M, -M}), Sign::negative);
  EXPECT_EQ(ek.orient2d(E2(P2{-M, -M}), E2(P2{M, M}), E2(P2{M, -M})), Sign::negative);
  EXPECT_EQ(fk.orient2d(P2{-M, -M}, P2{M, M}, P2{M, M}), Sign::zero);
  EXPECT_EQ(fk.compare_squared_distance(P2{-M, 0}, P2{M, 0}, P2{M, 0}), Sign::zero);
  EXPECT_EQ(fk.dot_sign(Vector2<double>{M, M}, Vector2<double>{M, -M}), Sign::zero);
}

TEST(NaiveOverflow, FloatEvaluationOverflowingToNaNThrows) {
  const FloatKernel k;
  const float M = 3e38f;
  using P2 = Point2<float>;
  SL_EXPECT_ERROR(ErrorCode::non_finite_result, k.orient2d(P2{-M, -M}, P2{M, M}, P2{M, -M}));
  SL_EXPECT_ERROR(ErrorCode::non_finite_result, k.dot_sign(Vector2<float>{M, M}, Vector2<float>{M, -M}));
  // Values that only need double's range: float overflows, double does not.
  const float m = 1e20f;
  SL_EXPECT_ERROR(ErrorCode::non_finite_result, k.orient2d(P2{-m, -m}, P2{m, m}, P2{m * 0.5f, m * 0.5f}));
  EXPECT_EQ(DoubleKernel{}.orient2d(Point2<double>{-m, -m}, Point2<double>{m, m}, Point2<double>{m * 0.5, m * 0.5}),
            Sign::zero);
}

// A NaN from any source gets no sign.
TEST(NaiveOverflow, NaiveSignOfNaNThrows) {
  SL_EXPECT_ERROR(ErrorCode::non_finite_result, sightline::naive_sign(kNaN));
  SL_EXPECT_ERROR(ErrorCode::non_finite_result, sightline::naive_sign(std::numeric_limits<float>::quiet_NaN()));
  EXPECT_EQ(sightline::naive_sign(-0.0), Sign::zero);
  EXPECT_EQ(sightline::naive_sign(std::numeric_limits<double>::denorm_min()), Sign::positive);
}

// det2_sign takes constructed numbers: a non-finite one means a construction overflowed, so
// every kernel whose numbers can be non-finite says non_finite_result (never non_finite,
// which names bad input, and never a sign: float once answered positive for one infinity).
template <class K>
class Det2NonFinite : public ::testing::Test {};
using FloatingKernels = ::testing::Types<FloatKernel, DoubleKernel, FilteredKernel>;
TYPED_TEST_SUITE(Det2NonFinite, FloatingKernels);

TYPED_TEST(Det2NonFinite, IsANonFiniteResultInEveryPosition) {
  using FT = typename TypeParam::FT;
  const TypeParam k;
  const FT inf = std::numeric_limits<FT>::infinity(), nan = std::numeric_limits<FT>::quiet_NaN();
  for (const FT bad : {inf, -inf, nan}) {
    for (int pos = 0; pos < 4; ++pos) {
      FT v[4] = {1, 2, 3, 5};
      v[pos] = bad;
      SL_EXPECT_ERROR(ErrorCode::non_finite_result, k.det2_sign(v[0], v[1], v[2], v[3]));
    }
  }
  // Finite values keep their exact sign, even where the products overflow double.
  const FT big = std::numeric_limits<FT>::max();
  EXPECT_EQ(k.det2_sign(big, FT(1), FT(1), big), Sign::positive);
  EXPECT_EQ(k.det2_sign(FT(1), big, big, FT(1)), Sign::negative);
}

// mpfr:N never overflows, but a construction can still be infinite (a division by zero):
// det2_sign says non_finite_result for it too, rather than reading it as zero.
TEST(Det2NonFinite, MpfrInfinityIsANonFiniteResult) {
  const MpfrKernel m(53);
  const auto one = m.number(1.0), zero = m.number(0.0);
  const auto inf = one / zero, nan = zero / zero;
  for (const auto* bad : {&inf, &nan}) {
    SL_EXPECT_ERROR(ErrorCode::non_finite_result, m.det2_sign(*bad, one, one, one));
    SL_EXPECT_ERROR(ErrorCode::non_finite_result, m.det2_sign(one, one, one, *bad));
  }
  EXPECT_EQ(m.det2_sign(one, zero, zero, one), Sign::positive);
}

}  // namespace
}  // namespace sltest
