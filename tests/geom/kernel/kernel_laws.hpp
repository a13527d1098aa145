// The exact laws every kernel with exact predicates must satisfy, written once as a
// type-parameterised GoogleTest suite (TYPED_TEST_SUITE_P) and instantiated per kernel:
// ExactKernel and FilteredKernel in kernel_laws_test.cpp, CGAL's Epeck and Epick in
// cgal_kernel_test.cpp (the one file that pays for the CGAL headers).
//
// Each law is checked on seeded cases from sightline::gen (random, degenerate and
// near-degenerate families), each case also rescaled by 2^0, 2^-1000 (into the subnormal
// range, inexactly), 2^-400, 2^400 and 2^900 (where naive products overflow); and every
// sign is also compared with an independent mpq reference (tests/support/test_support.hpp).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>

#include <sightline/fuzz/generators.hpp>
#include <sightline/fuzz/rng.hpp>
#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/plane.hpp>
#include <sightline/geom/point.hpp>
#include <sightline/predicates/error.hpp>
#include <sightline/predicates/sign.hpp>

#include "../../support/test_support.hpp"

namespace sltest {

using sightline::opposite;
using sightline::Plane3;
using sightline::PlaneThroughPoints;
using sightline::Rng;
using sightline::Vector2;
using sightline::Vector3;
namespace gen = sightline::gen;

// Extra power-of-two scales applied after the generator's own 2^[-60, 60].
inline constexpr std::array<int, 5> kLawShifts = {0, -1000, -400, 400, 900};

// Calls f(points, family, shift, exact) for n seeded cases per (family, shift); `exact` says
// whether the rescaling kept every coordinate (so exact degeneracy survived it).
template <std::size_t Dim, class F>
void for_each_law_case(std::uint64_t seed, int n, F&& f) {
  for (std::size_t fi = 0; fi < kFamilies.size(); ++fi)
    for (std::size_t si = 0; si < kLawShifts.size(); ++si)
      for (int i = 0; i < n; ++i) {
        Rng rng = Rng::for_case(seed, fi * 16 + si, static_cast<std::uint64_t>(i));
        if constexpr (Dim == 2) {
          auto pts = gen::points2(rng, kFamilies[fi]);
          const bool exact = scale_by_pow2(pts, kLawShifts[si]);
          f(pts, kFamilies[fi], kLawShifts[si], exact);
        } else {
          auto pts = gen::points3(rng, kFamilies[fi]);
          const bool exact = scale_by_pow2(pts, kLawShifts[si]);
          f(pts, kFamilies[fi], kLawShifts[si], exact);
        }
      }
}

template <class P, std::size_t N>
std::string where(const std::array<P, N>& pts, gen::Family fam, int shift) {
  return show(pts) + " family=" + std::string(gen::to_string(fam)) + " shift=" + std::to_string(shift);
}

template <class K>
class KernelLaws : public ::testing::Test {
 protected:
  using FT = typename K::FT;
  K k{};

