// Ray/triangle predicates on input doubles (issue 11: first_hit under the implicit kernel).
//
// The ray is o + t d, t > 0, with o and d input doubles (d enters every polynomial as the
// difference d - 0). A triangle a, b, c of input points has the plane normal
// n = (b - a) x (c - a); the ray meets that plane at
//     t = N / D,   N = n . (a - o) = det[b - a; c - a; a - o],   D = n . d = det[b - a; c - a; d],
// a point of the input defined by the ray and three points, never rounded: t is decided by
// the signs below and constructed (as a rational) only for an answer.
//
// The watertight test (geom/ray/watertight.hpp) decides on sheared coordinates relative to
// o: x' = A[kx] - (d[kx] / d[kz]) A[kz], y' likewise with ky. With exact arithmetic (the
// exact kernel) its decisions are signs of polynomials in the input:
//   edge function e(P, Q) = P'x Q'y - P'y Q'x = det[P - o; Q - o; d] / |d[kz]|
//     (subtract P[kz] (resp. Q[kz]) times the row d / d[kz] from the rows P - o, Q - o in the
//     frame (kx, ky, kz): the determinant becomes e; that frame is a cyclic permutation of
//     (x, y, z) when d[kz] > 0 and an odd one when kx, ky are swapped for d[kz] < 0, which
//     the sign of d[kz] in the division undoes), so sign e = ray_edge_sign(o, d, P, Q);
//   the top-left rule's Q'y - P'y = ((Q - P)[ky] d[kz] - d[ky] (Q - P)[kz]) / d[kz]: its sign
//     is sheared_step_sign(d, P, Q, ky, kz) times sign d[kz] (the origin cancels);
//   the sum of the three edge functions is D / |d[kz]|, so the edge functions' common sign
//     s is sign D, and t > 0 is sign N = s (N = -orient3d(a, b, c, o), the filtered one);
//   t1 < t2 for two triangles is sign(N1 D2 - N2 D1) sign(D1) sign(D2) < 0 (compare_ray_t).
// Each sign is evaluated by indirect.hpp's stages: stage (a) with the semi-static bound
// derived there (the constants below follow from the expression trees at compile time),
// (a') the running bound, (b) stack expansions where their capacity and range allow, (c)
// scaled-integer GMP. Exact for every finite double input; non-finite input is
// ErrorCode::non_finite.
#pragma once

#include <array>
#include <cmath>
#include <limits>

#include <gmpxx.h>

#include <sightline/predicates/indirect.hpp>
#include <sightline/predicates/sign.hpp>

