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
// the closed polygon the sides are >= 0 times that sign. So the Plucker point of every line
// through every portal of a sequence lies in the polyhedral cone
//     C = { x = (u, v) in R^6 : A x >= 0 },  row e of A = s_e (a_e x b_e, b_e - a_e)
// (one row per portal edge a_e b_e, s_e that sign). A real line also satisfies the Plucker
// relation u . v = 0 and has u != 0; the test ignores the relation (Teller tests the cone's
// edges against the quadric), so it is a relaxation: "refuted" proves that no line stabs
// the sequence, "possible" only allows one. That is what a conservative PVS needs.
//
// The decision, by Stiemke's alternative: either some x has A x >= 0 with A x != 0, or some
// y > 0 has A^T y = 0, never both. The second is a feasibility problem in standard form,
// y = 1 + z with z >= 0 and A^T z = -A^T 1: six equations, solved by phase I of the simplex
// method with Bland's rule (which cannot cycle) in rationals. Its outcome carries a
// certificate that is checked here, in rationals, before it is believed:
//   - "possible": x with A x >= 0 and sum(A x) > 0 (read off phase I's final multipliers);
//   - "refuted":  y > 0 with A^T y = 0. Then every x of C has A x = 0, so C is the null space
//     of A; the sequence is refuted only if that null space holds no point with u != 0. (A
//     point with u = 0 is a line at infinity, which all edge lines of parallel portals meet;
//     an affine line with every side 0 lies in every portal's plane, and whether it meets
//     the portals is not decided here: such a sequence is kept, as the relaxation keeps
//     whatever it cannot exclude.)
// A certificate that fails its check is Error(internal), never a silent answer.
//
// Why not a library: CGAL 5.5's exact LP solver (solve_linear_program, rationals) was used
// first. On some of these programmes it fails its own check_basis_inverse() assertion, and
// one of its "feasible" answers violated the programme when checked (docs/portals.md). The
// programmes here are tiny (6 equations, 8 to 40 unknowns), so an own phase I whose answers
// are certified costs about 60 lines.
//
// Precision: exact. The rows are computed in rationals from the portals' stored
// coordinates; every pivot and both certificate checks are rational arithmetic.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include <gmpxx.h>

#include <sightline/predicates/error.hpp>