  FT N(double x) const { return k.number(x); }
  Point2<FT> P(const Point2<double>& p) const { return {N(p.x), N(p.y)}; }
  Point3<FT> P(const Point3<double>& p) const { return {N(p.x), N(p.y), N(p.z)}; }
  Vector2<FT> V(double x, double y) const { return {N(x), N(y)}; }
  Vector3<FT> V(double x, double y, double z) const { return {N(x), N(y), N(z)}; }
  Plane3<FT> H(double nx, double ny, double nz, double d) const { return {{N(nx), N(ny), N(nz)}, N(d)}; }
};

TYPED_TEST_SUITE_P(KernelLaws);

// orient2d: the reference sign; invariant under the cyclic permutations (p,q,r)->(q,r,p),
// sign-flipping under the odd ones; zero on exactly collinear input.
TYPED_TEST_P(KernelLaws, Orient2dPermutationsAndReference) {
  Failures f;
  SignCounts counts;
  int degenerate_checked = 0;
  for_each_law_case<2>(11, 300, [&](const auto& d, gen::Family fam, int shift, bool exact) {
    const auto p = this->P(d[0]), q = this->P(d[1]), r = this->P(d[2]);
    const auto at = [&] { return where(d, fam, shift); };
    const Sign s = this->k.orient2d(p, q, r);
    counts.add(s);
    f.equal(s, ref_orient2d(d[0], d[1], d[2]), at);
    f.equal(this->k.orient2d(q, r, p), s, at);
    f.equal(this->k.orient2d(r, p, q), s, at);
    f.equal(this->k.orient2d(q, p, r), opposite(s), at);
    f.equal(this->k.orient2d(p, r, q), opposite(s), at);
    f.equal(this->k.orient2d(r, q, p), opposite(s), at);
    if (fam == gen::Family::degenerate && exact) {
      f.equal(s, Sign::zero, at);
      ++degenerate_checked;
    }
  });
  SL_EXPECT_NO_FAILURES(f);
  EXPECT_GT(counts.neg, 0);
  EXPECT_GT(counts.pos, 0);
  EXPECT_GT(counts.zero, 0);
  EXPECT_GT(degenerate_checked, 500);
}

// orient2d on repeated points, and exhaustively on a 4x4 integer grid (every triple, so every
// collinear one) at scales from the subnormal 2^-1074 to 2^1020.
TYPED_TEST_P(KernelLaws, Orient2dDegenerate) {
  Failures f;
  Rng rng(12);
  for (int i = 0; i < 2000; ++i) {
    const Point2<double> a{gen::uniform_coordinate(rng), gen::uniform_coordinate(rng)};
    const Point2<double> b{gen::uniform_coordinate(rng), gen::uniform_coordinate(rng)};
    const auto at = [&] { return show_all(a, b); };
    const auto A = this->P(a), B = this->P(b);
    f.equal(this->k.orient2d(A, A, A), Sign::zero, at);
    f.equal(this->k.orient2d(A, A, B), Sign::zero, at);
    f.equal(this->k.orient2d(A, B, A), Sign::zero, at);
    f.equal(this->k.orient2d(B, A, A), Sign::zero, at);
    f.equal(this->k.orient2d(A, B, B), Sign::zero, at);
  }
  int zeros = 0;
  for (const int e : {-1074, -600, 0, 600, 1020}) {
    std::array<Point2<double>, 16> grid;
    for (int i = 0; i < 16; ++i) grid[i] = {std::ldexp(i % 4, e), std::ldexp(i / 4, e)};
    for (int a = 0; a < 16; ++a)
      for (int b = 0; b < 16; ++b)
        for (int c = 0; c < 16; ++c) {
          const long long ux = b % 4 - a % 4, uy = b / 4 - a / 4, vx = c % 4 - a % 4, vy = c / 4 - a / 4;
          const Sign want = sign_of_int(ux * vy - uy * vx);
          zeros += want == Sign::zero;
          f.equal(this->k.orient2d(this->P(grid[a]), this->P(grid[b]), this->P(grid[c])), want,
                  [&] { return show_all(grid[a], grid[b], grid[c]); });
        }
  }
  SL_EXPECT_NO_FAILURES(f);
  EXPECT_GT(zeros, 5 * 16 * 16);  // at least the repeated-point triples
}

// orient3d: the reference sign; all 24 permutations of (p, q, r, s), the 12 even ones keep the
// sign and the 12 odd ones flip it; zero on exactly coplanar input.
TYPED_TEST_P(KernelLaws, Orient3dPermutationsAndReference) {
  Failures f;
  SignCounts counts;
  int degenerate_checked = 0;
  for_each_law_case<3>(13, 120, [&](const auto& d, gen::Family fam, int shift, bool exact) {
    const std::array<Point3<typename TestFixture::FT>, 4> pts = {this->P(d[0]), this->P(d[1]), this->P(d[2]),
                                                                   this->P(d[3])};
    const auto at = [&] { return where(d, fam, shift); };
    const Sign s = this->k.orient3d(pts[0], pts[1], pts[2], pts[3]);
    counts.add(s);
    f.equal(s, ref_orient3d(d[0], d[1], d[2], d[3]), at);
    std::array<int, 4> perm = {0, 1, 2, 3};
    while (std::next_permutation(perm.begin(), perm.end())) {
      int inversions = 0;
      for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j) inversions += perm[i] > perm[j];
      const Sign want = inversions % 2 == 0 ? s : opposite(s);
      f.equal(this->k.orient3d(pts[perm[0]], pts[perm[1]], pts[perm[2]], pts[perm[3]]), want,
              [&] { return at() + " perm=" + std::to_string(perm[0]) + std::to_string(perm[1]) +
                           std::to_string(perm[2]) + std::to_string(perm[3]); });
    }
    if (fam == gen::Family::degenerate && exact) {
      f.equal(s, Sign::zero, at);
      ++degenerate_checked;
    }
  });
  SL_EXPECT_NO_FAILURES(f);
  EXPECT_GT(counts.neg, 0);
  EXPECT_GT(counts.pos, 0);
  EXPECT_GT(counts.zero, 0);
  EXPECT_GT(degenerate_checked, 200);
}

