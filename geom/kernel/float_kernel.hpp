// `float`: what GPU and game code does. Naive predicates, rounded constructions.
#pragma once

#include <string>

#include <gmpxx.h>

#include <sightline/geom/kernel/naive.hpp>
#include <sightline/predicates/filtered.hpp>
#include <sightline/predicates/rounding.hpp>

namespace sightline {

struct FloatKernel : NaiveKernelBase<FloatKernel, float> {
  static constexpr PrecisionTag predicate_tag = PrecisionTag::inexact;
  static constexpr bool exact_constructions = false;
  std::string name() const { return "float"; }

  float number(double x, bool* inexact = nullptr) const { return round_to_float(x, inexact); }
  float number(const mpq_class& q, bool* inexact = nullptr) const { return round_to_float(q, inexact); }
  float unit_roundoff() const { return 0x1p-24f; }  // 24-bit mantissa, round to nearest
  double to_double(float x) const { return x; }
  mpq_class to_rational(float x) const { return finite_to_rational(static_cast<double>(x)); }
  Sign sign_of(float v) const { return naive_sign(v); }
  // det2_sign — Exact in every kernel: the sign of ax by - ay bx for four constructed numbers
  // taken as stored; positive when b lies counter-clockwise of a, zero when parallel.
  //   Tag: Exact. A product of two floats (24-bit mantissas) is exact in double (53 bits,
  //   and float's exponent range squared stays inside double's normal range), and the
  //   rounded difference of two doubles has the sign of the exact one.
  //   Range: finite floats. A NaN operand throws non_finite_result; an infinite one gives
  //   the sign of the double expression (inf - inf is NaN and throws, otherwise +-inf's sign).
  //   Source: Woop, Benthin, Wald 2013, section 4 (the double fallback), made unconditional.
  Sign det2_sign(float ax, float ay, float bx, float by) const {
    require_finite_operands(ax, ay, bx, by);
    const double v = static_cast<double>(ax) * by - static_cast<double>(ay) * bx;
    return naive_sign(v);
  }
  // orient3d_exact — Exact in every kernel: floats are doubles exactly, so the filtered
  //   double predicate decides (precision block in predicates/filtered.hpp).
  //   Range: finite floats.
  Sign orient3d_exact(const Point3<float>& p, const Point3<float>& q, const Point3<float>& r, const Point3<float>& s) const {
    return filtered::orient3d(p.x, p.y, p.z, q.x, q.y, q.z, r.x, r.y, r.z, s.x, s.y, s.z);
  }
};

}  // namespace sightline
