// Implicit points: points defined only by explicit input points (doubles), never by
// rounded coordinates (Attene 2020, "Indirect predicates for geometric constructions").
//
//   Ssi2  the intersection of line (a, b) with line (c, d) in 2D;
//   Lpi3  the intersection of line (p, q) with the plane through (r, s, t) in 3D;
//   Tpi3  the intersection of three planes, each through three points, in 3D.
//
// Storage: the defining explicit points are stored *by value* as doubles (16 to 72 bytes
// of coordinates, no references). The predicate layer is then self-contained: a value
// type can be built from anything, passed between threads and hashed, and no lifetime or
// indexing convention of a mesh leaks into predicates/. A kernel that wants the issue's
// "references to its defining input" stores indices into its vertex array and builds
// these values on the fly when it calls a predicate (a copy of 8 to 27 doubles, cheaper
// than the predicate itself); nothing here depends on which.
//
// Homogeneous form. Every implicit point P is written relative to an origin o (any
// explicit input point chosen by the predicate, so that every polynomial is a polynomial
// in *differences* of input coordinates, translation invariant):
//     P - o = (X, Y[, Z]) / W.
// The numerators and the denominator are polynomials in the input coordinates, defined
// once below over a generic number type (double with a tracked error bound, stack
// expansions, GMP rationals: see indirect.hpp), with these degrees in the differences:
//
//   point  W                          X, Y, Z (relative to o)
//   Ssi2   2  u x v                   3  (a - o) W + u T,  T = (c - a) x v
//   Lpi3   3  n . u                   4  (p - o) W + u T,  T = n . (r - p)
//   Tpi3   6  det[n1; n2; n3]         7  Cramer numerators of n_i . y = n_i . (p_i - o)
//
// with u = b - a, v = d - c (Ssi2); u = q - p, n = (s - r) x (t - r) (Lpi3);
// n_i = (q_i - p_i) x (r_i - p_i) (Tpi3). W = 0 exactly is a degenerate point (parallel
// lines, a line parallel to the plane, three planes without a single common point): the
// predicates refuse it with ErrorCode::degenerate, they never divide by it.
#pragma once

#include <array>
#include <cstddef>
#include <tuple>
#include <type_traits>

#include <gmpxx.h>

#include <sightline/predicates/error.hpp>
#include <sightline/predicates/polynomials.hpp>
#include <sightline/predicates/rounding.hpp>