// orient3d on repeated points (every 4-tuple drawn from 3 points repeats one) and on random
// 4-tuples of a 3x3x3 integer grid (many coplanar) at scales 2^-1074 .. 2^1000.
TYPED_TEST_P(KernelLaws, Orient3dDegenerate) {
  Failures f;
  Rng rng(14);
  for (int i = 0; i < 60; ++i) {
    std::array<Point3<double>, 3> d;
    for (auto& p : d) p = {gen::uniform_coordinate(rng), gen::uniform_coordinate(rng), gen::uniform_coordinate(rng)};
    const std::array<Point3<typename TestFixture::FT>, 3> pts = {this->P(d[0]), this->P(d[1]), this->P(d[2])};
    for (int t = 0; t < 81; ++t) {
      const int a = t % 3, b = t / 3 % 3, c = t / 9 % 3, e = t / 27;
      f.equal(this->k.orient3d(pts[a], pts[b], pts[c], pts[e]), Sign::zero, [&] { return show(d) + " tuple " + std::to_string(t); });
    }
  }
  int zeros = 0;
  for (const int e : {-1074, -500, 0, 300, 1000}) {
    for (int i = 0; i < 2000; ++i) {
      std::array<std::array<long long, 3>, 4> g;
      std::array<Point3<double>, 4> d;
      for (int j = 0; j < 4; ++j) {
        for (auto& c : g[j]) c = rng.uniform_int(0, 2);
        d[j] = {std::ldexp(g[j][0], e), std::ldexp(g[j][1], e), std::ldexp(g[j][2], e)};
      }
      long long u[3], v[3], w[3];
      for (int c = 0; c < 3; ++c) u[c] = g[1][c] - g[0][c], v[c] = g[2][c] - g[0][c], w[c] = g[3][c] - g[0][c];
      const long long det = u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
                            u[2] * (v[0] * w[1] - v[1] * w[0]);
      zeros += det == 0;
      f.equal(this->k.orient3d(this->P(d[0]), this->P(d[1]), this->P(d[2]), this->P(d[3])), sign_of_int(det),
              [&] { return show(d); });
    }
  }
  SL_EXPECT_NO_FAILURES(f);
  EXPECT_GT(zeros, 1000);
}

