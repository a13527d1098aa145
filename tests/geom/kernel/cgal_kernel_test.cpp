// CGAL's kernels behind sightline's interface (geom/kernel/cgal.hpp), and CGAL's Epeck as a
// second oracle: the exact laws hold for Epeck and Epick, and every sightline kernel with
// exact predicates (exact, filtered) and Epick match Epeck on every generated case.
// This is the one test file that includes the CGAL kernels (slow to compile).
#include <gtest/gtest.h>

#include <sightline/geom/kernel/cgal.hpp>
#include <sightline/geom/kernel/kernels.hpp>

#include "kernel_constants.hpp"
#include "kernel_laws.hpp"

namespace sltest {
namespace {

using sightline::CgalEpeckKernel;
using sightline::CgalEpickKernel;
using sightline::ErrorCode;
using sightline::ExactKernel;
using sightline::FilteredKernel;

using CgalKernels = ::testing::Types<CgalEpeckKernel, CgalEpickKernel>;
INSTANTIATE_TYPED_TEST_SUITE_P(CgalLaws, KernelLaws, CgalKernels);

// The cases every kernel is compared on: the generator's three families, each rescaled by
// 2^0, 2^-1000 (subnormal, inexactly), 2^-500, 2^500 and 2^900 (naive overflow); plus
// full-mantissa near-degenerate configurations at exponents from -1000 to 1000.
inline constexpr std::array<int, 5> kShifts = {0, -1000, -500, 500, 900};

template <class F>
void for_each_case(std::uint64_t seed, int n, F&& f) {
  for (std::size_t fi = 0; fi < kFamilies.size(); ++fi)
    for (std::size_t si = 0; si < kShifts.size(); ++si)
      for (int i = 0; i < n; ++i) {
        Rng rng = Rng::for_case(seed, fi * 16 + si, static_cast<std::uint64_t>(i));
        auto a = gen::points2(rng, kFamilies[fi]);
        auto b = gen::points3(rng, kFamilies[fi]);
        scale_by_pow2(a, kShifts[si]);
        scale_by_pow2(b, kShifts[si]);
        f(a, b, [&, fi, si] { return show(a) + " " + show(b) + " family=" + std::string(gen::to_string(kFamilies[fi])) +
                                    " shift=" + std::to_string(kShifts[si]); });
      }
  Rng rng(seed);
  for (int i = 0; i < 3 * n; ++i) {
    auto a = near_collinear_full(rng);
    auto b = near_coplanar_full(rng);
    const int e = static_cast<int>(rng.uniform_int(-1000, 1000));
    rescale_to_exponent(a, e);
    rescale_to_exponent(b, e);
    f(a, b, [&] { return show(a) + " " + show(b) + " full-mantissa"; });
  }
}

template <class K>
class MatchesEpeck : public ::testing::Test {
 protected:
  K k{};
  CgalEpeckKernel oracle{};
  template <class Kern>
  static auto P(const Kern& kern, const Point2<double>& p) {
    return Point2<typename Kern::FT>{kern.number(p.x), kern.number(p.y)};
  }
  template <class Kern>
  static auto P(const Kern& kern, const Point3<double>& p) {
    return Point3<typename Kern::FT>{kern.number(p.x), kern.number(p.y), kern.number(p.z)};
  }
  template <class Kern>
  static auto V(const Kern& kern, double x, double y) {
    return sightline::Vector2<typename Kern::FT>{kern.number(x), kern.number(y)};
  }
  template <class Kern>
  static auto V(const Kern& kern, double x, double y, double z) {
    return sightline::Vector3<typename Kern::FT>{kern.number(x), kern.number(y), kern.number(z)};
  }
  template <class Kern>
  static auto H(const Kern& kern, double nx, double ny, double nz, double d) {
    return sightline::Plane3<typename Kern::FT>{{kern.number(nx), kern.number(ny), kern.number(nz)}, kern.number(d)};
  }
};
using OtherExactKernels = ::testing::Types<ExactKernel, FilteredKernel, CgalEpickKernel>;
TYPED_TEST_SUITE(MatchesEpeck, OtherExactKernels);

// Each test body evaluates its predicates in TypeParam and in Epeck on every case.
TYPED_TEST(MatchesEpeck, Orient2dAndOrient3d) {
  Failures f;
  SignCounts counts;
  for_each_case(60, 200, [&](const auto& a, const auto& b, const auto& at) {
    auto o2 = [&](const auto& kern) { return kern.orient2d(this->P(kern, a[0]), this->P(kern, a[1]), this->P(kern, a[2])); };
    auto o3 = [&](const auto& kern) {
      return kern.orient3d(this->P(kern, b[0]), this->P(kern, b[1]), this->P(kern, b[2]), this->P(kern, b[3]));
    };
    const Sign want3 = o3(this->oracle);
    counts.add(want3);
    f.equal(o2(this->k), o2(this->oracle), at);
    f.equal(o3(this->k), want3, at);
  });
  SL_EXPECT_NO_FAILURES(f);
  EXPECT_GT(counts.zero, 100);
  EXPECT_GT(counts.pos, 100);
  EXPECT_GT(counts.neg, 100);
}

TYPED_TEST(MatchesEpeck, SideOfPlane) {
  Failures f;
  for_each_case(61, 150, [&](const auto& a, const auto& b, const auto& at) {
    (void)a;
    auto through = [&](const auto& kern) {
      using FT = typename std::remove_cvref_t<decltype(kern)>::FT;
      return kern.side_of_plane(sightline::PlaneThroughPoints<FT>{this->P(kern, b[0]), this->P(kern, b[1]), this->P(kern, b[2])},
                                this->P(kern, b[3]));
    };
    // A plane with normal b[0] - b[1] (rounded) through b[2] (offset rounded): nearly
    // degenerate at b[2], whose side is then decided by the rounding.
    const double nx = b[0].x - b[1].x, ny = b[0].y - b[1].y, nz = b[0].z - b[1].z;
    const double d = -(nx * b[2].x + ny * b[2].y + nz * b[2].z);
    if (!std::isfinite(d) || (nx == 0 && ny == 0 && nz == 0)) return;
    auto explicit_plane = [&](const auto& kern, const Point3<double>& s) {
      return kern.side_of_plane(this->H(kern, nx, ny, nz, d), this->P(kern, s));
    };
    f.equal(through(this->k), through(this->oracle), at);
    f.equal(explicit_plane(this->k, b[2]), explicit_plane(this->oracle, b[2]), at);
    f.equal(explicit_plane(this->k, b[3]), explicit_plane(this->oracle, b[3]), at);
  });
  SL_EXPECT_NO_FAILURES(f);
}

TYPED_TEST(MatchesEpeck, DotSign) {
  Failures f;
  for_each_case(62, 150, [&](const auto& a, const auto& b, const auto& at) {
    auto d2 = [&](const auto& kern) {
      return kern.dot_sign(this->V(kern, a[1].x - a[0].x, a[1].y - a[0].y), this->V(kern, a[2].x - a[0].x, a[2].y - a[0].y));
    };
    auto perp2 = [&](const auto& kern) {
      return kern.dot_sign(this->V(kern, a[1].x, a[1].y), this->V(kern, -a[2].y, double_ulps(a[1].x, 1)));
    };
    auto d3 = [&](const auto& kern) {
      return kern.dot_sign(this->V(kern, b[0].x, b[0].y, b[0].z), this->V(kern, b[1].x, b[1].y, b[1].z));
    };
    f.equal(d2(this->k), d2(this->oracle), at);
    f.equal(perp2(this->k), perp2(this->oracle), at);
    f.equal(d3(this->k), d3(this->oracle), at);
  });
  SL_EXPECT_NO_FAILURES(f);
}

TYPED_TEST(MatchesEpeck, CompareSquaredDistanceAndCoordinates) {
  Failures f;
  for_each_case(63, 150, [&](const auto& a, const auto& b, const auto& at) {
    auto c2 = [&](const auto& kern) {
      return kern.compare_squared_distance(this->P(kern, a[0]), this->P(kern, a[1]), this->P(kern, a[2]));
    };
    auto c3 = [&](const auto& kern) {
      return kern.compare_squared_distance(this->P(kern, b[0]), this->P(kern, b[1]), this->P(kern, b[2]));
    };
    f.equal(c2(this->k), c2(this->oracle), at);
    f.equal(c3(this->k), c3(this->oracle), at);
    for (int axis = 0; axis < 3; ++axis) {
      f.equal(this->k.compare_coordinate(this->P(this->k, b[0]), this->P(this->k, b[1]), axis),
              this->oracle.compare_coordinate(this->P(this->oracle, b[0]), this->P(this->oracle, b[1]), axis), at);
    }
    f.equal(this->k.compare_coordinate(this->P(this->k, a[0]), this->P(this->k, a[1]), 1),
            this->oracle.compare_coordinate(this->P(this->oracle, a[0]), this->P(this->oracle, a[1]), 1), at);
  });
  SL_EXPECT_NO_FAILURES(f);
}

// The adapters' own contract: input conversion and identity.
TEST(CgalKernels, ConversionsAndErrors) {
  const CgalEpeckKernel epeck;
  const CgalEpickKernel epick;
  for (const double bad : {kNaN, kInf, -kInf}) {
    SL_EXPECT_ERROR(ErrorCode::non_finite, epeck.number(bad));
    SL_EXPECT_ERROR(ErrorCode::non_finite, epick.number(bad));
  }
  bool inexact = true;
  const mpq_class third(1, 3);
  const auto t = epeck.number(third, &inexact);
  EXPECT_FALSE(inexact);
  EXPECT_EQ(epeck.to_rational(t), third);
  EXPECT_EQ(epeck.to_double(t), 1.0 / 3.0);
  EXPECT_EQ(epick.number(third, &inexact), 1.0 / 3.0);
  EXPECT_TRUE(inexact);
  EXPECT_EQ(epeck.to_rational(epeck.number(0x1p-1074)), mpq_class(0x1p-1074));
  SL_EXPECT_ERROR(ErrorCode::out_of_range, epeck.to_double(epeck.number(mpq_class(mpz_class(1) << 1100))));
  EXPECT_EQ(epeck.name(), "cgal-epeck");
  EXPECT_EQ(epick.name(), "cgal-epick");
  EXPECT_TRUE(CgalEpeckKernel::exact_constructions);
  EXPECT_FALSE(CgalEpickKernel::exact_constructions);
  // Exact rationals pass through Epeck exactly: the point (1/3, 2/3) is on the line y = 2x.
  using P2 = Point2<CgalEpeckKernel::FT>;
  EXPECT_EQ(epeck.orient2d(P2{epeck.number(0.0), epeck.number(0.0)}, P2{epeck.number(third), epeck.number(mpq_class(2 * third))},
                           P2{epeck.number(1.0), epeck.number(2.0)}),
            Sign::zero);
}

// zero, one and the unit roundoff (2^-53 for Epick's doubles, 0 for Epeck's exact
// constructions; Epeck's lazy numbers are halved only 200 times).
TEST(CgalKernelConstants, ZeroOneUnitRoundoff) {
  expect_kernel_constants(sightline::CgalEpickKernel{});
  expect_kernel_constants(sightline::CgalEpeckKernel{}, 200);
  EXPECT_EQ(sightline::CgalEpickKernel{}.unit_roundoff(), 0x1p-53);
}

}  // namespace
}  // namespace sltest
