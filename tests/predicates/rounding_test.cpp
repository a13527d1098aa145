// predicates/rounding.hpp: round_to_double and round_to_float of exact rationals are correctly
// rounded to nearest, ties to even, in the subnormal range too; the inexact flag is exact;
// values that round beyond the largest finite number throw ErrorCode::out_of_range.
//
// "Correctly rounded" is checked from its definition, independently of MPFR: with d the
// result and d-, d+ its neighbours (nextafter; 2^1024 resp. 2^128 past the largest finite),
// |q - d| <= |q - d-| and |q - d| <= |q - d+|, and on a tie d has an even significand.
#include <gtest/gtest.h>
#include <mpfr.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <gmpxx.h>

#include <sightline/predicates/rounding.hpp>

#include "../support/test_support.hpp"

namespace sltest {
namespace {

using sightline::ErrorCode;
using sightline::round_to_double;
using sightline::round_to_float;

constexpr int kBatch = 100;

mpq_class pow2(int e) {
  mpq_class q(1);
  if (e >= 0) mpq_mul_2exp(q.get_mpq_t(), q.get_mpq_t(), static_cast<mp_bitcnt_t>(e));
  else mpq_div_2exp(q.get_mpq_t(), q.get_mpq_t(), static_cast<mp_bitcnt_t>(-e));
  return q;
}

mpz_class from_words(const std::vector<std::uint64_t>& w, int bits) {
  mpz_class z;
  mpz_import(z.get_mpz_t(), w.size(), -1, sizeof(std::uint64_t), 0, 0, w.data());
  mpz_tdiv_r_2exp(z.get_mpz_t(), z.get_mpz_t(), static_cast<mp_bitcnt_t>(bits));
  return z;
}

// A random rational of magnitude about 2^t, t uniform in [tmin, tmax]: numerator of up to
// 256 bits, denominator of up to 128 bits (often 1, so that dyadic values and exact ties of
// all kinds occur), random sign.
rc::Gen<mpq_class> genRational(int tmin, int tmax) {
  return rc::gen::resize(
      100, rc::gen::apply(
               [](const std::vector<std::uint64_t>& nw, int nbits, const std::vector<std::uint64_t>& dw, int dbits, int t,
                  bool neg, int dyadic) {
                 mpz_class num = from_words(nw, nbits), den = dyadic < 3 ? mpz_class(1) : from_words(dw, dbits);
                 if (num == 0) num = 1;
                 if (den == 0) den = 3;
                 mpq_class q(num, den);
                 q.canonicalize();
                 const int mag = static_cast<int>(mpz_sizeinbase(num.get_mpz_t(), 2)) -
                                 static_cast<int>(mpz_sizeinbase(den.get_mpz_t(), 2));
                 q *= pow2(t - mag);
                 return neg ? mpq_class(-q) : q;
               },
               rc::gen::container<std::vector<std::uint64_t>>(4, rc::gen::inRange<std::uint64_t>(0, ~std::uint64_t{0})),
               rc::gen::inRange(1, 257),
               rc::gen::container<std::vector<std::uint64_t>>(2, rc::gen::inRange<std::uint64_t>(0, ~std::uint64_t{0})),
               rc::gen::inRange(1, 129), rc::gen::inRange(tmin, tmax + 1), rc::gen::arbitrary<bool>(),
               rc::gen::inRange(0, 6)));
}

// The format under test, as a traits struct so that one checker serves both.
struct DoubleFormat {
  using T = double;
  using Bits = std::uint64_t;
  static constexpr int max_exp = 1024;      // largest finite < 2^max_exp
  static constexpr int precision = 53;
  static constexpr int min_subnormal = -1074;
  static T round(const mpq_class& q, bool* inexact) { return round_to_double(q, inexact); }
  static T next(T x, T dir) { return std::nextafter(x, dir); }
  static const char* name() { return "double"; }
};
struct FloatFormat {
  using T = float;
  using Bits = std::uint32_t;
  static constexpr int max_exp = 128;
  static constexpr int precision = 24;
  static constexpr int min_subnormal = -149;
  static T round(const mpq_class& q, bool* inexact) { return round_to_float(q, inexact); }
  static T next(T x, T dir) { return std::nextafter(x, dir); }
  static const char* name() { return "float"; }
};

template <class F>
mpq_class exact_value(typename F::T x) {
  if (std::isinf(x)) return x > 0 ? pow2(F::max_exp) : mpq_class(-pow2(F::max_exp));
  return mpq_class(static_cast<double>(x));
}

// Half an ulp past the largest finite value: from there on, round to nearest gives infinity.
template <class F>
mpq_class overflow_threshold() {
  return pow2(F::max_exp) - pow2(F::max_exp - F::precision - 1);
}

// Checks the rounding of q from the definition; returns an empty string or what went wrong.
template <class F>
std::string check_rounding(const mpq_class& q) {
  using T = typename F::T;
  const std::string where = std::string(F::name()) + " rounding of " + q.get_str();
  if (abs(q) >= overflow_threshold<F>()) {
    try {
      (void)F::round(q, nullptr);
      return where + ": expected out_of_range";
    } catch (const sightline::Error& e) {
      return e.code() == ErrorCode::out_of_range ? "" : where + ": wrong error code";
    }
  }
  bool inexact = false;
  T d;
  try {
    d = F::round(q, &inexact);
  } catch (const std::exception& e) {
    return where + " threw " + e.what();
  }
  if (!std::isfinite(d)) return where + ": not finite";
  const mpq_class D = exact_value<F>(d);
  if (inexact != (D != q)) return where + ": wrong inexact flag";
  const T inf = std::numeric_limits<T>::infinity();
  const mpq_class err = abs(q - D);
  const mpq_class lo = abs(q - exact_value<F>(F::next(d, -inf)));
  const mpq_class hi = abs(q - exact_value<F>(F::next(d, inf)));
  if (err > lo || err > hi) return where + ": " + hex(static_cast<double>(d)) + " is not the nearest";
  if (err != 0 && (err == lo || err == hi) && (std::bit_cast<typename F::Bits>(d) & 1) != 0)
    return where + ": tie not rounded to even (" + hex(static_cast<double>(d)) + ")";
  if (d == 0 && q != 0 && std::signbit(d) != (q < 0)) return where + ": zero has the wrong sign";
  return "";
}

#define SL_RC_CHECK(expr)                      \
  do {                                         \
    const std::string sl_msg_ = (expr);        \
    if (!sl_msg_.empty()) RC_FAIL(sl_msg_);    \
  } while (0)

// ---- random rationals, over and beyond each format's whole range ---------------------------

RC_GTEST_PROP(Rounding, DoubleIsCorrectlyRounded, ()) {
  const auto qs = *rc::gen::container<std::vector<mpq_class>>(kBatch, genRational(-1200, 1100));
  for (const auto& q : qs) SL_RC_CHECK(check_rounding<DoubleFormat>(q));
}

RC_GTEST_PROP(Rounding, DoubleSubnormalsAreCorrectlyRounded, ()) {
  const auto qs = *rc::gen::container<std::vector<mpq_class>>(kBatch, genRational(-1080, -1015));
  for (const auto& q : qs) SL_RC_CHECK(check_rounding<DoubleFormat>(q));
}

RC_GTEST_PROP(Rounding, FloatIsCorrectlyRounded, ()) {
  const auto qs = *rc::gen::container<std::vector<mpq_class>>(kBatch, genRational(-160, 140));
  for (const auto& q : qs) SL_RC_CHECK(check_rounding<FloatFormat>(q));
}

// ---- exact ties and exact values -----------------------------------------------------------

rc::Gen<double> genAnyDouble() {
  // Any finite double, by bit pattern (subnormals, zeros and extremes included).
  return rc::gen::resize(100, rc::gen::map(rc::gen::inRange<std::uint64_t>(0, ~std::uint64_t{0}), [](std::uint64_t b) {
                           const double d = std::bit_cast<double>(b);
                           return std::isfinite(d) ? d : 1.5;
                         }));
}
rc::Gen<float> genAnyFloat() {
  return rc::gen::resize(100, rc::gen::map(rc::gen::inRange<std::uint32_t>(0, ~std::uint32_t{0}), [](std::uint32_t b) {
                           const float f = std::bit_cast<float>(b);
                           return std::isfinite(f) ? f : 1.5f;
                         }));
}

RC_GTEST_PROP(Rounding, ExactValuesRoundTripAndTiesGoToEven, ()) {
  const auto ds = *rc::gen::container<std::vector<double>>(kBatch, genAnyDouble());
  for (const double d : ds) {
    bool inexact = true;
    const mpq_class D(d);
    RC_ASSERT(round_to_double(D, &inexact) == d);
    RC_ASSERT(!inexact);
    // The midpoint between d and its upper neighbour (2^1024 past DBL_MAX: that tie rounds
    // to infinity, so it throws).
    const double up = std::nextafter(d, INFINITY);
    const mpq_class mid = (D + exact_value<DoubleFormat>(up)) / 2;
    SL_RC_CHECK(check_rounding<DoubleFormat>(mid));
    if (std::isfinite(up)) {
      const double r = round_to_double(mid, &inexact);
      RC_ASSERT(inexact);
      RC_ASSERT(r == ((std::bit_cast<std::uint64_t>(d) & 1) == 0 ? d : up));
    }
    // Just off the midpoint, either way: no tie, so the nearer one.
    SL_RC_CHECK(check_rounding<DoubleFormat>(mid + pow2(-1200)));
    SL_RC_CHECK(check_rounding<DoubleFormat>(mid - pow2(-1200)));
  }
}

RC_GTEST_PROP(Rounding, FloatExactValuesAndTies, ()) {
  const auto fs = *rc::gen::container<std::vector<float>>(kBatch, genAnyFloat());
  for (const float f : fs) {
    bool inexact = true;
    const mpq_class F(static_cast<double>(f));
    RC_ASSERT(round_to_float(F, &inexact) == f);
    RC_ASSERT(!inexact);
    const float up = std::nextafter(f, INFINITY);
    const mpq_class mid = (F + exact_value<FloatFormat>(up)) / 2;
    SL_RC_CHECK(check_rounding<FloatFormat>(mid));
    SL_RC_CHECK(check_rounding<FloatFormat>(mid + pow2(-300)));
    SL_RC_CHECK(check_rounding<FloatFormat>(mid - pow2(-300)));
  }
}

// round_to_float(double) (hardware conversion) agrees with round_to_float(mpq) (MPFR) on
// value, inexact flag and overflow.
RC_GTEST_PROP(Rounding, FloatFromDoubleAgreesWithFloatFromRational, ()) {
  const auto ds = *rc::gen::container<std::vector<double>>(kBatch, genAnyDouble());
  for (const double d : ds) {
    bool inexact_hw = false, inexact_sw = false;
    float hw = 0, sw = 0;
    bool hw_threw = false, sw_threw = false;
    try {
      hw = round_to_float(d, &inexact_hw);
    } catch (const sightline::Error& e) {
      RC_ASSERT(e.code() == ErrorCode::out_of_range);
      hw_threw = true;
    }
    try {
      sw = round_to_float(mpq_class(d), &inexact_sw);
    } catch (const sightline::Error& e) {
      RC_ASSERT(e.code() == ErrorCode::out_of_range);
      sw_threw = true;
    }
    if (hw_threw != sw_threw) RC_FAIL("overflow disagreement at " + hex(d));
    if (hw_threw) continue;
    if (std::bit_cast<std::uint32_t>(hw) != std::bit_cast<std::uint32_t>(sw) && !(hw == 0 && sw == 0))
      RC_FAIL("value disagreement at " + hex(d));
    RC_ASSERT(inexact_hw == inexact_sw);
  }
}

// ---- fixed boundary cases ------------------------------------------------------------------

TEST(RoundingFixed, SubnormalBoundaries) {
  bool inexact = false;
  const double tiny = std::numeric_limits<double>::denorm_min();  // 2^-1074
  EXPECT_EQ(round_to_double(pow2(-1075), &inexact), 0.0);          // tie with 0: even is 0
  EXPECT_TRUE(inexact);
  EXPECT_EQ(round_to_double(pow2(-1075) + pow2(-1200), &inexact), tiny);
  EXPECT_EQ(round_to_double(pow2(-1075) - pow2(-1200), &inexact), 0.0);
  EXPECT_EQ(round_to_double(3 * pow2(-1075), &inexact), 2 * tiny);  // tie between odd 1 and even 2
  EXPECT_EQ(round_to_double(5 * pow2(-1075), &inexact), 2 * tiny);  // tie between even 2 and odd 3
  EXPECT_EQ(round_to_double(mpq_class(-1) * pow2(-1074), &inexact), -tiny);
  EXPECT_FALSE(inexact);
  EXPECT_EQ(round_to_double(pow2(-1022), &inexact), DBL_MIN);
  EXPECT_FALSE(inexact);
  EXPECT_EQ(round_to_double(pow2(-1022) - pow2(-1075), &inexact), DBL_MIN);  // tie: DBL_MIN is even
  EXPECT_TRUE(inexact);
  EXPECT_EQ(check_rounding<DoubleFormat>(mpq_class(1, 3) * pow2(-1060)), "");
  EXPECT_EQ(check_rounding<DoubleFormat>(mpq_class(-1, 3) * pow2(-1073)), "");
  EXPECT_EQ(round_to_double(pow2(-5000), &inexact), 0.0);
  EXPECT_TRUE(inexact);
  EXPECT_EQ(round_to_double(mpq_class(0), &inexact), 0.0);
  EXPECT_FALSE(inexact);
  EXPECT_EQ(round_to_float(pow2(-150), &inexact), 0.0f);
  EXPECT_EQ(round_to_float(pow2(-150) + pow2(-200), &inexact), std::numeric_limits<float>::denorm_min());
  EXPECT_EQ(round_to_float(3 * pow2(-150), &inexact), 2 * std::numeric_limits<float>::denorm_min());
  EXPECT_EQ(round_to_float(mpq_class(1, 10), &inexact), 0.1f);
  EXPECT_TRUE(inexact);
}

TEST(RoundingFixed, OverflowThrowsOutOfRange) {
  const mpq_class dmax(DBL_MAX);
  const mpq_class half_ulp = pow2(1024 - 54);
  EXPECT_EQ(round_to_double(dmax), DBL_MAX);
  EXPECT_EQ(round_to_double(dmax + half_ulp - pow2(-10)), DBL_MAX);
  SL_EXPECT_ERROR(ErrorCode::out_of_range, round_to_double(dmax + half_ulp));  // tie: goes to 2^1024
  SL_EXPECT_ERROR(ErrorCode::out_of_range, round_to_double(-(dmax + half_ulp)));
  SL_EXPECT_ERROR(ErrorCode::out_of_range, round_to_double(pow2(1024)));
  SL_EXPECT_ERROR(ErrorCode::out_of_range, round_to_double(pow2(5000)));
  const mpq_class fmax(static_cast<double>(FLT_MAX));
  EXPECT_EQ(round_to_float(fmax), FLT_MAX);
  EXPECT_EQ(round_to_float(fmax + pow2(128 - 25) - pow2(0)), FLT_MAX);
  SL_EXPECT_ERROR(ErrorCode::out_of_range, round_to_float(fmax + pow2(128 - 25)));
  SL_EXPECT_ERROR(ErrorCode::out_of_range, round_to_float(mpq_class(1e300)));
  SL_EXPECT_ERROR(ErrorCode::out_of_range, round_to_float(1e300));
  SL_EXPECT_ERROR(ErrorCode::out_of_range, round_to_float(-DBL_MAX));
  SL_EXPECT_ERROR(ErrorCode::non_finite, round_to_float(kNaN));
  SL_EXPECT_ERROR(ErrorCode::non_finite, round_to_float(kInf));
  SL_EXPECT_ERROR(ErrorCode::non_finite, sightline::require_finite(-kInf));
}

// The conversion borrows MPFR's global exponent range; it must give it back, also when it
// throws.
TEST(RoundingFixed, RestoresMpfrExponentRange) {
  const mpfr_exp_t emin = mpfr_get_emin(), emax = mpfr_get_emax();
  (void)round_to_double(mpq_class(1, 3));
  (void)round_to_float(mpq_class(1, 3));
  EXPECT_THROW((void)round_to_double(pow2(2000)), sightline::Error);
  EXPECT_THROW((void)round_to_float(pow2(200)), sightline::Error);
  EXPECT_EQ(mpfr_get_emin(), emin);
  EXPECT_EQ(mpfr_get_emax(), emax);
}

}  // namespace
}  // namespace sltest