// side_of_plane(PlaneThroughPoints) is orient3d; side_of_plane(Plane3{n, d}) with the exact
// normal n = (q - p) x (r - p) and offset d = -n . p of integer points is orient3d too (at
// scales where n and d stay exact); random planes match the reference and flip with (-n, -d).
TYPED_TEST_P(KernelLaws, SideOfPlaneAgreesWithOrient3d) {
  Failures f;
  for_each_law_case<3>(15, 120, [&](const auto& d, gen::Family fam, int shift, bool) {
    const auto p = this->P(d[0]), q = this->P(d[1]), r = this->P(d[2]), s = this->P(d[3]);
    f.equal(this->k.side_of_plane(PlaneThroughPoints<typename TestFixture::FT>{p, q, r}, s), this->k.orient3d(p, q, r, s),
            [&] { return where(d, fam, shift); });
  });
  Rng rng(16);
  SignCounts counts;
  for (const int e : {-300, 0, 300}) {
    for (int i = 0; i < 3000; ++i) {
      std::array<std::array<long long, 3>, 4> g;
      for (auto& pt : g)
        for (auto& c : pt) c = rng.uniform_int(-(1 << 10), 1 << 10);
      if (i % 3 == 0) {  // s exactly on the plane: s = p + a (q - p) + b (r - p)
        const long long a = rng.uniform_int(-3, 3), b = rng.uniform_int(-3, 3);
        for (int c = 0; c < 3; ++c) g[3][c] = g[0][c] + a * (g[1][c] - g[0][c]) + b * (g[2][c] - g[0][c]);
      }
      long long u[3], v[3];
      for (int c = 0; c < 3; ++c) u[c] = g[1][c] - g[0][c], v[c] = g[2][c] - g[0][c];
      const long long n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
      const long long off = -(n[0] * g[0][0] + n[1] * g[0][1] + n[2] * g[0][2]);
      const long long val = n[0] * g[3][0] + n[1] * g[3][1] + n[2] * g[3][2] + off;
      if (n[0] == 0 && n[1] == 0 && n[2] == 0) continue;
      std::array<Point3<double>, 4> d;
      for (int j = 0; j < 4; ++j) d[j] = {std::ldexp(g[j][0], e), std::ldexp(g[j][1], e), std::ldexp(g[j][2], e)};
      // Scaling points by 2^e scales n by 2^2e and d by 2^3e: all exact here.
      const auto h = this->H(std::ldexp(n[0], 2 * e), std::ldexp(n[1], 2 * e), std::ldexp(n[2], 2 * e), std::ldexp(off, 3 * e));
      const auto P0 = this->P(d[0]), P1 = this->P(d[1]), P2 = this->P(d[2]), S = this->P(d[3]);
      const auto at = [&] { return show(d) + " e=" + std::to_string(e); };
      const Sign side = this->k.side_of_plane(h, S);
      counts.add(side);
      f.equal(side, sign_of_int(val), at);
      f.equal(side, this->k.orient3d(P0, P1, P2, S), at);
      f.equal(this->k.side_of_plane(h, P0), Sign::zero, at);
      f.equal(this->k.side_of_plane(h, P2), Sign::zero, at);
    }
  }
  // Random planes with full-mantissa normals and offsets across scales.
  for (int i = 0; i < 6000; ++i) {
    const int en = static_cast<int>(rng.uniform_int(-500, 500)), es = static_cast<int>(rng.uniform_int(-500, 480));
    const double nx = full_mantissa(rng, en), ny = full_mantissa(rng, en - 3), nz = full_mantissa(rng, en + 2);
    const Point3<double> s{full_mantissa(rng, es), full_mantissa(rng, es + 1), full_mantissa(rng, es - 2)};
    // An offset that nearly cancels n . s half of the time.
    double d = full_mantissa(rng, en + es + 1);
    if (i % 2 == 0) d = -(nx * s.x + ny * s.y + nz * s.z);
    const auto at = [&] { return show_all(nx, ny, nz, d, s); };
    const Sign side = this->k.side_of_plane(this->H(nx, ny, nz, d), this->P(s));
    counts.add(side);
    f.equal(side, ref_plane(nx, ny, nz, d, s), at);
    f.equal(this->k.side_of_plane(this->H(-nx, -ny, -nz, -d), this->P(s)), opposite(side), at);
  }
  SL_EXPECT_NO_FAILURES(f);
  EXPECT_GT(counts.zero, 1000);
  EXPECT_GT(counts.pos, 1000);
  EXPECT_GT(counts.neg, 1000);
}

