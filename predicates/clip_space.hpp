// Indirect predicates of homogeneous frustum clipping (geom/clip/frustum_clip.hpp under the
// implicit kernel): the side of a clip plane on which a constructed clip-space vertex lies,
// decided on the input doubles that define the vertex.
//
// A clip plane h is the affine function f_h of a clip-space point p = (x, y, z, w):
//   f_0 = w + x, f_1 = w - x, f_2 = w + y, f_3 = w - y, f_4 = w + z, f_5 = w - z, f_6 = z
// (inside: f_h >= 0; f_6 is the near plane of the zero-to-one depth range). Each value is
// a difference of two input numbers (w - (-x), ..., z - 0; negation is exact), so the
// polynomials below are written over differences of inputs, as indirect.hpp requires, and
// get its stages: semi-static filter, running error bound, stack expansions, GMP.
//
// A clipped planar polygon's vertices are of three kinds (in its own plane every vertex is
// the meeting of two lines, each an input edge's line or the polygon plane's trace on a
// clip plane, so a cut of a cut is again of one of these kinds):
//   input   an input vertex;
//   edge    the input edge (p, q) cut by plane i: X = p + t (q - p), t = f_i(p) / (f_i(p) - f_i(q));
//   corner  the plane of input points a, b, c cut by planes i and j:
//           X = alpha a + beta b + gamma c, alpha + beta + gamma = 1, f_i(X) = f_j(X) = 0.
// Since every f_h is affine, with A_h = f_h(p), B_h = f_h(q) (edge) and A_h, B_h, C_h the
// values at a, b, c (corner), by Cramer's rule
//   f_k(edge)   = (A_i B_k - A_k B_i) / (A_i - B_i),
//   f_k(corner) = det[A_i B_i C_i; A_j B_j C_j; A_k B_k C_k] / det[A_i B_i C_i; A_j B_j C_j; 1 1 1].
// The denominators' signs are decided once, when the vertex is built (edge_denominator,
// corner_denominator); a zero denominator is a vertex that does not exist (the kernel's
// ErrorCode::degenerate), which a cut of an edge whose endpoints lie strictly on opposite
// sides never builds.
//
// Precision (every predicate below): exact for every finite double input.
//   edge numerator      degree 2 in the input differences, 2 monomials;
//   edge denominator    the sign of f_i(p), compared doubles (see edge_denominator);
//   corner numerator    degree 3, 6 monomials (indirect::detail::det3's pairing);
//   corner denominator  degree 2, 6 monomials (the three 2 x 2 minors of rows i and j).
// Their semi-static bounds are indirect.hpp's (derived there once for every polynomial
// written over Raw differences); its stages (a') running bound, (b) expansions and (c) GMP
// decide the rest, and count in indirect::stats. Non-finite inputs are ErrorCode::non_finite.
// Source: this header; the stages are Attene 2020's.
#pragma once

#include <array>
#include <string>

#include <gmpxx.h>

#include <sightline/predicates/error.hpp>
#include <sightline/predicates/indirect.hpp>
#include <sightline/predicates/sign.hpp>

