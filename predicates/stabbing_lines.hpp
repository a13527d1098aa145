// Teller's stabbing-line test as an exact linear programme (Teller and Sequin 1991; Teller
// 1992, ch. 3): whether some line passes through each of a sequence of convex portals in
// its direction of travel.
//
// A directed line through p and q has Plucker coordinates (u, v) = (q - p, p x q); the
// side of line (u, v) relative to the directed line (u', v') is the permuted inner product
// u . v' + u' . v, whose sign is that of orient3d of the four points (which way one line
// turns around the other). A line passes through a convex polygon, crossing its plane in
// the direction n, exactly when its side relative to every edge line (oriented around n)
// has one sign, the sign of the reference line through the polygon's centroid along n; on
// the closed polygon the sides are >= 0 times that sign. So the lines through every portal
// of a sequence are the real points of the polyhedral cone
//     C = { (u, v) in R^6 : s_e (u . (a_e x b_e) + (b_e - a_e) . v) >= 0 for every edge a_e b_e }.
// The LP asks whether C holds a point other than 0: the constraints above and the sum of the
// left-hand sides equal to 1 (a nonzero point of C has a positive sum, unless every side is
// 0, which no line through a sequence of two or more non-coplanar polygons has).
//
// A real line also satisfies the Plucker relation u . v = 0; the LP ignores it (Teller
// handles it by testing the cone's edges against the quadric). So: infeasible => no line
// stabs the sequence (exact); feasible => maybe. That is what a conservative PVS needs.
//
// Precision: exact. The coefficients are computed in rationals from the portals' stored
// coordinates, and CGAL's QP solver decides feasibility in exact rational arithmetic
// (ET = mpq_class). Source: CGAL 5.5, Linear and Quadratic Programming Solver.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include <gmpxx.h>

#include <CGAL/gmpxx.h>  // mpq_class as CGAL number type (the LP solver's exact type)
#include <CGAL/QP_functions.h>
#include <CGAL/QP_models.h>

#include <sightline/predicates/error.hpp>

namespace sightline::stabbing {

using Rational = mpq_class;
using Point = std::array<Rational, 3>;

// A convex planar portal (vertices in cyclic order, either orientation) and the direction
// in which a line must cross it (any vector with a positive component along its plane's
// normal on the side the line goes to).
struct Portal {
  std::vector<Point> polygon;
  Point forward;
};

namespace detail {

inline Point sub(const Point& a, const Point& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline Point cross(const Point& a, const Point& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline Rational dot(const Point& a, const Point& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

}  // namespace detail

// One LP row per portal edge: coefficients of (u, v) such that row . (u, v) >= 0 for every
// line through the closed portal in its forward direction. Error(degenerate) for a portal
// with fewer than three vertices, or whose centroid's reference line lies on an edge line
// (a portal with no area, or one whose plane the forward direction lies in).
inline std::vector<std::array<Rational, 6>> stabbing_rows(const Portal& p) {
  using detail::cross;
  using detail::dot;
  using detail::sub;
  if (p.polygon.size() < 3) throw Error(ErrorCode::degenerate, "stabbing lines: a portal needs at least three vertices");
  Point c{0, 0, 0};
  for (const Point& v : p.polygon)
    for (int i = 0; i < 3; ++i) c[i] += v[i];
  for (int i = 0; i < 3; ++i) c[i] /= Rational(static_cast<long>(p.polygon.size()));
  // The reference line through the centroid along `forward`: u = forward, v = c x (c + forward).
  const Point ref_u = p.forward;
  const Point ref_v = cross(c, Point{c[0] + ref_u[0], c[1] + ref_u[1], c[2] + ref_u[2]});
  std::vector<std::array<Rational, 6>> rows;
  for (std::size_t i = 0; i < p.polygon.size(); ++i) {
    const Point& a = p.polygon[i];
    const Point& b = p.polygon[(i + 1) % p.polygon.size()];
    const Point eu = sub(b, a), ev = cross(a, b);
    // side(L, E) = u . ev + eu . v
    const int s = sgn(Rational(dot(ref_u, ev) + dot(eu, ref_v)));
    if (s == 0) throw Error(ErrorCode::degenerate, "stabbing lines: a portal's centre line lies on one of its edge lines");
    std::array<Rational, 6> row;
    for (int j = 0; j < 3; ++j) row[static_cast<std::size_t>(j)] = s * ev[static_cast<std::size_t>(j)];
    for (int j = 0; j < 3; ++j) row[static_cast<std::size_t>(j + 3)] = s * eu[static_cast<std::size_t>(j)];
    rows.push_back(std::move(row));
  }
  return rows;
}

// Whether the Plucker cone of the sequence (see above) holds a nonzero point: false proves
// that no line passes through every portal of the sequence in its direction.
inline bool stabbing_cone_nonempty(const std::vector<Portal>& portals) {
  std::vector<std::array<Rational, 6>> rows;
  for (const Portal& p : portals)
    for (auto& r : stabbing_rows(p)) rows.push_back(std::move(r));
  if (rows.empty()) return true;
  // Variables (u, v) free; rows >= 0; the sum of the rows = 1.
  CGAL::Quadratic_program<Rational> lp(CGAL::LARGER, false, 0, false, 0);
  std::array<Rational, 6> sum{};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t j = 0; j < 6; ++j) {
      if (rows[i][j] != 0) lp.set_a(static_cast<int>(j), static_cast<int>(i), rows[i][j]);
      sum[j] += rows[i][j];
    }
    lp.set_b(static_cast<int>(i), 0);
  }
  const int last = static_cast<int>(rows.size());
  for (std::size_t j = 0; j < 6; ++j)
    if (sum[j] != 0) lp.set_a(static_cast<int>(j), last, sum[j]);
  lp.set_b(last, 1);
  lp.set_r(last, CGAL::EQUAL);
  return !CGAL::solve_linear_program(lp, Rational()).is_infeasible();
}

}  // namespace sightline::stabbing