namespace sightline::implicit {

using P2 = std::array<double, 2>;
using P3 = std::array<double, 3>;

struct Ssi2 {
  P2 a, b;  // first line
  P2 c, d;  // second line
  static constexpr int dim = 2;
  static constexpr int w_degree = 2;
  static constexpr int xyz_degree = 3;
  std::array<double, 8> coords() const { return {a[0], a[1], b[0], b[1], c[0], c[1], d[0], d[1]}; }
  const P2& anchor() const { return a; }  // an input point, the default origin
};

struct Lpi3 {
  P3 p, q;     // the line
  P3 r, s, t;  // the plane
  static constexpr int dim = 3;
  static constexpr int w_degree = 3;
  static constexpr int xyz_degree = 4;
  std::array<double, 15> coords() const {
    return {p[0], p[1], p[2], q[0], q[1], q[2], r[0], r[1], r[2], s[0], s[1], s[2], t[0], t[1], t[2]};
  }
  const P3& anchor() const { return p; }
};

struct Plane3Points {
  P3 p, q, r;
};

struct Tpi3 {
  std::array<Plane3Points, 3> planes;
  static constexpr int dim = 3;
  static constexpr int w_degree = 6;
  static constexpr int xyz_degree = 7;
  std::array<double, 27> coords() const {
    std::array<double, 27> v{};
    std::size_t k = 0;
    for (const auto& pl : planes)
      for (const P3* pt : {&pl.p, &pl.q, &pl.r})
        for (double x : *pt) v[k++] = x;
    return v;
  }
  const P3& anchor() const { return planes[0].p; }
};

// Homogeneous coordinates relative to an origin: P - o = (x, y[, z]) / w.
// (The numerators and the denominator may have different types: a filter or expansion
// type records the degree.)
template <class TX, class TW>
struct Hom2 {
  TX x, y;
  TW w;
};
template <class TX, class TW>
struct Hom3 {
  TX x, y, z;
  TW w;
};

// The polynomials. `lift` turns an input double into the number type T; every input
// enters only through a difference of two lifted inputs (indirect.hpp's filter type
// enforces that at compile time, which is what makes the bounds translation invariant).
namespace hom {

using poly::m;

// 2D cross product of two vectors given as T.
template <class T>
auto cross2(const T& ax, const T& ay, const T& bx, const T& by) {
  return m(m(ax * by) - m(ay * bx));
}

// W of an Ssi2 (degree 2).
template <class Lift>
auto ssi_w(const Ssi2& s, Lift lift) {
  auto ux = m(lift(s.b[0]) - lift(s.a[0])), uy = m(lift(s.b[1]) - lift(s.a[1]));
  auto vx = m(lift(s.d[0]) - lift(s.c[0])), vy = m(lift(s.d[1]) - lift(s.c[1]));
  return cross2(ux, uy, vx, vy);
}

template <class Lift>
auto ssi(const Ssi2& s, const P2& o, Lift lift) {
  auto ux = m(lift(s.b[0]) - lift(s.a[0])), uy = m(lift(s.b[1]) - lift(s.a[1]));
  auto vx = m(lift(s.d[0]) - lift(s.c[0])), vy = m(lift(s.d[1]) - lift(s.c[1]));
  auto wx = m(lift(s.c[0]) - lift(s.a[0])), wy = m(lift(s.c[1]) - lift(s.a[1]));
  auto W = cross2(ux, uy, vx, vy);
  auto T = cross2(wx, wy, vx, vy);
  auto ax = m(lift(s.a[0]) - lift(o[0])), ay = m(lift(s.a[1]) - lift(o[1]));
  auto X = m(m(ax * W) + m(ux * T));
  auto Y = m(m(ay * W) + m(uy * T));
  return Hom2<decltype(X), decltype(W)>{X, Y, W};
}

// n = (s - r) x (t - r) as three T (degree 2).
template <class Lift>
auto plane_normal(const P3& r, const P3& s, const P3& t, Lift lift) {
  auto ex = m(lift(s[0]) - lift(r[0])), ey = m(lift(s[1]) - lift(r[1])), ez = m(lift(s[2]) - lift(r[2]));
  auto fx = m(lift(t[0]) - lift(r[0])), fy = m(lift(t[1]) - lift(r[1])), fz = m(lift(t[2]) - lift(r[2]));
  auto nx = m(m(ey * fz) - m(ez * fy));
  auto ny = m(m(ez * fx) - m(ex * fz));
  auto nz = m(m(ex * fy) - m(ey * fx));
  return std::array<decltype(nx), 3>{nx, ny, nz};
}

template <class Lift>
auto lpi_w(const Lpi3& l, Lift lift) {
  const auto n = plane_normal(l.r, l.s, l.t, lift);
  auto ux = m(lift(l.q[0]) - lift(l.p[0])), uy = m(lift(l.q[1]) - lift(l.p[1])), uz = m(lift(l.q[2]) - lift(l.p[2]));
  return m(m(m(n[0] * ux) + m(n[1] * uy)) + m(n[2] * uz));
}

template <class Lift>
auto lpi(const Lpi3& l, const P3& o, Lift lift) {
  const auto n = plane_normal(l.r, l.s, l.t, lift);
  auto ux = m(lift(l.q[0]) - lift(l.p[0])), uy = m(lift(l.q[1]) - lift(l.p[1])), uz = m(lift(l.q[2]) - lift(l.p[2]));
  auto gx = m(lift(l.r[0]) - lift(l.p[0])), gy = m(lift(l.r[1]) - lift(l.p[1])), gz = m(lift(l.r[2]) - lift(l.p[2]));
  auto W = m(m(m(n[0] * ux) + m(n[1] * uy)) + m(n[2] * uz));
  auto T = m(m(m(n[0] * gx) + m(n[1] * gy)) + m(n[2] * gz));
  auto px = m(lift(l.p[0]) - lift(o[0])), py = m(lift(l.p[1]) - lift(o[1])), pz = m(lift(l.p[2]) - lift(o[2]));
  auto X = m(m(px * W) + m(ux * T));
  auto Y = m(m(py * W) + m(uy * T));
  auto Z = m(m(pz * W) + m(uz * T));
  return Hom3<decltype(X), decltype(W)>{X, Y, Z, W};
}

template <class Lift>
auto tpi_w(const Tpi3& t, Lift lift) {
  const auto n1 = plane_normal(t.planes[0].p, t.planes[0].q, t.planes[0].r, lift);
  const auto n2 = plane_normal(t.planes[1].p, t.planes[1].q, t.planes[1].r, lift);
  const auto n3 = plane_normal(t.planes[2].p, t.planes[2].q, t.planes[2].r, lift);
  return poly::det3(n1[0], n1[1], n1[2], n2[0], n2[1], n2[2], n3[0], n3[1], n3[2]);
}

template <class Lift>
auto tpi(const Tpi3& t, const P3& o, Lift lift) {
  const auto n1 = plane_normal(t.planes[0].p, t.planes[0].q, t.planes[0].r, lift);
  const auto n2 = plane_normal(t.planes[1].p, t.planes[1].q, t.planes[1].r, lift);
  const auto n3 = plane_normal(t.planes[2].p, t.planes[2].q, t.planes[2].r, lift);
  // d_i = n_i . (p_i - o): plane i is n_i . y = d_i in y = x - o (degree 3).
  auto offset = [&](const auto& n, const P3& p) {
    auto gx = m(lift(p[0]) - lift(o[0])), gy = m(lift(p[1]) - lift(o[1])), gz = m(lift(p[2]) - lift(o[2]));
    return m(m(m(n[0] * gx) + m(n[1] * gy)) + m(n[2] * gz));
  };
  auto d1 = offset(n1, t.planes[0].p), d2 = offset(n2, t.planes[1].p), d3 = offset(n3, t.planes[2].p);
  // Cramer: the column of the solved-for coordinate replaced by d. The 2x2 minors of the
  // normals' columns are shared.
  auto myz1 = m(m(n2[1] * n3[2]) - m(n2[2] * n3[1]));  // rows 2,3; columns y,z
  auto myz2 = m(m(n3[1] * n1[2]) - m(n3[2] * n1[1]));  // rows 3,1
  auto myz3 = m(m(n1[1] * n2[2]) - m(n1[2] * n2[1]));  // rows 1,2
  auto mzx1 = m(m(n2[2] * n3[0]) - m(n2[0] * n3[2]));
  auto mzx2 = m(m(n3[2] * n1[0]) - m(n3[0] * n1[2]));
  auto mzx3 = m(m(n1[2] * n2[0]) - m(n1[0] * n2[2]));
  auto mxy1 = m(m(n2[0] * n3[1]) - m(n2[1] * n3[0]));
  auto mxy2 = m(m(n3[0] * n1[1]) - m(n3[1] * n1[0]));
  auto mxy3 = m(m(n1[0] * n2[1]) - m(n1[1] * n2[0]));
  auto W = m(m(m(n1[0] * myz1) + m(n2[0] * myz2)) + m(n3[0] * myz3));
  auto X = m(m(m(d1 * myz1) + m(d2 * myz2)) + m(d3 * myz3));
  auto Y = m(m(m(d1 * mzx1) + m(d2 * mzx2)) + m(d3 * mzx3));
  auto Z = m(m(m(d1 * mxy1) + m(d2 * mxy2)) + m(d3 * mxy3));
  return Hom3<decltype(X), decltype(W)>{X, Y, Z, W};
}

}  // namespace hom

// The exact coordinates of an implicit point as rationals (ErrorCode::degenerate when the
// point does not exist). Used for output and by to_double; the predicates never need them.
inline std::array<mpq_class, 2> to_rational(const Ssi2& s) {
  auto lift = [](double x) { return mpq_class(x); };
  const P2 o{0.0, 0.0};
  const auto h = hom::ssi(s, o, lift);
  if (sgn(h.w) == 0) throw Error(ErrorCode::degenerate, "Ssi2: the two lines are parallel (or a line has coincident points)");
  return {mpq_class(h.x / h.w), mpq_class(h.y / h.w)};
}

inline std::array<mpq_class, 3> to_rational(const Lpi3& l) {
  auto lift = [](double x) { return mpq_class(x); };
  const P3 o{0.0, 0.0, 0.0};
  const auto h = hom::lpi(l, o, lift);
  if (sgn(h.w) == 0) throw Error(ErrorCode::degenerate, "Lpi3: the line is parallel to the plane (or either is degenerate)");
  return {mpq_class(h.x / h.w), mpq_class(h.y / h.w), mpq_class(h.z / h.w)};
}

inline std::array<mpq_class, 3> to_rational(const Tpi3& t) {
  auto lift = [](double x) { return mpq_class(x); };
  const P3 o{0.0, 0.0, 0.0};
  const auto h = hom::tpi(t, o, lift);
  if (sgn(h.w) == 0) throw Error(ErrorCode::degenerate, "Tpi3: the three planes have no single common point");
  return {mpq_class(h.x / h.w), mpq_class(h.y / h.w), mpq_class(h.z / h.w)};
}

// Each coordinate of the exact point rounded once, to nearest even (round_to_double in
// rounding.hpp: MPFR with binary64's exponent range, subnormals included), so that a
// vertex shared by two fragments rounds identically whichever definition reaches it.
// Throws ErrorCode::out_of_range when a coordinate overflows the double range.
template <class Pt>
auto to_double(const Pt& pt) {
  const auto q = to_rational(pt);
  std::array<double, std::tuple_size_v<std::remove_cvref_t<decltype(q)>>> r{};
  for (std::size_t i = 0; i < r.size(); ++i) r[i] = round_to_double(q[i]);
  return r;
}

}  // namespace sightline::implicit
