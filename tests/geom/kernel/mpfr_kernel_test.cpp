// mpfr:N (geom/kernel/mpfr_kernel.hpp over predicates/mpfr_number.hpp).
//  - At 53 bits it is double hardware: same expression tree, every operation rounded to
//    nearest-even at 53 bits, so on inputs where double neither overflows nor underflows the
//    rounded values, not only the signs, are identical. At 24 bits it is float hardware.
//  - At 4096 bits it is exact on float-grid inputs (the polynomials need a few hundred bits).
//  - Precisions outside [2, 4096] are rejected.
#include <gtest/gtest.h>

#include <cmath>
#include <type_traits>

#include <sightline/fuzz/generators.hpp>
#include <sightline/geom/kernel/kernels.hpp>
#include <sightline/predicates/polynomials.hpp>

#include "../../support/test_support.hpp"

namespace sltest {
namespace {

using sightline::DoubleKernel;
using sightline::ExactKernel;
using sightline::FloatKernel;
using sightline::MpfrKernel;
using sightline::MpfrNumber;
using sightline::Rng;
using sightline::Vector2;
using sightline::Vector3;
namespace gen = sightline::gen;
namespace poly = sightline::poly;

TEST(MpfrKernel, RejectsPrecisionsOutsideTwoTo4096) {
  for (const int bits : {-5, 0, 1, 4097, 5000}) SL_EXPECT_ERROR(sightline::ErrorCode::bad_argument, MpfrKernel(bits));
  for (const int bits : {2, 11, 24, 53, 113, 4096}) {
    const MpfrKernel k(bits);
    EXPECT_EQ(k.bits(), bits);
    EXPECT_EQ(k.name(), "mpfr:" + std::to_string(bits));
    EXPECT_EQ(k.number(1.0).bits(), bits);
  }
}

TEST(MpfrKernel, RoundsInputsToItsPrecision) {
  bool inexact = true;
  EXPECT_EQ(MpfrKernel(53).number(0.1, &inexact).to_double(), 0.1);
  EXPECT_FALSE(inexact);
  EXPECT_EQ(MpfrKernel(24).number(0.1, &inexact).to_double(), static_cast<double>(0.1f));
  EXPECT_TRUE(inexact);
  // 1 + 2^-11 needs 12 bits: at 11 it is a tie, rounded to the even 1.
  EXPECT_EQ(MpfrKernel(11).number(1.0 + 0x1p-11, &inexact).to_double(), 1.0);
  EXPECT_TRUE(inexact);
  EXPECT_EQ(MpfrKernel(11).number(1.0 + 3 * 0x1p-11, &inexact).to_double(), 1.0 + 0x1p-9);
  EXPECT_EQ(MpfrKernel(4096).number(mpq_class(1, 3), &inexact).to_rational() == mpq_class(1, 3), false);
  EXPECT_TRUE(inexact);
  EXPECT_EQ(MpfrKernel(64).number(mpq_class(3, 4), &inexact).to_rational(), mpq_class(3, 4));
  EXPECT_FALSE(inexact);
  // Arithmetic keeps the precision of its operands.
  const MpfrKernel k(77);
  EXPECT_EQ((k.number(1.0) * k.number(3.0) - k.number(0.5)).bits(), 77);
}

TEST(MpfrKernel, NaNHasNoSign) {
  const MpfrKernel k(53);
  const MpfrNumber zero = k.number(0.0);
  SL_EXPECT_ERROR(sightline::ErrorCode::non_finite_result, k.sign_of(zero / zero));
  SL_EXPECT_ERROR(sightline::ErrorCode::non_finite, k.number(std::nan("")));
}

// The rounded value of each predicate polynomial in double, and in mpfr:53, must be the same
// double. (Inputs from the generator families, |x| <= 2^81, so nothing overflows; the
// smallest nonzero input is >= 2^-209, so no product of differences lands in the subnormals.)
TEST(MpfrKernel, At53BitsEqualsDoubleOnEveryPredicate) {
  const MpfrKernel m(53);
  const DoubleKernel dk;
  Failures f;
  SignCounts counts;
  auto M = [&](double x) { return m.number(x); };
  for (const auto fam : kFamilies)
    for (int i = 0; i < 4000; ++i) {
      Rng rng = Rng::for_case(40, static_cast<std::uint64_t>(fam), static_cast<std::uint64_t>(i));
      const auto a = gen::points2(rng, fam);
      const auto b = gen::points3(rng, fam);
      const auto at = [&] { return show(a) + " " + show(b); };
      const auto same = [&](double hw, const MpfrNumber& sw) {
        // Equal as doubles, zeros of either sign alike.
        f.check(hw == sw.to_double(), [&] { return "double " + hex(hw) + " vs mpfr:53 " + hex(sw.to_double()) + " at " + at(); });
      };
      const double o2 = poly::orient2d(a[0].x, a[0].y, a[1].x, a[1].y, a[2].x, a[2].y);
      counts.add(dk.sign_of(o2));
      same(o2, poly::orient2d(M(a[0].x), M(a[0].y), M(a[1].x), M(a[1].y), M(a[2].x), M(a[2].y)));
      same(poly::orient3d(b[0].x, b[0].y, b[0].z, b[1].x, b[1].y, b[1].z, b[2].x, b[2].y, b[2].z, b[3].x, b[3].y, b[3].z),
           poly::orient3d(M(b[0].x), M(b[0].y), M(b[0].z), M(b[1].x), M(b[1].y), M(b[1].z), M(b[2].x), M(b[2].y),
                          M(b[2].z), M(b[3].x), M(b[3].y), M(b[3].z)));
      same(poly::plane_value(b[0].x, b[0].y, b[0].z, b[1].x, b[2].x, b[2].y, b[2].z),
           poly::plane_value(M(b[0].x), M(b[0].y), M(b[0].z), M(b[1].x), M(b[2].x), M(b[2].y), M(b[2].z)));
      same(poly::dot2(a[0].x, a[0].y, a[1].x, a[1].y), poly::dot2(M(a[0].x), M(a[0].y), M(a[1].x), M(a[1].y)));
      same(poly::dot3(b[0].x, b[0].y, b[0].z, b[1].x, b[1].y, b[1].z),
           poly::dot3(M(b[0].x), M(b[0].y), M(b[0].z), M(b[1].x), M(b[1].y), M(b[1].z)));
      same(poly::sqdist_difference2(a[0].x, a[0].y, a[1].x, a[1].y, a[2].x, a[2].y),
           poly::sqdist_difference2(M(a[0].x), M(a[0].y), M(a[1].x), M(a[1].y), M(a[2].x), M(a[2].y)));
      same(poly::sqdist_difference3(b[0].x, b[0].y, b[0].z, b[1].x, b[1].y, b[1].z, b[2].x, b[2].y, b[2].z),
           poly::sqdist_difference3(M(b[0].x), M(b[0].y), M(b[0].z), M(b[1].x), M(b[1].y), M(b[1].z), M(b[2].x),
                                    M(b[2].y), M(b[2].z)));
      // And through the kernels' own predicate entry points.
      const auto P2 = [&](const auto& k, const Point2<double>& p) { return Point2<std::remove_cvref_t<decltype(k.number(0.0))>>{k.number(p.x), k.number(p.y)}; };
      const auto P3 = [&](const auto& k, const Point3<double>& p) {
        return Point3<std::remove_cvref_t<decltype(k.number(0.0))>>{k.number(p.x), k.number(p.y), k.number(p.z)};
      };
      f.equal(m.orient2d(P2(m, a[0]), P2(m, a[1]), P2(m, a[2])), dk.orient2d(a[0], a[1], a[2]), at);
      f.equal(m.orient3d(P3(m, b[0]), P3(m, b[1]), P3(m, b[2]), P3(m, b[3])), dk.orient3d(b[0], b[1], b[2], b[3]), at);
      f.equal(m.compare_squared_distance(P3(m, b[0]), P3(m, b[1]), P3(m, b[2])), dk.compare_squared_distance(b[0], b[1], b[2]), at);
    }
  // Full 53-bit mantissas over a wide exponent range, still without overflow or underflow.
  Rng rng(41);
  for (int i = 0; i < 20000; ++i) {
    const int e = static_cast<int>(rng.uniform_int(-200, 200));
    auto pts = near_collinear_full(rng);
    scale_by_pow2(pts, e);
    const auto& a = pts;
    const double hw = poly::orient2d(a[0].x, a[0].y, a[1].x, a[1].y, a[2].x, a[2].y);
    const MpfrNumber sw = poly::orient2d(M(a[0].x), M(a[0].y), M(a[1].x), M(a[1].y), M(a[2].x), M(a[2].y));
    counts.add(dk.sign_of(hw));
    f.check(hw == sw.to_double(), [&] { return show(a); });
  }
  SL_EXPECT_NO_FAILURES(f);
  EXPECT_GT(counts.zero, 100);
  EXPECT_GT(counts.pos, 100);
  EXPECT_GT(counts.neg, 100);
}

// mpfr:24 is float hardware on random float inputs in [-1, 1): there, no intermediate of
// orient3d or of the squared distances comes near float's overflow or subnormal range.
TEST(MpfrKernel, At24BitsEqualsFloat) {
  const MpfrKernel m(24);
  const FloatKernel fk;
  Failures f;
  auto M = [&](double x) { return m.number(x); };
  auto F = [&](double x) { return fk.number(x); };
  for (int i = 0; i < 20000; ++i) {
    Rng rng = Rng::for_case(42, 0, static_cast<std::uint64_t>(i));
    const auto b = gen::points3(rng, gen::Family::random, false);
    const float hw = poly::orient3d(F(b[0].x), F(b[0].y), F(b[0].z), F(b[1].x), F(b[1].y), F(b[1].z), F(b[2].x),
                                    F(b[2].y), F(b[2].z), F(b[3].x), F(b[3].y), F(b[3].z));
    const MpfrNumber sw = poly::orient3d(M(b[0].x), M(b[0].y), M(b[0].z), M(b[1].x), M(b[1].y), M(b[1].z), M(b[2].x),
                                         M(b[2].y), M(b[2].z), M(b[3].x), M(b[3].y), M(b[3].z));
    f.check(static_cast<double>(hw) == sw.to_double(), [&] { return show(b); });
    const float hd = poly::sqdist_difference3(F(b[0].x), F(b[0].y), F(b[0].z), F(b[1].x), F(b[1].y), F(b[1].z),
                                              F(b[2].x), F(b[2].y), F(b[2].z));
    const MpfrNumber sd = poly::sqdist_difference3(M(b[0].x), M(b[0].y), M(b[0].z), M(b[1].x), M(b[1].y), M(b[1].z),
                                                   M(b[2].x), M(b[2].y), M(b[2].z));
    f.check(static_cast<double>(hd) == sd.to_double(), [&] { return show(b); });
  }
  SL_EXPECT_NO_FAILURES(f);
}

// mpfr:4096 evaluates these polynomials exactly on float-grid inputs: every sign is the exact
// one, in particular zero on every degenerate case.
TEST(MpfrKernel, At4096BitsIsExactOnFloatInputs) {
  const MpfrKernel m(4096);
  const ExactKernel ek;
  Failures f;
  SignCounts counts;
  const auto PM2 = [&](const Point2<double>& p) { return Point2<MpfrNumber>{m.number(p.x), m.number(p.y)}; };
  const auto PM3 = [&](const Point3<double>& p) { return Point3<MpfrNumber>{m.number(p.x), m.number(p.y), m.number(p.z)}; };
  const auto PE2 = [&](const Point2<double>& p) { return Point2<mpq_class>{ek.number(p.x), ek.number(p.y)}; };
  const auto PE3 = [&](const Point3<double>& p) { return Point3<mpq_class>{ek.number(p.x), ek.number(p.y), ek.number(p.z)}; };
  for (const auto fam : kFamilies)
    for (int i = 0; i < 1500; ++i) {
      Rng rng = Rng::for_case(43, static_cast<std::uint64_t>(fam), static_cast<std::uint64_t>(i));
      const auto a = gen::points2(rng, fam);
      const auto b = gen::points3(rng, fam);
      const auto at = [&] { return show(a) + " " + show(b); };
      const Sign o2 = m.orient2d(PM2(a[0]), PM2(a[1]), PM2(a[2]));
      const Sign o3 = m.orient3d(PM3(b[0]), PM3(b[1]), PM3(b[2]), PM3(b[3]));
      counts.add(o3);
      f.equal(o2, ek.orient2d(PE2(a[0]), PE2(a[1]), PE2(a[2])), at);
      f.equal(o3, ek.orient3d(PE3(b[0]), PE3(b[1]), PE3(b[2]), PE3(b[3])), at);
      if (fam == gen::Family::degenerate) {
        f.equal(o2, Sign::zero, at);
        f.equal(o3, Sign::zero, at);
      }
      f.equal(m.compare_squared_distance(PM2(a[0]), PM2(a[1]), PM2(a[2])),
              ek.compare_squared_distance(PE2(a[0]), PE2(a[1]), PE2(a[2])), at);
      f.equal(m.compare_squared_distance(PM3(b[0]), PM3(b[1]), PM3(b[2])),
              ek.compare_squared_distance(PE3(b[0]), PE3(b[1]), PE3(b[2])), at);
      const Vector3<MpfrNumber> u{m.number(b[0].x), m.number(b[0].y), m.number(b[0].z)};
      const Vector3<MpfrNumber> v{m.number(-b[0].y), m.number(b[0].x), m.number(b[1].z)};
      f.equal(m.dot_sign(u, v), ref_dot3(b[0].x, b[0].y, b[0].z, -b[0].y, b[0].x, b[1].z), at);
      const sightline::Plane3<MpfrNumber> h{{m.number(b[1].x), m.number(b[1].y), m.number(b[1].z)}, m.number(b[2].x)};
      f.equal(m.side_of_plane(h, PM3(b[3])), ref_plane(b[1].x, b[1].y, b[1].z, b[2].x, b[3]), at);
    }
  SL_EXPECT_NO_FAILURES(f);
  EXPECT_GT(counts.zero, 1000);
  EXPECT_GT(counts.pos, 100);
}

}  // namespace
}  // namespace sltest
