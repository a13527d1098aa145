// `double`: what most modelling code does. Naive predicates, rounded constructions.
#pragma once

#include <array>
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
  // edge_functions — the three det2_sign of a triangle's sheared vertices a, b, c at once
  //   (B -> C, C -> A, A -> B: the watertight test's edge functions) with their rounded
  //   values, which the watertight test would otherwise compute again.
  //   Tag: Exact signs (filtered::det2_cyclic's filter, precision block there; det2_sign
  //   for any it cannot decide). Values: fl(fl(px qy) - fl(py qx)), bit for bit.
  //   Range: every finite double (a NaN or an infinity throws non_finite_result).
  //   Inlined into the watertight test (the filter is a few instructions), the rare
  //   fallback kept out of line.
  [[gnu::always_inline]] void edge_functions(double ax, double ay, double bx, double by, double cx, double cy,
                                             std::array<double, 3>& value, std::array<Sign, 3>& sign) const {
    if (filtered::det2_cyclic(ax, ay, bx, by, cx, cy, value.data(), sign.data()) != 0) [[unlikely]]
      edge_signs_exactly(ax, ay, bx, by, cx, cy, sign);
  }
  [[gnu::noinline]] void edge_signs_exactly(double ax, double ay, double bx, double by, double cx, double cy,
                                            std::array<Sign, 3>& sign) const {
    sign[0] = det2_sign(bx, by, cx, cy);
    sign[1] = det2_sign(cx, cy, ax, ay);
    sign[2] = det2_sign(ax, ay, bx, by);
  }
  // orient3d_exact — Exact in every kernel (filtered::orient3d, precision block there), for
  //   the exact ray/triangle method in this otherwise naive kernel. Range: finite doubles.
  Sign orient3d_exact(const Point3<double>& p, const Point3<double>& q, const Point3<double>& r, const Point3<double>& s) const {
    return filtered::orient3d(p.x, p.y, p.z, q.x, q.y, q.z, r.x, r.y, r.z, s.x, s.y, s.z);
  }
};

}  // namespace sightline
