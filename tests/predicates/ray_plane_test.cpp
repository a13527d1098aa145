// predicates/ray_plane.hpp against rationals computed here (Sarrus' rule on the exact
// differences), on random inputs, on inputs that are zero by construction (the ray through
// the line pq, planes crossing where the ray meets them), one ulp off them, and rescaled by
// 2^k; the stage constants the header states; ray_t_upper above the exact t.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include <gmpxx.h>

#include <sightline/fuzz/rng.hpp>
#include <sightline/predicates/ray_plane.hpp>

namespace sightline {
namespace {

using indirect::P3;
using Q3 = std::array<mpq_class, 3>;

Q3 q(const P3& p) { return {mpq_class(p[0]), mpq_class(p[1]), mpq_class(p[2])}; }
Q3 sub(const Q3& a, const Q3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
mpq_class det(const Q3& a, const Q3& b, const Q3& c) {
  return a[0] * b[1] * c[2] + a[1] * b[2] * c[0] + a[2] * b[0] * c[1] - a[2] * b[1] * c[0] - a[1] * b[0] * c[2] - a[0] * b[2] * c[1];
}
Sign sgn_of(const mpq_class& x) { return sgn(x) > 0 ? Sign::positive : (sgn(x) < 0 ? Sign::negative : Sign::zero); }

mpq_class edge_ref(const P3& o, const P3& d, const P3& p, const P3& qq) { return det(sub(q(p), q(o)), sub(q(qq), q(o)), q(d)); }
mpq_class num_ref(const P3& o, const indirect::Tri3& t) { return det(sub(q(t[1]), q(t[0])), sub(q(t[2]), q(t[0])), sub(q(t[0]), q(o))); }
mpq_class den_ref(const P3& d, const indirect::Tri3& t) { return det(sub(q(t[1]), q(t[0])), sub(q(t[2]), q(t[0])), q(d)); }

P3 scaled(const P3& p, int k) { return {std::ldexp(p[0], k), std::ldexp(p[1], k), std::ldexp(p[2], k)}; }
indirect::Tri3 scaled(const indirect::Tri3& t, int k) { return {scaled(t[0], k), scaled(t[1], k), scaled(t[2], k)}; }

void expect_all(const P3& o, const P3& d, const indirect::Tri3& t1, const indirect::Tri3& t2) {
  for (int i = 0; i < 3; ++i) {
    const P3& p = t1[static_cast<std::size_t>(i)];
    const P3& r = t1[static_cast<std::size_t>((i + 1) % 3)];
    EXPECT_EQ(indirect::ray_edge_sign(o, d, p, r), sgn_of(edge_ref(o, d, p, r)));
    for (int kz = 0; kz < 3; ++kz) {
      const int k = (kz + 1 + i % 2) % 3;
      const Q3 qp = q(p), qr = q(r), qd = q(d);
      const mpq_class ref = (qr[k] - qp[k]) * qd[kz] - qd[k] * (qr[kz] - qp[kz]);
      EXPECT_EQ(indirect::sheared_step_sign(d, p, r, k, kz), sgn_of(ref));
    }
  }
  const mpq_class n1 = num_ref(o, t1), d1 = den_ref(d, t1), n2 = num_ref(o, t2), d2 = den_ref(d, t2);
  EXPECT_EQ(indirect::compare_ray_t(o, d, t1, t2), sgn_of(n1 * d2 - n2 * d1));
  if (sgn(d1) != 0) {
    const mpq_class t = n1 / d1;
    EXPECT_EQ(indirect::ray_t(o, d, t1), t);
    // +inf (no bound: N or D overflows at 2^500) prunes nothing and is allowed.
    const double up = indirect::ray_t_upper(o, d, t1);
    if (sgn(t) > 0 && std::isfinite(up)) EXPECT_GE(mpq_class(up), t);
  }
}

TEST(RayPlane, RandomAndDegenerateAgainstRationals) {
  Rng rng(5);
  auto c = [&] { return std::ldexp(static_cast<double>(rng.uniform_int(-(1 << 20), 1 << 20)), -16); };
  auto pt = [&] { return P3{c(), c(), c()}; };
  const std::uint64_t before = indirect::stats.gmp_fallbacks + indirect::stats.expansion_fallbacks + indirect::stats.running_decided;
  for (int i = 0; i < 400; ++i) {
    const indirect::Tri3 t1{pt(), pt(), pt()};
    const indirect::Tri3 t2{pt(), pt(), pt()};
    const P3 o = pt();
    const P3 d = pt();
    // Zero by construction: d = (p - o) + 2 (q - o), the ray meets the line pq (then
    // compare t1 with itself: zero too).
    const P3 dz{(t1[0][0] - o[0]) + 2 * (t1[1][0] - o[0]), (t1[0][1] - o[1]) + 2 * (t1[1][1] - o[1]),
                (t1[0][2] - o[2]) + 2 * (t1[1][2] - o[2])};
    for (int k : {0, -600, 500}) {
      expect_all(scaled(o, k), d, scaled(t1, k), scaled(t2, k));
      expect_all(scaled(o, k), scaled(dz, k), scaled(t1, k), scaled(t1, k));
      EXPECT_EQ(indirect::ray_edge_sign(scaled(o, k), scaled(dz, k), scaled(t1[0], k), scaled(t1[1], k)), Sign::zero);
      const P3 off{std::nextafter(dz[0], INFINITY), dz[1], dz[2]};
      expect_all(scaled(o, k), scaled(off, k), scaled(t1, k), scaled(t1, k));
    }
  }
  // The exact stages were reached (zeros are never certified by a filter).
  EXPECT_GT(indirect::stats.gmp_fallbacks + indirect::stats.expansion_fallbacks + indirect::stats.running_decided, before);
}

// Two planes through one point of the ray: equal t exactly, and a plane moved one ulp.
TEST(RayPlane, PlanesCrossingOnTheRay) {
  const P3 o{0, 0, 0}, d{0x1p-3, 0x1p-5, 1};
  const indirect::Tri3 flat{P3{-2, -2, 1}, P3{2, -2, 1}, P3{0, 2, 1}};
  const indirect::Tri3 slant{P3{-2, -2, -1}, P3{2, -2, -1}, P3{0, 2, 3}};  // z = 1 + y
  const P3 d0{0, 0, 1};
  EXPECT_EQ(indirect::compare_ray_t(o, d0, flat, slant), Sign::zero);
  expect_all(o, d0, flat, slant);
  expect_all(o, d, flat, slant);
  const indirect::Tri3 up{P3{-2, -2, std::nextafter(1.0, 2.0)}, P3{2, -2, 1}, P3{0, 2, 1}};
  expect_all(o, d0, up, flat);
  EXPECT_NE(indirect::compare_ray_t(o, d0, up, flat), Sign::zero);
}

// The constants the precision blocks state, from the expression trees.
TEST(RayPlane, StageConstants) {
  const P3 z{0, 0, 0};
  using E = indirect::detail::FTraits<decltype(indirect::detail::ray_edge_poly(z, z, z, z, indirect::detail::LiftRaw{}))>;
  using S = indirect::detail::FTraits<decltype(indirect::detail::sheared_step_poly(z, z, z, 0, 2, indirect::detail::LiftRaw{}))>;
  EXPECT_EQ(E::K, 8);
  EXPECT_EQ(E::S, 6);
  EXPECT_EQ(E::D, 3);
  EXPECT_EQ(S::K, 4);
  EXPECT_EQ(S::S, 2);
  EXPECT_EQ(S::D, 2);
}

}  // namespace
}  // namespace sightline
