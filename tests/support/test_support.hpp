// Shared helpers of the predicate and kernel tests: independent exact references, readable
// printing of signs and inputs (hex floats, so a failure reproduces bit for bit), a
// failure collector that reports the first few counterexamples of a large sweep, and
// input transformations (exact rescaling, full-mantissa doubles).
//
// The references below are deliberately written with *different* formulas from
// predicates/polynomials.hpp, so that a mistake in the shared expression tree cannot hide
// behind an oracle that repeats it.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <gmpxx.h>

#include <sightline/fuzz/generators.hpp>
#include <sightline/fuzz/rng.hpp>
#include <sightline/geom/plane.hpp>
#include <sightline/geom/point.hpp>
#include <sightline/predicates/error.hpp>
#include <sightline/predicates/sign.hpp>

namespace sightline {
// GoogleTest finds these by argument-dependent lookup.
inline void PrintTo(Sign s, std::ostream* os) { *os << to_string(s); }
inline void PrintTo(ErrorCode c, std::ostream* os) { *os << to_string(c); }
}  // namespace sightline

namespace sltest {

using sightline::Point2;
using sightline::Point3;
using sightline::Sign;

inline Sign sign_of(const mpq_class& v) {
  const int s = sgn(v);
  return s > 0 ? Sign::positive : (s < 0 ? Sign::negative : Sign::zero);
}
// The rational a/b in lowest terms.
inline mpq_class rational(long a, long b = 1) {
  mpq_class r(a, b);
  r.canonicalize();
  return r;
}
inline Sign sign_of_int(long long v) { return v > 0 ? Sign::positive : (v < 0 ? Sign::negative : Sign::zero); }

// ---- independent exact references (mpq, formulas different from poly::) ---------------

// px (qy - ry) + qx (ry - py) + rx (py - qy): the cofactor expansion of the 3x3 determinant
// with a column of ones, not det[q - p, r - p].
inline Sign ref_orient2d(const Point2<double>& p, const Point2<double>& q, const Point2<double>& r) {
  const mpq_class px(p.x), py(p.y), qx(q.x), qy(q.y), rx(r.x), ry(r.y);
  return sign_of(mpq_class(px * (qy - ry)) + mpq_class(qx * (ry - py)) + mpq_class(rx * (py - qy)));
}

// det[q - p, r - p, s - p] by the rule of Sarrus (six triple products), not by minors.
inline Sign ref_orient3d(const Point3<double>& p, const Point3<double>& q, const Point3<double>& r,
                         const Point3<double>& s) {
  const mpq_class px(p.x), py(p.y), pz(p.z);
  const mpq_class ax = q.x - px, ay = q.y - py, az = q.z - pz;
  const mpq_class bx = r.x - px, by = r.y - py, bz = r.z - pz;
  const mpq_class cx = s.x - px, cy = s.y - py, cz = s.z - pz;
  mpq_class d = ax * by * cz;
  d += ay * bz * cx;
  d += az * bx * cy;
  d -= az * by * cx;
  d -= ay * bx * cz;
  d -= ax * bz * cy;
  return sign_of(d);
}

inline Sign ref_plane(double nx, double ny, double nz, double d, const Point3<double>& s) {
  mpq_class v(d);
  v += mpq_class(nx) * mpq_class(s.x);
  v += mpq_class(nz) * mpq_class(s.z);
  v += mpq_class(ny) * mpq_class(s.y);
  return sign_of(v);
}

inline Sign ref_dot2(double ax, double ay, double bx, double by) {
  return sign_of(mpq_class(mpq_class(ay) * by) + mpq_class(mpq_class(ax) * bx));
}
inline Sign ref_dot3(double ax, double ay, double az, double bx, double by, double bz) {
  mpq_class v = mpq_class(az) * bz;
  v += mpq_class(ax) * bx;
  v += mpq_class(ay) * by;
  return sign_of(v);
}

// |p - q|^2 - |p - r|^2 = (q.q - r.r) - 2 p.(q - r).
inline Sign ref_csd2(const Point2<double>& p, const Point2<double>& q, const Point2<double>& r) {
  const mpq_class px(p.x), py(p.y), qx(q.x), qy(q.y), rx(r.x), ry(r.y);
  mpq_class v = qx * qx + qy * qy - rx * rx - ry * ry;
  v -= 2 * (px * (qx - rx) + py * (qy - ry));
  return sign_of(v);
}
inline Sign ref_csd3(const Point3<double>& p, const Point3<double>& q, const Point3<double>& r) {
  const mpq_class px(p.x), py(p.y), pz(p.z), qx(q.x), qy(q.y), qz(q.z), rx(r.x), ry(r.y), rz(r.z);
  mpq_class v = qx * qx + qy * qy + qz * qz - rx * rx - ry * ry - rz * rz;
  v -= 2 * (px * (qx - rx) + py * (qy - ry) + pz * (qz - rz));
  return sign_of(v);
}

// ---- printing --------------------------------------------------------------------------

inline std::string hex(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", x);
  return buf;
}
inline std::string show(double x) { return hex(x); }
// (Built by appending: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string.)
inline std::string show(const Point2<double>& p) {
  std::string s = "(";
  s += hex(p.x);
  s += ", ";
  s += hex(p.y);
  s += ")";
  return s;
}
inline std::string show(const Point3<double>& p) {
  std::string s = "(";
  s += hex(p.x);
  s += ", ";
  s += hex(p.y);
  s += ", ";
  s += hex(p.z);
  s += ")";
  return s;
}
template <class T, std::size_t N>
std::string show(const std::array<T, N>& a) {
  std::string s = "[";
  for (std::size_t i = 0; i < N; ++i) {
    if (i) s += ", ";
    s += show(a[i]);
  }
  s += "]";
  return s;
}
template <class... T>
std::string show_all(const T&... x) {
  std::string s;
  ((s += (s.empty() ? "" : " ") + show(x)), ...);
  return s;
}

// Collects the failures of a sweep: counts them all and keeps the first few, so that one
// broken property reports a handful of reproducible cases instead of flooding the log.
struct Failures {
  std::size_t checked = 0;
  std::size_t count = 0;
  std::vector<std::string> first;

