// `double`: what most modelling code does. Naive predicates, rounded constructions.
#pragma once

#include <string>

#include <gmpxx.h>

#include <sightline/geom/kernel/naive.hpp>
#include <sightline/predicates/filtered.hpp>
#include <sightline/predicates/rounding.hpp>

namespace sightline {

struct DoubleKernel : NaiveKernelBase<DoubleKernel, double> {
  static constexpr PrecisionTag predicate_tag = PrecisionTag::inexact;
  static constexpr bool exact_constructions = false;
  std::string name() const { return "double"; }

  double number(double x, bool* inexact = nullptr) const {
    require_finite(x);
    if (inexact) *inexact = false;
    return x;
  }
  double number(const mpq_class& q, bool* inexact = nullptr) const { return round_to_double(q, inexact); }
  double unit_roundoff() const { return 0x1p-53; }  // 53-bit mantissa, round to nearest
  double to_double(double x) const { return x; }
  mpq_class to_rational(double x) const { return finite_to_rational(x); }
  Sign sign_of(double v) const { return naive_sign(v); }
  // det2_sign — Exact in every kernel: the sign of ax by - ay bx for four constructed numbers
  // taken as stored; positive when b lies counter-clockwise of a, zero when parallel.
  //   Tag: Exact (filtered::det2: a static filter, then stack expansions or GMP), even in
  //   this otherwise naive kernel, because the watertight ray test needs the exact sign of
  //   its edge functions on the rounded sheared coordinates.
  //   Range: every finite double (a NaN or an infinity throws non_finite_result).
  Sign det2_sign(double ax, double ay, double bx, double by) const {
    require_finite_operands(ax, ay, bx, by);
    return filtered::det2(ax, ay, bx, by);
  }
  // orient3d_exact — Exact in every kernel (filtered::orient3d, precision block there), for
  //   the exact ray/triangle method in this otherwise naive kernel. Range: finite doubles.
  Sign orient3d_exact(const Point3<double>& p, const Point3<double>& q, const Point3<double>& r, const Point3<double>& s) const {
    return filtered::orient3d(p.x, p.y, p.z, q.x, q.y, q.z, r.x, r.y, r.z, s.x, s.y, s.z);
  }
};

}  // namespace sightline