// dot_sign: the reference; symmetric; antisymmetric under negation of one argument; positive
// on a . a for a != 0; exactly zero on constructed perpendicular pairs, nonzero a few ulps off.
TYPED_TEST_P(KernelLaws, DotSignLaws) {
  Failures f;
  SignCounts counts;
  for_each_law_case<3>(17, 200, [&](const auto& d, gen::Family fam, int shift, bool) {
    const auto at = [&] { return where(d, fam, shift); };
    // 2D from the first two points' coordinates, 3D from differences-free raw coordinates.
    const double ax = d[0].x, ay = d[0].y, az = d[0].z, bx = d[1].x, by = d[1].y, bz = d[1].z;
    const auto a2 = this->V(ax, ay), b2 = this->V(bx, by), na2 = this->V(-ax, -ay);
    const Sign s2 = this->k.dot_sign(a2, b2);
    counts.add(s2);
    f.equal(s2, ref_dot2(ax, ay, bx, by), at);
    f.equal(this->k.dot_sign(b2, a2), s2, at);
    f.equal(this->k.dot_sign(na2, b2), opposite(s2), at);
    f.equal(this->k.dot_sign(a2, a2), (ax == 0 && ay == 0) ? Sign::zero : Sign::positive, at);
    const auto perp2 = this->V(-ay, ax);
    f.equal(this->k.dot_sign(a2, perp2), Sign::zero, at);
    const double ny = double_ulps(ax, 1);  // a few ulps off perpendicular
    f.equal(this->k.dot_sign(a2, this->V(-ay, ny)), ref_dot2(ax, ay, -ay, ny), at);

    const auto a3 = this->V(ax, ay, az), b3 = this->V(bx, by, bz), na3 = this->V(-ax, -ay, -az);
    const Sign s3 = this->k.dot_sign(a3, b3);
    counts.add(s3);
    f.equal(s3, ref_dot3(ax, ay, az, bx, by, bz), at);
    f.equal(this->k.dot_sign(b3, a3), s3, at);
    f.equal(this->k.dot_sign(na3, b3), opposite(s3), at);
    f.equal(this->k.dot_sign(a3, a3), (ax == 0 && ay == 0 && az == 0) ? Sign::zero : Sign::positive, at);
    f.equal(this->k.dot_sign(a3, this->V(-ay, ax, 0.0)), Sign::zero, at);
    f.equal(this->k.dot_sign(a3, this->V(0.0, -az, ay)), Sign::zero, at);
    f.equal(this->k.dot_sign(a3, this->V(az, 0.0, -ax)), Sign::zero, at);
    const double off = double_ulps(ay, -2);
    f.equal(this->k.dot_sign(a3, this->V(0.0, -az, off)), ref_dot3(ax, ay, az, 0.0, -az, off), at);
  });
  SL_EXPECT_NO_FAILURES(f);
  EXPECT_GT(counts.neg, 0);
  EXPECT_GT(counts.pos, 0);
}