namespace sightline::stabbing {

using Rational = mpq_class;
using Point = std::array<Rational, 3>;
using Row = std::array<Rational, 6>;

// A convex planar portal (vertices in cyclic order, either orientation) and the direction
// in which a line must cross it (any vector with a positive component along its plane's
// normal on the side the line goes to).
struct Portal {
  std::vector<Point> polygon;
  Point forward;
};

// The answer with the certificate it was checked by.
struct ConeTest {
  bool possible;  // false: no line passes through every portal forward (proved)
  // possible: a point x of the cone, with A x >= 0 and sum(A x) > 0, or (a sequence kept
  // for an affine line in A's null space) A x = 0 with u != 0.
  Row line;
  std::vector<Rational> multipliers;  // refuted: y > 0 with A^T y = 0 (one per row)
  std::size_t pivots = 0;
};

namespace detail {

inline Point sub(const Point& a, const Point& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline Point cross(const Point& a, const Point& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline Rational dot(const Point& a, const Point& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

inline Rational row_dot(const Row& r, const Row& x) {
  Rational s = 0;
  for (std::size_t j = 0; j < 6; ++j) s += r[j] * x[j];
  return s;
}

// A point of the rows' null space with a nonzero u part (the first three coordinates), if
// there is one: Gaussian elimination to reduced row echelon form; the null space is spanned
// by one vector per free column (1 there, minus the column's entries at the pivot columns),
// and its u parts are all zero exactly when every such vector has zeros in columns 0..2.
inline std::optional<Row> affine_null_vector(std::vector<Row> rows) {
  std::array<int, 6> pivot_row;
  pivot_row.fill(-1);
  std::size_t r = 0;
  for (std::size_t c = 0; c < 6 && r < rows.size(); ++c) {
    std::size_t p = r;
    while (p < rows.size() && sgn(rows[p][c]) == 0) ++p;
    if (p == rows.size()) continue;
    std::swap(rows[p], rows[r]);
    const Rational inv = 1 / rows[r][c];
    for (std::size_t j = 0; j < 6; ++j) rows[r][j] *= inv;
    for (std::size_t i = 0; i < rows.size(); ++i)
      if (i != r && sgn(rows[i][c]) != 0) {
        const Rational f = rows[i][c];
        for (std::size_t j = 0; j < 6; ++j) rows[i][j] -= f * rows[r][j];
      }
    pivot_row[c] = int(r++);
  }
  for (std::size_t free = 0; free < 6; ++free) {
    if (pivot_row[free] >= 0) continue;
    Row x;
    for (Rational& c : x) c = 0;
    x[free] = 1;
    for (std::size_t c = 0; c < 6; ++c)
      if (pivot_row[c] >= 0) x[c] = -rows[std::size_t(pivot_row[c])][free];
    if (sgn(x[0]) != 0 || sgn(x[1]) != 0 || sgn(x[2]) != 0) return x;
  }
  return std::nullopt;
}

}  // namespace detail

// One row per portal edge: coefficients of (u, v) such that row . (u, v) >= 0 for every
// line through the closed portal in its forward direction. Error(degenerate) for a portal
// with fewer than three vertices, or whose centroid's reference line lies on an edge line
// (a portal with no area, or one whose plane the forward direction lies in).
inline std::vector<Row> stabbing_rows(const Portal& p) {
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
  std::vector<Row> rows;
  for (std::size_t i = 0; i < p.polygon.size(); ++i) {
    const Point& a = p.polygon[i];
    const Point& b = p.polygon[(i + 1) % p.polygon.size()];
    const Point eu = sub(b, a), ev = cross(a, b);
    // side(L, E) = u . ev + eu . v
    const int s = sgn(Rational(dot(ref_u, ev) + dot(eu, ref_v)));
    if (s == 0) throw Error(ErrorCode::degenerate, "stabbing lines: a portal's centre line lies on one of its edge lines");
    Row row;
    for (std::size_t j = 0; j < 3; ++j) row[j] = s * ev[j], row[j + 3] = s * eu[j];
    rows.push_back(std::move(row));
  }
  return rows;
}

// The cone test on the rows of a sequence (see above), with its checked certificate.
inline ConeTest stabbing_cone_test(const std::vector<Row>& rows) {
  const std::size_t m = rows.size(), cols = m + 6;  // z_0..z_{m-1}, then six artificials
  ConeTest out{true, {}, {}, 0};
  if (m == 0) {
    out.line = {1, 0, 0, 0, 0, 0};
    return out;
  }
  // Phase I tableau of  D A^T z + a = D (-A^T 1),  z, a >= 0, minimize sum(a); D = diag(+-1)
  // makes the right-hand side nonnegative. t[i][cols] is the right-hand side.
  std::vector<std::vector<Rational>> t(6, std::vector<Rational>(cols + 1));
  std::array<int, 6> flip;
  for (std::size_t i = 0; i < 6; ++i) {
    Rational rhs = 0;
    for (std::size_t j = 0; j < m; ++j) rhs -= rows[j][i];
    flip[i] = sgn(rhs) < 0 ? -1 : 1;
    for (std::size_t j = 0; j < m; ++j) t[i][j] = flip[i] * rows[j][i];
    t[i][m + i] = 1;
    t[i][cols] = flip[i] * rhs;
  }
  std::array<std::size_t, 6> basis;
  for (std::size_t i = 0; i < 6; ++i) basis[i] = m + i;
  // Reduced costs of phase I (costs 0 on z, 1 on a): r_j = c_j - sum_i t[i][j] over the
  // artificial basis; r[cols] is minus the objective.
  std::vector<Rational> r(cols + 1);
  for (std::size_t j = 0; j <= cols; ++j) {
    if (j >= m && j < cols) continue;
    for (std::size_t i = 0; i < 6; ++i) r[j] -= t[i][j];
  }
  for (;;) {
    std::size_t enter = cols;  // Bland: the lowest column with a negative reduced cost
    for (std::size_t j = 0; j < cols && enter == cols; ++j)
      if (sgn(r[j]) < 0) enter = j;
    if (enter == cols) break;
    std::size_t leave = 6;  // the lowest ratio; among ties, the lowest basic column (Bland)
    Rational best;
    for (std::size_t i = 0; i < 6; ++i) {
      if (sgn(t[i][enter]) <= 0) continue;
      const Rational ratio = t[i][cols] / t[i][enter];
      if (leave == 6 || ratio < best || (ratio == best && basis[i] < basis[leave])) leave = i, best = ratio;
    }
    // A column with r_j < 0 and no positive entry would let sum(a) >= 0 decrease without
    // bound: it cannot occur.
    if (leave == 6) throw Error(ErrorCode::internal, "stabbing lines: phase I found no leaving row");
    const Rational inv = 1 / t[leave][enter];
    for (Rational& x : t[leave]) x *= inv;
    for (std::size_t i = 0; i < 6; ++i)
      if (i != leave && sgn(t[i][enter]) != 0) {
        const Rational f = t[i][enter];
        for (std::size_t j = 0; j <= cols; ++j) t[i][j] -= f * t[leave][j];
      }
    const Rational f = r[enter];
    for (std::size_t j = 0; j <= cols; ++j) r[j] -= f * t[leave][j];
    basis[leave] = enter;
    ++out.pivots;
  }
  if (sgn(r[cols]) == 0) {
    // Feasible: y = 1 + z > 0; check A^T y = 0.
    out.possible = false;
    out.multipliers.assign(m, Rational(1));
    for (std::size_t i = 0; i < 6; ++i)
      if (basis[i] < m) out.multipliers[basis[i]] += t[i][cols];
    for (std::size_t c = 0; c < 6; ++c) {
      Rational s = 0;
      for (std::size_t j = 0; j < m; ++j) s += out.multipliers[j] * rows[j][c];
      if (sgn(s) != 0) throw Error(ErrorCode::internal, "stabbing lines: the refutation's multipliers fail A^T y = 0");
    }
    // C is A's null space: kept if it holds an affine line (see above), which is checked.
    if (const auto x = detail::affine_null_vector(rows)) {
      for (const Row& row : rows)
        if (sgn(detail::row_dot(row, *x)) != 0) throw Error(ErrorCode::internal, "stabbing lines: a null vector with a nonzero side");
      out.possible = true, out.line = *x, out.multipliers.clear();
    }
    return out;
  }
  // Infeasible: the multipliers pi_i = 1 - r[m + i] give x = -D pi with A x >= 0 and
  // sum(A x) = the phase I optimum > 0.
  for (std::size_t i = 0; i < 6; ++i) out.line[i] = -flip[i] * (1 - r[m + i]);
  Rational sum = 0;
  for (const Row& row : rows) {
    const Rational side = detail::row_dot(row, out.line);
    if (sgn(side) < 0) throw Error(ErrorCode::internal, "stabbing lines: the cone point from phase I's multipliers violates a row");
    sum += side;
  }
  if (sgn(sum) <= 0) throw Error(ErrorCode::internal, "stabbing lines: the cone point from phase I's multipliers has no positive side");
  return out;
}

// Whether the Plucker cone of the sequence (see above) may hold a line: false proves that
// no line passes through every portal of the sequence in its direction.
inline bool stabbing_cone_nonempty(const std::vector<Portal>& portals) {
  std::vector<Row> rows;
  for (const Portal& p : portals)
    for (auto& r : stabbing_rows(p)) rows.push_back(std::move(r));
  return stabbing_cone_test(rows).possible;
}

}  // namespace sightline::stabbing
