// `filtered`: double coordinates, exact predicates (static filter, then exact fallback on
// the stack, GMP last), rounded constructions. Exact decisions at double speed.
#pragma once

#include <array>
#include <string>

#include <gmpxx.h>

#include <sightline/geom/kernel/double_kernel.hpp>
#include <sightline/predicates/filtered.hpp>

namespace sightline {

struct FilteredKernel {
  using FT = double;
  static constexpr PrecisionTag predicate_tag = PrecisionTag::filtered;
  static constexpr bool exact_constructions = false;
  std::string name() const { return "filtered"; }

  // Conversions are the double kernel's: same coordinates, same rounding.
  double number(double x, bool* inexact = nullptr) const { return DoubleKernel{}.number(x, inexact); }
  double number(const mpq_class& q, bool* inexact = nullptr) const { return DoubleKernel{}.number(q, inexact); }
  double zero() const { return 0.0; }
  double one() const { return 1.0; }
  double unit_roundoff() const { return DoubleKernel{}.unit_roundoff(); }  // double constructions
  double to_double(double x) const { return x; }
  mpq_class to_rational(double x) const { return finite_to_rational(x); }

  // sign, compare — Exact on the stored (rounded) doubles.
  Sign sign(double a) const { return DoubleKernel{}.sign(a); }
  Sign compare(double a, double b) const { return DoubleKernel{}.compare(a, b); }
  // abs, max — exact constructions, as the double kernel's.
  double abs(double a) const { return DoubleKernel{}.abs(a); }
  double max(double a, double b) const { return DoubleKernel{}.max(a, b); }
  // det2_sign — Filtered (exact): filtered::det2, precision block in predicates/filtered.hpp;
  //   a NaN or an infinity throws non_finite_result, as in the double kernel.
  Sign det2_sign(double ax, double ay, double bx, double by) const { return DoubleKernel{}.det2_sign(ax, ay, bx, by); }
  // edge_functions — the double kernel's (precision block there).
  void edge_functions(double ax, double ay, double bx, double by, double cx, double cy, std::array<double, 3>& value,
                      std::array<Sign, 3>& sign) const {
    DoubleKernel{}.edge_functions(ax, ay, bx, by, cx, cy, value, sign);
  }

  // Each predicate's precision block is in predicates/filtered.hpp.
  Sign orient2d(const Point2<double>& p, const Point2<double>& q, const Point2<double>& r) const {
    return filtered::orient2d(p.x, p.y, q.x, q.y, r.x, r.y);
  }
  Sign orient3d(const Point3<double>& p, const Point3<double>& q, const Point3<double>& r, const Point3<double>& s) const {
    return filtered::orient3d(p.x, p.y, p.z, q.x, q.y, q.z, r.x, r.y, r.z, s.x, s.y, s.z);
  }
  Sign orient3d_exact(const Point3<double>& p, const Point3<double>& q, const Point3<double>& r, const Point3<double>& s) const {
    return orient3d(p, q, r, s);  // already exact
  }
  Sign side_of_plane(const Plane3<double>& h, const Point3<double>& s) const {
    return filtered::plane_side(h.normal.x, h.normal.y, h.normal.z, h.offset, s.x, s.y, s.z);
  }
  Sign side_of_plane(const PlaneThroughPoints<double>& h, const Point3<double>& s) const { return orient3d(h.p, h.q, h.r, s); }
  Sign dot_sign(const Vector2<double>& a, const Vector2<double>& b) const { return filtered::dot2(a.x, a.y, b.x, b.y); }
  Sign dot_sign(const Vector3<double>& a, const Vector3<double>& b) const {
    return filtered::dot3(a.x, a.y, a.z, b.x, b.y, b.z);
  }
  Sign compare_coordinate(const Point2<double>& p, const Point2<double>& q, int axis) const {
    return DoubleKernel{}.compare_coordinate(p, q, axis);  // comparisons of doubles are exact
  }
  Sign compare_coordinate(const Point3<double>& p, const Point3<double>& q, int axis) const {
    return DoubleKernel{}.compare_coordinate(p, q, axis);
  }
  Sign compare_squared_distance(const Point2<double>& p, const Point2<double>& q, const Point2<double>& r) const {
    return filtered::compare_squared_distance2(p.x, p.y, q.x, q.y, r.x, r.y);
  }
  Sign compare_squared_distance(const Point3<double>& p, const Point3<double>& q, const Point3<double>& r) const {
    return filtered::compare_squared_distance3(p.x, p.y, p.z, q.x, q.y, q.z, r.x, r.y, r.z);
  }
};

}  // namespace sightline