// compare_squared_distance: the reference; antisymmetric in (q, r); zero for q == r and for
// constructed equidistant pairs (reflection 2p - q, rotation of q - p by 90 degrees or by a
// cyclic shift of coordinates, whenever those are exact); transitive.
TYPED_TEST_P(KernelLaws, CompareSquaredDistanceLaws) {
  Failures f;
  SignCounts counts;
  int equidistant = 0;
  for_each_law_case<2>(18, 200, [&](const auto& d, gen::Family fam, int shift, bool) {
    const auto at = [&] { return where(d, fam, shift); };
    const auto p = this->P(d[0]), q = this->P(d[1]), r = this->P(d[2]);
    const Sign s = this->k.compare_squared_distance(p, q, r);
    counts.add(s);
    f.equal(s, ref_csd2(d[0], d[1], d[2]), at);
    f.equal(this->k.compare_squared_distance(p, r, q), opposite(s), at);
    f.equal(this->k.compare_squared_distance(p, q, q), Sign::zero, at);
    f.equal(this->k.compare_squared_distance(p, p, q), d[0].x == d[1].x && d[0].y == d[1].y ? Sign::zero : Sign::negative, at);
    // Equidistant constructions, used only when computed exactly in double.
    const Point2<double> refl{2 * d[0].x - d[1].x, 2 * d[0].y - d[1].y};
    const Point2<double> rot{d[0].x - (d[1].y - d[0].y), d[0].y + (d[1].x - d[0].x)};
    for (const auto& e : {refl, rot}) {
      if (!std::isfinite(e.x) || !std::isfinite(e.y) || ref_csd2(d[0], d[1], e) != Sign::zero) continue;
      ++equidistant;
      f.equal(this->k.compare_squared_distance(p, q, this->P(e)), Sign::zero, at);
      const Point2<double> nudged{double_ulps(e.x, 1), e.y};
      f.equal(this->k.compare_squared_distance(p, q, this->P(nudged)), ref_csd2(d[0], d[1], nudged), at);
    }
  });
  for_each_law_case<3>(19, 150, [&](const auto& d, gen::Family fam, int shift, bool) {
    const auto at = [&] { return where(d, fam, shift); };
    const auto p = this->P(d[0]), q = this->P(d[1]), r = this->P(d[2]), t = this->P(d[3]);
    const Sign a = this->k.compare_squared_distance(p, q, r);
    const Sign b = this->k.compare_squared_distance(p, r, t);
    const Sign c = this->k.compare_squared_distance(p, q, t);
    counts.add(a);
    f.equal(a, ref_csd3(d[0], d[1], d[2]), at);
    f.equal(this->k.compare_squared_distance(p, r, q), opposite(a), at);
    f.equal(this->k.compare_squared_distance(p, t, t), Sign::zero, at);
    // Transitivity of <= and of ==.
    if (a != Sign::positive && b != Sign::positive) f.check(c != Sign::positive, [&] { return "transitivity " + at(); });
    if (a == Sign::zero && b == Sign::zero) f.equal(c, Sign::zero, at);
    const Point3<double> cyc{d[0].x + (d[1].y - d[0].y), d[0].y + (d[1].z - d[0].z), d[0].z + (d[1].x - d[0].x)};
    if (std::isfinite(cyc.x) && std::isfinite(cyc.y) && std::isfinite(cyc.z) && ref_csd3(d[0], d[1], cyc) == Sign::zero) {
      ++equidistant;
      f.equal(this->k.compare_squared_distance(p, q, this->P(cyc)), Sign::zero, at);
    }
  });
  SL_EXPECT_NO_FAILURES(f);
  EXPECT_GT(counts.neg, 0);
  EXPECT_GT(counts.pos, 0);
  EXPECT_GT(equidistant, 1000);
}

// compare_coordinate is exact: it equals the comparison of the input doubles, for neighbours
// one ulp apart, subnormals, zeros of both signs and the extremes; an axis out of range is a
// bad_argument Error.
TYPED_TEST_P(KernelLaws, CompareCoordinateIsExact) {
  Failures f;
  Rng rng(20);
  auto value = [&]() -> double {
    switch (rng.uniform_int(0, 5)) {
      case 0: return 0.0;
      case 1: return std::ldexp(static_cast<double>(rng.uniform_int(-(1ll << 52), 1ll << 52)), -1074);  // subnormal
      case 2: return full_mantissa(rng, static_cast<int>(rng.uniform_int(-1022, 1023)));
      case 3: return rng.coin() ? std::numeric_limits<double>::max() : -std::numeric_limits<double>::denorm_min();
      default: return full_mantissa(rng, static_cast<int>(rng.uniform_int(-4, 4)));
    }
  };
  for (int i = 0; i < 20000; ++i) {
    const double a = value();
    double b;
    switch (rng.uniform_int(0, 4)) {
      case 0: b = a; break;
      case 1: b = std::nextafter(a, kInf); break;
      case 2: b = std::nextafter(a, -kInf); break;
      case 3: b = -a; break;
      default: b = value(); break;
    }
    if (!std::isfinite(b)) b = a;
    const Sign want = a < b ? Sign::negative : (b < a ? Sign::positive : Sign::zero);
    const double o = gen::uniform_coordinate(rng);
    const auto at = [&] { return show_all(a, b); };
    f.equal(this->k.compare_coordinate(this->P(Point2<double>{a, o}), this->P(Point2<double>{b, -o}), 0), want, at);
    f.equal(this->k.compare_coordinate(this->P(Point2<double>{o, a}), this->P(Point2<double>{o, b}), 1), want, at);
    f.equal(this->k.compare_coordinate(this->P(Point2<double>{o, b}), this->P(Point2<double>{o, a}), 1), opposite(want), at);
    for (int axis = 0; axis < 3; ++axis) {
      Point3<double> u{o, -o, 2 * o}, v = u;
      (axis == 0 ? u.x : axis == 1 ? u.y : u.z) = a;
      (axis == 0 ? v.x : axis == 1 ? v.y : v.z) = b;
      f.equal(this->k.compare_coordinate(this->P(u), this->P(v), axis), want, at);
    }
  }
  SL_EXPECT_NO_FAILURES(f);
  const auto p2 = this->P(Point2<double>{1, 2});
  const auto p3 = this->P(Point3<double>{1, 2, 3});
  SL_EXPECT_ERROR(sightline::ErrorCode::bad_argument, this->k.compare_coordinate(p2, p2, 2));
  SL_EXPECT_ERROR(sightline::ErrorCode::bad_argument, this->k.compare_coordinate(p2, p2, -1));
  SL_EXPECT_ERROR(sightline::ErrorCode::bad_argument, this->k.compare_coordinate(p3, p3, 3));
  SL_EXPECT_ERROR(sightline::ErrorCode::bad_argument, this->k.compare_coordinate(p3, p3, -1));
}