  template <class Describe>
  void check(bool ok, Describe&& describe) {
    ++checked;
    if (ok) return;
    ++count;
    if (first.size() < 5) first.push_back(describe());
  }
  template <class Describe>
  void equal(Sign got, Sign want, Describe&& describe) {
    check(got == want, [&] {
      return std::string("got ") + std::string(to_string(got)) + ", want " + std::string(to_string(want)) + " at " +
             describe();
    });
  }
  std::string report() const {
    std::ostringstream os;
    os << count << " of " << checked << " checks failed; first ones:";
    for (const auto& f : first) os << "\n  " << f;
    return os.str();
  }
};

// Counts of the signs a sweep produced, to check that it was not vacuous.
struct SignCounts {
  int neg = 0, zero = 0, pos = 0;
  void add(Sign s) { (s == Sign::negative ? neg : s == Sign::zero ? zero : pos)++; }
};

#define SL_EXPECT_NO_FAILURES(f)        \
  do {                                  \
    EXPECT_GT((f).checked, 0u);         \
    EXPECT_EQ((f).count, 0u) << (f).report(); \
  } while (0)

// Expects `expr` to throw sightline::Error with the given code (and nothing else).
#define SL_EXPECT_ERROR(expected_code, ...)                                                   \
  do {                                                                                        \
    try {                                                                                     \
      (void)(__VA_ARGS__);                                                                    \
      ADD_FAILURE() << "no sightline::Error thrown by " #__VA_ARGS__;                         \
    } catch (const ::sightline::Error& sl_error_) {                                           \
      EXPECT_EQ(sl_error_.code(), (expected_code)) << #__VA_ARGS__ << ": " << sl_error_.what(); \
    } catch (const std::exception& sl_other_) {                                               \
      ADD_FAILURE() << #__VA_ARGS__ << " threw a non-sightline exception: " << sl_other_.what(); \
    }                                                                                         \
  } while (0)

// ---- input transformations ----------------------------------------------------------

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

template <class P>
void for_coords(P& p, auto&& f) {
  f(p.x);
  f(p.y);
  if constexpr (requires { p.z; }) f(p.z);
}

// The largest binary exponent (ilogb) among the nonzero coordinates, or INT_MIN if all zero.
template <class P, std::size_t N>
int max_exponent(const std::array<P, N>& pts) {
  int e = std::numeric_limits<int>::min();
  for (auto p : pts)
    for_coords(p, [&](double x) {
      if (x != 0.0) e = std::max(e, std::ilogb(x));
    });
  return e;
}

// Multiplies every coordinate by 2^k; returns whether that was exact (no underflow, no
// overflow). The result stays finite as long as the caller keeps the maximum below 2^1024.
template <class P, std::size_t N>
bool scale_by_pow2(std::array<P, N>& pts, int k) {
  bool exact = true;
  for (auto& p : pts)
    for_coords(p, [&](double& x) {
      const double y = std::ldexp(x, k);
      exact = exact && std::isfinite(y) && std::ldexp(y, -k) == x;
      x = y;
    });
  return exact;
}

// Rescales so that the largest coordinate has binary exponent `target` (a no-op on all-zero
// input). Returns whether the rescaling was exact.
template <class P, std::size_t N>
bool rescale_to_exponent(std::array<P, N>& pts, int target) {
  const int e = max_exponent(pts);
  if (e == std::numeric_limits<int>::min()) return true;
  return scale_by_pow2(pts, target - e);
}

template <class P, std::size_t N>
bool all_finite(const std::array<P, N>& pts) {
  bool ok = true;
  for (auto p : pts) for_coords(p, [&](double x) { ok = ok && std::isfinite(x); });
  return ok;
}

// A double with a full random 53-bit significand in [1, 2), a random sign, times 2^e.
inline double full_mantissa(sightline::Rng& rng, int e) {
  const double m = 1.0 + static_cast<double>(rng() >> 12) * 0x1p-52;
  return std::ldexp(rng.coin() ? -m : m, e);
}

// x moved by k double ulps.
inline double double_ulps(double x, int k) {
  const double dir = k > 0 ? kInf : -kInf;
  for (int i = 0; i < (k > 0 ? k : -k); ++i) x = std::nextafter(x, dir);
  return x;
}

// Three full-mantissa points that are nearly collinear: r = p + t (q - p) rounded to
// double, then one coordinate moved by 0..3 ulps. Inside [-1, 1]^2 before any scaling.
inline std::array<Point2<double>, 3> near_collinear_full(sightline::Rng& rng) {
  const Point2<double> p{full_mantissa(rng, -1), full_mantissa(rng, -1)};
  const Point2<double> q{full_mantissa(rng, -1), full_mantissa(rng, -1)};
  const double t = static_cast<double>(rng() >> 11) * 0x1p-53;
  Point2<double> r{p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)};
  const int k = static_cast<int>(rng.uniform_int(-3, 3));
  if (rng.coin()) r.x = double_ulps(r.x, k);
  else r.y = double_ulps(r.y, k);
  return {p, q, r};
}

// Four full-mantissa points that are nearly coplanar: s = p + a (q - p) + b (r - p) rounded.
inline std::array<Point3<double>, 4> near_coplanar_full(sightline::Rng& rng) {
  auto pt = [&] { return Point3<double>{full_mantissa(rng, -1), full_mantissa(rng, -1), full_mantissa(rng, -1)}; };
  const Point3<double> p = pt(), q = pt(), r = pt();
  const double a = static_cast<double>(rng() >> 11) * 0x1p-53, b = static_cast<double>(rng() >> 11) * 0x1p-54;
  Point3<double> s{p.x + a * (q.x - p.x) + b * (r.x - p.x), p.y + a * (q.y - p.y) + b * (r.y - p.y),
                   p.z + a * (q.z - p.z) + b * (r.z - p.z)};
  const int k = static_cast<int>(rng.uniform_int(-3, 3));
  s.z = double_ulps(s.z, k);
  return {p, q, r, s};
}

inline constexpr std::array<sightline::gen::Family, 3> kFamilies = {
    sightline::gen::Family::random, sightline::gen::Family::degenerate, sightline::gen::Family::near_degenerate};

}  // namespace sltest
