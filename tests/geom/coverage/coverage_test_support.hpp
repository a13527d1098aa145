// Helpers shared by the tests of geom/coverage/: exact fractions and the independent exact
// reference for coverage (Green's theorem with the integrand clamped to the pixel, no clipping).
#pragma once

#include <algorithm>
#include <vector>

#include <gmpxx.h>

#include <sightline/geom/point.hpp>

namespace covtest {

using Q = mpq_class;

// num/den as a reduced rational (mpq_class(num, den) does not reduce).
inline mpq_class frac(long num, long den) {
  mpq_class q(num, den);
  q.canonicalize();
  return q;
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

}  // namespace covtest