namespace sightline::indirect {

namespace detail {

template <class Lift>
auto ray_edge_poly(const P3& o, const P3& d, const P3& p, const P3& q, Lift lift) {
  using poly::m;
  auto px = m(lift(p[0]) - lift(o[0])), py = m(lift(p[1]) - lift(o[1])), pz = m(lift(p[2]) - lift(o[2]));
  auto qx = m(lift(q[0]) - lift(o[0])), qy = m(lift(q[1]) - lift(o[1])), qz = m(lift(q[2]) - lift(o[2]));
  auto dx = m(lift(d[0]) - lift(0.0)), dy = m(lift(d[1]) - lift(0.0)), dz = m(lift(d[2]) - lift(0.0));
  return det3(px, py, pz, qx, qy, qz, dx, dy, dz);
}

template <class Lift>
auto sheared_step_poly(const P3& d, const P3& p, const P3& q, int k, int kz, Lift lift) {
  using poly::m;
  auto dk = m(lift(q[k]) - lift(p[k])), dz = m(lift(q[kz]) - lift(p[kz]));
  auto rk = m(lift(d[k]) - lift(0.0)), rz = m(lift(d[kz]) - lift(0.0));
  return m(m(dk * rz) - m(rk * dz));
}

// N = det[b - a; c - a; a - o] and D = det[b - a; c - a; d] of one triangle.
template <class Lift>
auto ray_t_numerator(const P3& o, const P3& a, const P3& b, const P3& c, Lift lift) {
  using poly::m;
  return det3(m(lift(b[0]) - lift(a[0])), m(lift(b[1]) - lift(a[1])), m(lift(b[2]) - lift(a[2])), m(lift(c[0]) - lift(a[0])),
              m(lift(c[1]) - lift(a[1])), m(lift(c[2]) - lift(a[2])), m(lift(a[0]) - lift(o[0])), m(lift(a[1]) - lift(o[1])),
              m(lift(a[2]) - lift(o[2])));
}
template <class Lift>
auto ray_t_denominator(const P3& d, const P3& a, const P3& b, const P3& c, Lift lift) {
  using poly::m;
  return det3(m(lift(b[0]) - lift(a[0])), m(lift(b[1]) - lift(a[1])), m(lift(b[2]) - lift(a[2])), m(lift(c[0]) - lift(a[0])),
              m(lift(c[1]) - lift(a[1])), m(lift(c[2]) - lift(a[2])), m(lift(d[0]) - lift(0.0)), m(lift(d[1]) - lift(0.0)),
              m(lift(d[2]) - lift(0.0)));
}

}  // namespace detail

// A triangle of input points.
using Tri3 = std::array<P3, 3>;

// =======================================================================================
// ray_edge_sign(o, d, p, q) — Exact.
// Contract: the sign of det[p - o; q - o; d]: the sign of the watertight edge function of
//   the edge p -> q for the ray o + t d, as the exact kernel computes it on its exact
//   sheared coordinates (header comment). Zero when the line o + t d meets the line pq or
//   is parallel to it.
// Precision: Exact (tag exact): stage (a), (a'), (b) stack expansions, (c) GMP.
// Bound: degree 3 in input differences, K = 8, S = 6: 48 u (1 + 2^-30) M^3 + 2^-1022 (1 + M)
//   (indirect.hpp's claim, M the largest rounded difference).
// Range: every finite double; expansions for inputs below 2^319 and nonzero ones at least
//   2^-306 (expansion_range_ok<3>), GMP otherwise.
// Source: this header (Woop, Benthin, Wald 2013's edge functions, multiplied out).
inline Sign ray_edge_sign(const P3& o, const P3& d, const P3& p, const P3& q) {
  detail::count_call();
  return detail::sign_of_poly([&] { return std::array{o[0], o[1], o[2], d[0], d[1], d[2], p[0], p[1], p[2], q[0], q[1], q[2], 0.0}; },
                              [&](auto lift) { return detail::ray_edge_poly(o, d, p, q, lift); });
}

// =======================================================================================
// sheared_step_sign(d, p, q, k, kz) — Exact.
// Contract: the sign of (q - p)[k] d[kz] - d[k] (q - p)[kz], k, kz axes (0, 1, 2): times
//   sign d[kz], the sign of q' - p' in sheared coordinate k (the top-left rule's
//   comparisons).
// Precision: Exact: stage (a), (a'), (b), (c). Bound: degree 2, K = 4, S = 2:
//   8 u (1 + 2^-30) M^2 + 2^-1022.
// Range: every finite double (expansions for inputs below 2^479, nonzero ones >= 2^-485).
// Source: this header.
inline Sign sheared_step_sign(const P3& d, const P3& p, const P3& q, int k, int kz) {
  detail::count_call();
  return detail::sign_of_poly([&] { return std::array{d[k], d[kz], p[k], p[kz], q[k], q[kz], 0.0}; },
                              [&](auto lift) { return detail::sheared_step_poly(d, p, q, k, kz, lift); });
}

// =======================================================================================
// compare_ray_t(o, d, t1, t2) — Exact, without the denominators' signs.
// Contract: the sign of N1 D2 - N2 D1 (header comment), so that
//   sign(t1 - t2) = compare_ray_t(...) * sign D1 * sign D2 (both nonzero: the caller has
//   decided that the ray crosses both planes).
// Precision: Exact: stage (a), (a'), then GMP (the expansion capacity of degree 6 products
//   of two 3x3 determinants exceeds the stack budget). Bound: degree 6, K = 18, S = 72:
//   1296 u (1 + 2^-30) M^6 + 2^-1022 (1 + M)^4.
// Range: every finite double.
// Source: this header.
inline Sign compare_ray_t(const P3& o, const P3& d, const Tri3& t1, const Tri3& t2) {
  detail::count_call();
  return detail::sign_of_poly(
      [&] {
        return std::array{o[0],     o[1],     o[2],     d[0],     d[1],     d[2],     t1[0][0], t1[0][1], t1[0][2], t1[1][0], t1[1][1],
                          t1[1][2], t1[2][0], t1[2][1], t1[2][2], t2[0][0], t2[0][1], t2[0][2], t2[1][0], t2[1][1], t2[1][2], t2[2][0],
                          t2[2][1], t2[2][2], 0.0};
      },
      [&](auto lift) {
        using poly::m;
        auto n1 = detail::ray_t_numerator(o, t1[0], t1[1], t1[2], lift), d1 = detail::ray_t_denominator(d, t1[0], t1[1], t1[2], lift);
        auto n2 = detail::ray_t_numerator(o, t2[0], t2[1], t2[2], lift), d2 = detail::ray_t_denominator(d, t2[0], t2[1], t2[2], lift);
        return m(m(n1 * d2) - m(n2 * d1));
      });
}

// =======================================================================================
// ray_t_upper(o, d, tri) — a double >= t = N / D, for a triangle whose plane the ray crosses
//   at t > 0 (the BVH prunes boxes beyond it; +inf when no finite bound is certified).
// Bound: N and D in double with indirect.hpp's running error bounds e_N, e_D (stage a');
//   when |D~| > e_D, t <= (|N~| + e_N) / (|D~| - e_D); the three roundings of that
//   evaluation (a sum, a difference, a quotient: relative error below (1 + u)^2 / (1 - u)
//   < 1 + 4u) and the product with 1 + 2^-49 (one more u) are covered by that factor.
// Range: every finite double (an overflow gives +inf, which prunes nothing).
// Source: this header.
inline double ray_t_upper(const P3& o, const P3& d, const Tri3& t) {
  const detail::Running n = detail::ray_t_numerator(o, t[0], t[1], t[2], detail::LiftRunning{});
  const detail::Running w = detail::ray_t_denominator(d, t[0], t[1], t[2], detail::LiftRunning{});
  const double den = std::fabs(w.v) - w.e;
  const double r = (std::fabs(n.v) + n.e) / den * (1.0 + 0x1p-49);
  if (!(den > 0) || !std::isfinite(r)) return std::numeric_limits<double>::infinity();
  return r;
}

// ray_t(o, d, tri) — Exact: t = N / D as a rational (an answer's construction). D != 0 is
//   the caller's decision (the ray crosses the plane).
inline mpq_class ray_t(const P3& o, const P3& d, const Tri3& t) {
  const mpq_class n = detail::ray_t_numerator(o, t[0], t[1], t[2], detail::LiftRational{});
  const mpq_class w = detail::ray_t_denominator(d, t[0], t[1], t[2], detail::LiftRational{});
  return mpq_class(n / w);
}

}  // namespace sightline::indirect