namespace sightline::clip_space {

using P4 = std::array<double, 4>;  // x, y, z, w
constexpr int kPlanes = 7;

// f_h(p) as the difference (first - second) of two input numbers.
[[gnu::always_inline]] inline std::array<double, 2> plane_terms(const P4& p, int h) {
  switch (h) {
    case 0: return {p[3], -p[0]};
    case 1: return {p[3], p[0]};
    case 2: return {p[3], -p[1]};
    case 3: return {p[3], p[1]};
    case 4: return {p[3], -p[2]};
    case 5: return {p[3], p[2]};
    default: return {p[2], 0.0};
  }
}

template <class Lift>
[[gnu::always_inline]] inline auto plane_value(const P4& p, int h, Lift lift) {
  const auto t = plane_terms(p, h);
  return poly::m(lift(t[0]) - lift(t[1]));
}

// f_h(p) exactly, as a rational.
inline mpq_class exact_value(const P4& p, int h) {
  const auto t = plane_terms(p, h);
  return mpq_class(mpq_class(t[0]) - mpq_class(t[1]));
}

// sign(f_h(p)) of an input point: one comparison of doubles, exact.
[[gnu::always_inline]] inline Sign input_side(const P4& p, int h) {
  const auto t = plane_terms(p, h);
  return t[0] > t[1] ? Sign::positive : (t[0] < t[1] ? Sign::negative : Sign::zero);
}

namespace detail {
[[noreturn, gnu::cold, gnu::noinline]] inline void throw_no_plane(int h) {
  throw Error(ErrorCode::internal, "clip_space: no clip plane " + std::to_string(h));
}
[[gnu::always_inline]] inline void check_plane(int h) {
  if (h < 0 || h >= kPlanes) [[unlikely]] throw_no_plane(h);
}
template <std::size_t N>
std::array<double, 4 * N> inputs(const std::array<const P4*, N>& pts) {
  std::array<double, 4 * N> in{};
  for (std::size_t i = 0; i < N; ++i)
    for (std::size_t a = 0; a < 4; ++a) in[4 * i + a] = (*pts[i])[a];
  return in;
}
}  // namespace detail

// sign(A_i - B_i) of the input edge (p, q) cut by plane i. A clipped polygon's edge on
// the line of (p, q) is a piece of the segment, so when its endpoints lie strictly on
// opposite sides of plane i the crossing is strictly inside (p, q), and f_i(p), f_i(q) are
// strictly opposite too: the sign is f_i(p)'s, two compared doubles. Zero when they are
// not strictly opposite (no such cut exists).
inline Sign edge_denominator(const P4& p, const P4& q, int i) {
  detail::check_plane(i);
  const Sign sp = input_side(p, i), sq = input_side(q, i);
  return to_int(sp) * to_int(sq) < 0 ? sp : Sign::zero;
}

// sign(A_i B_k - A_k B_i): times edge_denominator, the side of plane k of the edge cut.
inline Sign edge_numerator(const P4& p, const P4& q, int i, int k) {
  detail::check_plane(i), detail::check_plane(k);
  return indirect::detail::sign_of_poly([&] { return detail::inputs<2>({&p, &q}); }, [&](auto lift) {
    using poly::m;
    return m(m(plane_value(p, i, lift) * plane_value(q, k, lift)) - m(plane_value(p, k, lift) * plane_value(q, i, lift)));
  });
}

// sign(det[A_i B_i C_i; A_j B_j C_j; 1 1 1]) of the corner of plane (a, b, c) with planes
// i and j: zero when the two traces are parallel in the polygon's plane (no corner).
inline Sign corner_denominator(const P4& a, const P4& b, const P4& c, int i, int j) {
  detail::check_plane(i), detail::check_plane(j);
  return indirect::detail::sign_of_poly([&] { return detail::inputs<3>({&a, &b, &c}); }, [&](auto lift) __attribute__((always_inline)) {
    using poly::m;
    auto ai = plane_value(a, i, lift), bi = plane_value(b, i, lift), ci = plane_value(c, i, lift);
    auto aj = plane_value(a, j, lift), bj = plane_value(b, j, lift), cj = plane_value(c, j, lift);
    // Expanded along the row of ones: (B_i C_j - C_i B_j) - (A_i C_j - C_i A_j) + (A_i B_j - B_i A_j).
    return m(m(m(m(bi * cj) - m(ci * bj)) - m(m(ai * cj) - m(ci * aj))) + m(m(ai * bj) - m(bi * aj)));
  });
}

// sign(det[A_i B_i C_i; A_j B_j C_j; A_k B_k C_k]): times corner_denominator, the side of
// plane k of the corner.
inline Sign corner_numerator(const P4& a, const P4& b, const P4& c, int i, int j, int k) {
  detail::check_plane(i), detail::check_plane(j), detail::check_plane(k);
  return indirect::detail::sign_of_poly([&] { return detail::inputs<3>({&a, &b, &c}); }, [&](auto lift) __attribute__((always_inline)) {
    return indirect::detail::det3(plane_value(a, i, lift), plane_value(b, i, lift), plane_value(c, i, lift), plane_value(a, j, lift),
                                  plane_value(b, j, lift), plane_value(c, j, lift), plane_value(a, k, lift), plane_value(b, k, lift),
                                  plane_value(c, k, lift));
  });
}

// The exact barycentric weights of the corner (alpha, beta, gamma on a, b, c), by Cramer's
// rule in rationals; Error(degenerate) when it does not exist.
inline std::array<mpq_class, 3> corner_weights(const P4& a, const P4& b, const P4& c, int i, int j) {
  const mpq_class ai = exact_value(a, i), bi = exact_value(b, i), ci = exact_value(c, i);
  const mpq_class aj = exact_value(a, j), bj = exact_value(b, j), cj = exact_value(c, j);
  // [ai bi ci; aj bj cj; 1 1 1] (alpha beta gamma)^T = (0 0 1)^T.
  const mpq_class d = (bi * cj - ci * bj) - (ai * cj - ci * aj) + (ai * bj - bi * aj);
  if (sgn(d) == 0) throw Error(ErrorCode::degenerate, "clip_space: a corner of two clip planes whose traces are parallel");
  return {mpq_class((bi * cj - ci * bj) / d), mpq_class((ci * aj - ai * cj) / d), mpq_class((ai * bj - bi * aj) / d)};
}

// The exact parameter t of the edge cut: X = p + t (q - p); Error(degenerate) when A_i = B_i.
inline mpq_class edge_parameter(const P4& p, const P4& q, int i) {
  const mpq_class ap = exact_value(p, i), aq = exact_value(q, i);
  if (ap == aq) throw Error(ErrorCode::degenerate, "clip_space: the cut of an edge parallel to its clip plane");
  return mpq_class(ap / (ap - aq));
}

}  // namespace sightline::clip_space
