// Helpers shared by the tests of geom/coverage/: exact fractions and the independent exact
// reference for coverage (Green's theorem with the integrand clamped to the pixel, no clipping).
#pragma once

#include <algorithm>
#include <vector>

#include <gmpxx.h>

#include <sightline/fuzz/rng.hpp>
#include <sightline/geom/point.hpp>
#include <sightline/predicates/error.hpp>

namespace covtest {

using Q = mpq_class;

// num/den as a reduced rational (mpq_class(num, den) does not reduce).
inline mpq_class frac(long num, long den) {
  mpq_class q(num, den);
  q.canonicalize();
  return q;
}

// The code of the sightline::Error that f() throws (internal when it throws none).
template <class F>
sightline::ErrorCode error_code(F&& f) {
  try {
    f();
  } catch (const sightline::Error& e) {
    return e.code();
  }
  return sightline::ErrorCode::internal;
}

inline mpq_class clamp_to(const Q& v, const Q& lo, const Q& hi) { return v < lo ? lo : (v > hi ? hi : v); }

// The independent reference: the signed integral of the winding number over the pixel.
inline mpq_class reference_signed(const std::vector<sightline::Point2<mpq_class>>& poly, const Q& x0, const Q& y0) {
  const mpq_class x1 = x0 + 1, y1 = y0 + 1;
  mpq_class total = 0;
  for (std::size_t i = 0, n = poly.size(); i < n; ++i) {
    const sightline::Point2<mpq_class>& a = poly[i];
    const sightline::Point2<mpq_class>& b = poly[(i + 1) % n];
    if (a.x == b.x) continue;  // dx = 0
    const mpq_class lo = std::max(std::min(a.x, b.x), x0), hi = std::min(std::max(a.x, b.x), x1);
    if (lo >= hi) continue;
    auto y_at = [&](const Q& x) { return mpq_class(a.y + (b.y - a.y) * (x - a.x) / (b.x - a.x)); };
    std::vector<mpq_class> xs{lo, hi};
    if (a.y != b.y)
      for (const Q& yl : {y0, y1}) {
        const mpq_class x = a.x + (b.x - a.x) * (yl - a.y) / (b.y - a.y);
        if (x > lo && x < hi) xs.push_back(x);
      }
    std::sort(xs.begin(), xs.end());
    mpq_class integral = 0;
    for (std::size_t j = 0; j + 1 < xs.size(); ++j)
      integral += (xs[j + 1] - xs[j]) * (clamp_to(y_at(xs[j]), y0, y1) - y0 + clamp_to(y_at(xs[j + 1]), y0, y1) - y0) / 2;
    total -= b.x > a.x ? integral : mpq_class(-integral);
  }
  return total;
}

// A mesh of (n × n cells, two triangles each) over the rectangle [x0, x0 + n s] ×
// [y0, y0 + n s] (integer corners), interior vertices jittered by up to s/3 on a 1/den grid
// (so it stays a triangulation of exactly that rectangle), diagonals alternating.
inline std::vector<std::vector<sightline::Point2<Q>>> jittered_mesh(sightline::Rng& rng, int n, long s, long x0, long y0, long den) {
  std::vector<std::vector<sightline::Point2<Q>>> v(n + 1, std::vector<sightline::Point2<Q>>(n + 1));
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      Q x(x0 + i * s), y(y0 + j * s);
      if (i > 0 && i < n) x += frac(rng.uniform_int(-s * den / 3, s * den / 3), den);
      if (j > 0 && j < n) y += frac(rng.uniform_int(-s * den / 3, s * den / 3), den);
      v[i][j] = {x, y};
    }
  std::vector<std::vector<sightline::Point2<Q>>> tris;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const sightline::Point2<Q> &a = v[i][j], &b = v[i + 1][j], &c = v[i + 1][j + 1], &d = v[i][j + 1];
      if ((i + j) % 2) {
        tris.push_back({a, b, c}), tris.push_back({a, c, d});
      } else {
        tris.push_back({a, b, d}), tris.push_back({b, c, d});
      }
    }
  return tris;
}

}  // namespace covtest