// The orientation conventions on literal cases: counter-clockwise is positive; s above the
// counter-clockwise triangle (p, q, r) seen from +z is positive; planes point along n.
TYPED_TEST_P(KernelLaws, Conventions) {
  const auto& k = this->k;
  using P2 = Point2<double>;
  using P3 = Point3<double>;
  EXPECT_EQ(k.orient2d(this->P(P2{0, 0}), this->P(P2{1, 0}), this->P(P2{0, 1})), Sign::positive);
  EXPECT_EQ(k.orient2d(this->P(P2{0, 0}), this->P(P2{0, 1}), this->P(P2{1, 0})), Sign::negative);
  EXPECT_EQ(k.orient3d(this->P(P3{0, 0, 0}), this->P(P3{1, 0, 0}), this->P(P3{0, 1, 0}), this->P(P3{0, 0, 1})), Sign::positive);
  EXPECT_EQ(k.orient3d(this->P(P3{0, 0, 0}), this->P(P3{1, 0, 0}), this->P(P3{0, 1, 0}), this->P(P3{0, 0, -1})), Sign::negative);
  EXPECT_EQ(k.side_of_plane(this->H(0, 0, 1, -1), this->P(P3{5, 5, 2})), Sign::positive);
  EXPECT_EQ(k.side_of_plane(this->H(0, 0, 1, -1), this->P(P3{5, 5, 1})), Sign::zero);
  EXPECT_EQ(k.side_of_plane(this->H(0, 0, 1, -1), this->P(P3{5, 5, 0})), Sign::negative);
  EXPECT_EQ(k.dot_sign(this->V(1, 0), this->V(1, 1)), Sign::positive);
  EXPECT_EQ(k.dot_sign(this->V(1, 0), this->V(-1, 1)), Sign::negative);
  EXPECT_EQ(k.compare_squared_distance(this->P(P2{0, 0}), this->P(P2{1, 0}), this->P(P2{2, 0})), Sign::negative);
  EXPECT_EQ(k.compare_squared_distance(this->P(P3{0, 0, 0}), this->P(P3{0, 0, 3}), this->P(P3{1, 1, 1})), Sign::positive);
  EXPECT_EQ(k.compare_coordinate(this->P(P2{1, 5}), this->P(P2{2, 0}), 0), Sign::negative);
  EXPECT_EQ(k.compare_coordinate(this->P(P2{1, 5}), this->P(P2{2, 0}), 1), Sign::positive);
  EXPECT_TRUE(TypeParam::predicate_tag != sightline::PrecisionTag::inexact) << "the laws are for exact predicates";
}

REGISTER_TYPED_TEST_SUITE_P(KernelLaws, Orient2dPermutationsAndReference, Orient2dDegenerate,
                            Orient3dPermutationsAndReference, Orient3dDegenerate, SideOfPlaneAgreesWithOrient3d,
                            DotSignLaws, CompareSquaredDistanceLaws, CompareCoordinateIsExact, Conventions);

}  // namespace sltest
