// predicates/expansion.hpp: Shewchuk's expansion arithmetic, checked against GMP rationals.
// Every property draws a batch of cases per RapidCheck run (100 runs x 100 cases = 10^4
// cases per property) of doubles with random significand lengths (1..53 bits, so carries
// and exact cancellations are common), random signs, zeros, and exponents over the whole
// range each operation is certified for:
//   sums and differences: any finite doubles, subnormals included (sums never round
//     below the normal range), as long as nothing overflows;
//   products: no product's error term below 2^-1074 and no overflow, i.e. the certified
//     range of filtered.hpp's expansion path (degree 2: ulps >= 2^-537, |x| < 2^499;
//     degree 3: ulps >= 2^-358, |x| < 2^332).
// For each result: its value (sum of components, in mpq) is exact; it is a well-formed
// expansion (no zero components, increasing magnitude, nonoverlapping); sign() is the sign
// of the value.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <gmpxx.h>

#include <sightline/predicates/expansion.hpp>
#include <sightline/predicates/polynomials.hpp>

#include "../support/test_support.hpp"

namespace sltest {
namespace {

using sightline::expansion::Expansion;
using sightline::expansion::scale;
using sightline::expansion::two_diff;
using sightline::expansion::two_product;
using sightline::expansion::two_sum;
using E1 = Expansion<1>;

constexpr int kBatch = 100;

// A random double: 1..53 significant bits, exponent of its leading bit in [emin, emax],
// random sign, zero one time in 16. Leading bits below 2^-1022 give subnormals (rounded
// by ldexp; still a valid double).
// (rc::gen::inRange scales its range with RapidCheck's size; resize(100) always draws from
// the whole range.)
rc::Gen<double> genDouble(int emin, int emax) {
  return rc::gen::resize(100, rc::gen::apply(
      [](int bits, std::uint64_t m, int e, bool neg, int zero) {
        if (zero == 0) return 0.0;
        const std::uint64_t top = std::uint64_t{1} << (bits - 1);
        const std::uint64_t mant = top | (m & (top - 1));  // exactly `bits` significant bits
        const double v = std::ldexp(static_cast<double>(mant), e - (bits - 1));
        return neg ? -v : v;
      },
      rc::gen::inRange(1, 54), rc::gen::inRange<std::uint64_t>(0, ~std::uint64_t{0}), rc::gen::inRange(emin, emax + 1),
      rc::gen::arbitrary<bool>(), rc::gen::inRange(0, 16)));
}

template <std::size_t N>
rc::Gen<std::array<double, N>> genDoubles(int emin, int emax) {
  return rc::gen::apply(
      [](const std::vector<double>& v) {
        std::array<double, N> a{};
        for (std::size_t i = 0; i < N; ++i) a[i] = v[i];
        return a;
      },
      rc::gen::container<std::vector<double>>(N, genDouble(emin, emax)));
}

template <std::size_t N>
std::vector<std::array<double, N>> batch(int emin, int emax) {
  return *rc::gen::container<std::vector<std::array<double, N>>>(kBatch, genDoubles<N>(emin, emax));
}

template <std::size_t N>
mpq_class value(const Expansion<N>& e) {
  mpq_class q;
  for (std::size_t i = 0; i < e.n; ++i) q += mpq_class(e.c[i]);
  return q;
}

// Exponent of the lowest set bit of a nonzero finite double.
int lowest_bit(double x) {
  int e;
  const double m = std::frexp(std::fabs(x), &e);  // x = m 2^e, m in [0.5, 1)
  const auto M = static_cast<std::uint64_t>(std::ldexp(m, 53));
  return e - 53 + std::countr_zero(M);
}

template <std::size_t N>
std::string describe(const Expansion<N>& e) {
  std::string s = "{n=" + std::to_string(e.n) + ":";
  for (std::size_t i = 0; i < e.n && i < N; ++i) s += " " + hex(e.c[i]);
  return s + "}";
}

// Well formed: n <= N; no zero components; increasing magnitude and nonoverlapping (each
// component's highest bit below the next one's lowest bit).
template <std::size_t N>
bool well_formed(const Expansion<N>& e) {
  if (e.n > N) return false;
  for (std::size_t i = 0; i < e.n; ++i)
    if (e.c[i] == 0.0 || !std::isfinite(e.c[i])) return false;
  for (std::size_t i = 0; i + 1 < e.n; ++i)
    if (!(std::ilogb(e.c[i]) < lowest_bit(e.c[i + 1]))) return false;
  return true;
}

// Checks one result against its exact value; reports with hex floats.
template <std::size_t N>
void check(const char* what, const Expansion<N>& got, const mpq_class& want, const std::string& inputs) {
  if (!well_formed(got)) RC_FAIL(std::string(what) + " is not a well-formed expansion: " + describe(got) + " from " + inputs);
  if (value(got) != want)
    RC_FAIL(std::string(what) + " is not exact: " + describe(got) + " != " + want.get_str() + " from " + inputs);
  if (got.sign() != sign_of(want)) RC_FAIL(std::string(what) + ": sign() is wrong for " + describe(got) + " from " + inputs);
}

// ---- error-free transformations -----------------------------------------------------------

RC_GTEST_PROP(Expansion, TwoSumAndTwoDiffAreExact, ()) {
  for (const auto& a : batch<2>(-1074, 1022)) {
    double x, y;
    two_sum(a[0], a[1], x, y);
    RC_ASSERT(x == a[0] + a[1]);
    if (mpq_class(x) + y != mpq_class(a[0]) + a[1]) RC_FAIL("two_sum " + show(a));
    if (y != 0 && std::fabs(y) > std::ldexp(1.0, std::ilogb(x) - 53)) RC_FAIL("two_sum tail too large " + show(a));
    two_diff(a[0], a[1], x, y);
    RC_ASSERT(x == a[0] - a[1]);
    if (mpq_class(x) + y != mpq_class(a[0]) - a[1]) RC_FAIL("two_diff " + show(a));
  }
}

RC_GTEST_PROP(Expansion, TwoProductIsExactInRange, ()) {
  // Leading exponents in [-485, 510]: ulps >= 2^-537, so a product's ulp >= 2^-1074; the
  // product stays below 2^1022.
  for (const auto& a : batch<2>(-485, 510)) {
    double x, y;
    two_product(a[0], a[1], x, y);
    RC_ASSERT(x == a[0] * a[1]);
    if (mpq_class(x) + y != mpq_class(a[0]) * a[1]) RC_FAIL("two_product " + show(a));
  }
}

// ---- sums, negation, differences -----------------------------------------------------------

RC_GTEST_PROP(Expansion, SumsAndDifferencesAreExact, ()) {
  // Any finite doubles (subnormals included), leading exponents up to 1015 so that sums of
  // up to 7 of them cannot overflow.
  for (const auto& a : batch<7>(-1074, 1015)) {
    const E1 x0(a[0]), x1(a[1]), x2(a[2]), x3(a[3]), x4(a[4]), x5(a[5]), x6(a[6]);
    const mpq_class q0(a[0]), q1(a[1]), q2(a[2]), q3(a[3]), q4(a[4]), q5(a[5]), q6(a[6]);
    const std::string in = show(a);
    const auto e4 = (x0 + x1) + (x2 + x3);
    const auto f3 = (x4 - x5) + x6;
    check("e4", e4, q0 + q1 + q2 + q3, in);
    check("f3", f3, q4 - q5 + q6, in);
    check("e4 + f3", e4 + f3, q0 + q1 + q2 + q3 + q4 - q5 + q6, in);
    check("e4 - f3", e4 - f3, q0 + q1 + q2 + q3 - (q4 - q5 + q6), in);
    check("f3 - e4", f3 - e4, q4 - q5 + q6 - (q0 + q1 + q2 + q3), in);
    check("-e4", -e4, -(q0 + q1 + q2 + q3), in);
    // Exact cancellation: the same value built in another order must give exactly zero,
    // with no components left.
    const auto zero = e4 - ((x3 + x1) + (x0 + x2));
    check("e4 - e4'", zero, mpq_class(0), in);
    RC_ASSERT(zero.n == 0u);
    // Nearly cancelling: e4 against itself plus the smallest term.
    check("e4 - (e4 + x6)", e4 - (e4 + x6), -q6, in);
  }
}

// ---- scaling and products ------------------------------------------------------------------

RC_GTEST_PROP(Expansion, ScaleIsExactInRange, ()) {
  // Degree 2 in the inputs: leading exponents in [-480, 495] keep every ulp >= 2^-532 and the
  // result below 2^1000.
  for (const auto& a : batch<5>(-480, 495)) {
    const E1 x0(a[0]), x1(a[1]), x2(a[2]), x3(a[3]);
    const auto e4 = (x0 + x1) + (x2 - x3);
    const mpq_class qe = mpq_class(a[0]) + a[1] + a[2] - a[3];
    const std::string in = show(a);
    check("scale(e4, b)", scale(e4, a[4]), qe * a[4], in);
    check("scale(x0, b)", scale(x0, a[4]), mpq_class(a[0]) * a[4], in);
    check("scale(-e4, b)", scale(-e4, a[4]), -qe * a[4], in);
  }
}

RC_GTEST_PROP(Expansion, ProductsAreExactInRange, ()) {
  for (const auto& a : batch<7>(-480, 495)) {
    const E1 x0(a[0]), x1(a[1]), x2(a[2]), x3(a[3]), x4(a[4]), x5(a[5]), x6(a[6]);
    const mpq_class q0(a[0]), q1(a[1]), q2(a[2]), q3(a[3]), q4(a[4]), q5(a[5]), q6(a[6]);
    const std::string in = show(a);
    const auto e4 = (x0 + x1) + (x2 - x3);
    const auto f3 = (x4 + x5) - x6;
    check("e4 * f3", e4 * f3, (q0 + q1 + q2 - q3) * (q4 + q5 - q6), in);
    check("f3 * e4", f3 * e4, (q0 + q1 + q2 - q3) * (q4 + q5 - q6), in);
    check("x0 * x1", x0 * x1, q0 * q1, in);
    // A 2x2 determinant that nearly cancels: (x0 + x1)(x2 + x3) - (x2 + x3)(x1 + x0) == 0,
    // and the same with one factor nudged by its last component.
    const auto s01 = x0 + x1, s23 = x2 + x3;
    const auto det0 = s01 * s23 - s23 * (x1 + x0);
    check("det0", det0, mpq_class(0), in);
    RC_ASSERT(det0.n == 0u);
    check("det", s01 * s23 - (s23 + x4) * s01, -(q4 * (q0 + q1)), in);
  }
}

RC_GTEST_PROP(Expansion, DegreeThreeProductsAreExactInRange, ()) {
  // Degree 3: leading exponents in [-300, 325] keep ulps >= 2^-352 (cubes >= 2^-1056) and
  // sums of products below 2^990.
  for (const auto& a : batch<6>(-300, 325)) {
    const E1 x0(a[0]), x1(a[1]), x2(a[2]), x3(a[3]), x4(a[4]), x5(a[5]);
    const mpq_class q0(a[0]), q1(a[1]), q2(a[2]), q3(a[3]), q4(a[4]), q5(a[5]);
    const std::string in = show(a);
    const auto p = ((x0 - x1) * (x2 - x3)) * (x4 - x5);
    check("degree 3", p, (q0 - q1) * (q2 - q3) * (q4 - q5), in);
    const auto m = (x2 - x3) * (x4 - x5) - (x4 - x5) * (x2 + x1);
    check("u * minor", (x0 - x1) * m, (q0 - q1) * ((q2 - q3) * (q4 - q5) - (q4 - q5) * (q2 + q1)), in);
  }
}

// ---- the predicate polynomials over expansions --------------------------------------------

// poly::orient2d over Expansion<1> is the exact determinant for inputs in its certified range
// (|x| < 2^499, every input a multiple of 2^-537), on random and on nearly collinear
// configurations.
RC_GTEST_PROP(Expansion, Orient2dPolynomialIsExact, ()) {
  for (auto a : batch<6>(-483, 498)) {
    if (a[5] != 0) {
      // Nearly collinear: r = q + (q - p), rounded. Quarter first so that |r| < 2^499; the
      // inputs stay multiples of 2^-537 (rounding a sum keeps the grid of its operands).
      for (auto& x : a) x *= 0.25;
      a[4] = a[2] + (a[2] - a[0]);
      a[5] = a[3] + (a[3] - a[1]);
    }
    const mpq_class px(a[0]), py(a[1]), qx(a[2]), qy(a[3]), rx(a[4]), ry(a[5]);
    const mpq_class want = (qx - px) * (ry - py) - (qy - py) * (rx - px);
    const auto got = sightline::poly::orient2d(E1(a[0]), E1(a[1]), E1(a[2]), E1(a[3]), E1(a[4]), E1(a[5]));
    check("orient2d", got, want, show(a));
  }
}

RC_GTEST_PROP(Expansion, Orient3dPolynomialIsExact, ()) {
  for (auto a : batch<12>(-306, 331)) {
    for (int i = 0; i < 12; ++i)
      if (a[i] != 0 && std::fabs(a[i]) < 0x1p-306) a[i] = 0;  // keep ulps >= 2^-358
    std::array<mpq_class, 12> q;
    for (int i = 0; i < 12; ++i) q[i] = a[i];
    const mpq_class ux = q[3] - q[0], uy = q[4] - q[1], uz = q[5] - q[2];
    const mpq_class vx = q[6] - q[0], vy = q[7] - q[1], vz = q[8] - q[2];
    const mpq_class wx = q[9] - q[0], wy = q[10] - q[1], wz = q[11] - q[2];
    const mpq_class want = ux * (vy * wz - vz * wy) - uy * (vx * wz - vz * wx) + uz * (vx * wy - vy * wx);
    const auto got = sightline::poly::orient3d(E1(a[0]), E1(a[1]), E1(a[2]), E1(a[3]), E1(a[4]), E1(a[5]), E1(a[6]),
                                               E1(a[7]), E1(a[8]), E1(a[9]), E1(a[10]), E1(a[11]));
    check("orient3d", got, want, show(a));
  }
}

// ---- fixed cases ---------------------------------------------------------------------------

TEST(ExpansionFixed, ZeroAndSingleComponents) {
  EXPECT_EQ(E1(0.0).n, 0u);
  EXPECT_EQ(E1(0.0).sign(), Sign::zero);
  EXPECT_EQ(E1(-0.0).sign(), Sign::zero);
  EXPECT_EQ(E1(-3.0).sign(), Sign::negative);
  EXPECT_EQ(E1(0x1p-1074).sign(), Sign::positive);
  EXPECT_EQ((E1(1.0) - E1(1.0)).n, 0u);
  EXPECT_EQ((E1(1.0) + E1(-1.0)).sign(), Sign::zero);
  // 1 + 2^-60 - 1 = 2^-60 exactly, although double would say 0.
  const auto e = (E1(1.0) + E1(0x1p-60)) - E1(1.0);
  EXPECT_EQ(e.sign(), Sign::positive);
  EXPECT_EQ(value(e), mpq_class(0x1p-60));
  // (2^27 + 1)^2 - 2^54 - 2^28 = 1: the product's low part survives.
  const auto p = (E1(0x1p27) + E1(1.0)) * (E1(0x1p27) + E1(1.0)) - E1(0x1p54) - E1(0x1p28);
  EXPECT_EQ(value(p), mpq_class(1));
  EXPECT_EQ(scale(E1(3.0), 0.0).n, 0u);
  EXPECT_EQ(sightline::expansion::sign_of(scale(E1(-3.0), 0x1p-500)), Sign::negative);
  // The largest component is not always the value rounded to nearest: here the value is
  // 1 + 2^-53 + 2^-106, whose nearest double is 1 + 2^-52, but the largest component is 1.
  const auto h = (E1(0x1p-106) + E1(0x1p-53)) + E1(1.0);
  ASSERT_GT(h.n, 0u);
  EXPECT_EQ(h.c[h.n - 1], 1.0);
  EXPECT_EQ(value(h), mpq_class(1) + mpq_class(0x1p-53) + mpq_class(0x1p-106));
}

}  // namespace
}  // namespace sltest
