// `cgal-epick` and `cgal-epeck`: CGAL's Exact_predicates_inexact_constructions_kernel and
// Exact_predicates_exact_constructions_kernel behind sightline's kernel interface, for
// interop and a second opinion. Both have exact predicates (CGAL filters them itself).
// Including this header costs ~10 s of compile time: keep it out of ordinary code.
#pragma once

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <string>
#include <type_traits>

#include <gmpxx.h>

#include <sightline/geom/kernel/double_kernel.hpp>
#include <sightline/geom/kernel/concept.hpp>
#include <sightline/predicates/rounding.hpp>

namespace sightline {

// Precision block shared by every predicate below.
//   Tag: Exact: CGAL's filtered predicates (static and interval filters, then exact
//        arithmetic), for Epick on doubles and for Epeck on lazy exact numbers.
//   Range: every finite input (CGAL falls back to exact arithmetic where its filters fail).
//   Preconditions: finite coordinates (k.number() rejects NaN and infinities).
//   Source: CGAL 5.5 Kernel_23 (orientation, Plane_3::oriented_side, angle, compare_x/y/z,
//        compare_distance_to_point).
template <class CK>
struct CgalKernelBase {
  using FT = typename CK::FT;
  using P2 = typename CK::Point_2;
  using P3 = typename CK::Point_3;
  static constexpr PrecisionTag predicate_tag = PrecisionTag::exact;

  // zero, one — the constants in FT.
  FT zero() const { return FT(0); }
  FT one() const { return FT(1); }

  static Sign from_cgal(CGAL::Sign s) { return s == CGAL::POSITIVE ? Sign::positive : (s == CGAL::NEGATIVE ? Sign::negative : Sign::zero); }
  static P2 cgal(const Point2<FT>& p) { return P2(p.x, p.y); }
  static P3 cgal(const Point3<FT>& p) { return P3(p.x, p.y, p.z); }

  // sign, compare — Exact on the stored values (CGAL::sign / CGAL::compare; for Epeck
  // the lazy value is refined until the sign is certain).
  Sign sign(const FT& a) const { return from_cgal(CGAL::sign(a)); }
  Sign compare(const FT& a, const FT& b) const { return from_cgal(CGAL::compare(a, b)); }
  // abs, max — exact constructions (CGAL::abs; the larger by CGAL::compare).
  FT abs(const FT& a) const { return CGAL::abs(a); }
  FT max(const FT& a, const FT& b) const { return CGAL::compare(a, b) == CGAL::SMALLER ? b : a; }
  // det2_sign — Exact: the sign of ax by - ay bx on the stored values. Epick's doubles go
  // through filtered::det2 (a rounded CGAL product would not be exact); Epeck compares the
  // two lazy exact products.
  Sign det2_sign(const FT& ax, const FT& ay, const FT& bx, const FT& by) const {
    if constexpr (std::is_same_v<FT, double>) return DoubleKernel{}.det2_sign(ax, ay, bx, by);  // non-finite: non_finite_result
    else return from_cgal(CGAL::compare(FT(ax * by), FT(ay * bx)));
  }

  // orient2d — Exact (CGAL::orientation): positive when p, q, r turn counter-clockwise.
  Sign orient2d(const Point2<FT>& p, const Point2<FT>& q, const Point2<FT>& r) const {
    return from_cgal(CGAL::orientation(cgal(p), cgal(q), cgal(r)));
  }
  // orient3d — Exact (CGAL::orientation): the sign of det[q - p, r - p, s - p].
  Sign orient3d(const Point3<FT>& p, const Point3<FT>& q, const Point3<FT>& r, const Point3<FT>& s) const {
    return from_cgal(CGAL::orientation(cgal(p), cgal(q), cgal(r), cgal(s)));
  }
  // orient3d_exact — orient3d, already Exact.
  Sign orient3d_exact(const Point3<FT>& p, const Point3<FT>& q, const Point3<FT>& r, const Point3<FT>& s) const {
    return orient3d(p, q, r, s);
  }
  // side_of_plane — Exact: CGAL's Plane_3(a, b, c, d).oriented_side, positive where the
  // normal (a, b, c) points.
  Sign side_of_plane(const Plane3<FT>& h, const Point3<FT>& s) const {
    typename CK::Plane_3 plane(h.normal.x, h.normal.y, h.normal.z, h.offset);
    return from_cgal(plane.oriented_side(cgal(s)));
  }
  Sign side_of_plane(const PlaneThroughPoints<FT>& h, const Point3<FT>& s) const { return orient3d(h.p, h.q, h.r, s); }
  // dot_sign — Exact (CGAL::angle on vectors: acute is positive).
  Sign dot_sign(const Vector2<FT>& a, const Vector2<FT>& b) const {
    return angle_sign(CGAL::angle(typename CK::Vector_2(a.x, a.y), typename CK::Vector_2(b.x, b.y)));
  }
  Sign dot_sign(const Vector3<FT>& a, const Vector3<FT>& b) const {
    return angle_sign(CGAL::angle(typename CK::Vector_3(a.x, a.y, a.z), typename CK::Vector_3(b.x, b.y, b.z)));
  }
  Sign compare_coordinate(const Point2<FT>& p, const Point2<FT>& q, int axis) const {
    check_axis(axis, 2);
    return from_cgal(axis == 0 ? CGAL::compare_x(cgal(p), cgal(q)) : CGAL::compare_y(cgal(p), cgal(q)));
  }
  Sign compare_coordinate(const Point3<FT>& p, const Point3<FT>& q, int axis) const {
    check_axis(axis, 3);
    const P3 a = cgal(p), b = cgal(q);
    return from_cgal(axis == 0 ? CGAL::compare_x(a, b) : (axis == 1 ? CGAL::compare_y(a, b) : CGAL::compare_z(a, b)));
  }
  // compare_squared_distance — Exact (CGAL::compare_distance_to_point).
  Sign compare_squared_distance(const Point2<FT>& p, const Point2<FT>& q, const Point2<FT>& r) const {
    return from_cgal(CGAL::compare_distance_to_point(cgal(p), cgal(q), cgal(r)));
  }
  Sign compare_squared_distance(const Point3<FT>& p, const Point3<FT>& q, const Point3<FT>& r) const {
    return from_cgal(CGAL::compare_distance_to_point(cgal(p), cgal(q), cgal(r)));
  }

 private:
  static Sign angle_sign(CGAL::Angle a) { return a == CGAL::ACUTE ? Sign::positive : (a == CGAL::OBTUSE ? Sign::negative : Sign::zero); }
  static void check_axis(int axis, int dim) {
    if (axis < 0 || axis >= dim) throw Error(ErrorCode::bad_argument, "axis " + std::to_string(axis) + " out of range");
  }
};

// Epick: double coordinates, filtered exact predicates, rounded constructions.
struct CgalEpickKernel : CgalKernelBase<CGAL::Epick> {
  static constexpr bool exact_constructions = false;
  std::string name() const { return "cgal-epick"; }
  double number(double x, bool* inexact = nullptr) const { return DoubleKernel{}.number(x, inexact); }
  double number(const mpq_class& q, bool* inexact = nullptr) const { return DoubleKernel{}.number(q, inexact); }
  double unit_roundoff() const { return DoubleKernel{}.unit_roundoff(); }  // double constructions
  double to_double(double x) const { return x; }
  mpq_class to_rational(double x) const { return finite_to_rational(x); }
};

// CGAL's exact rational is mpq_class or Boost's gmp_rational, as CGAL was configured.
namespace detail {
template <class To, class From>
To convert_rational(const From& x) {
  if constexpr (std::is_same_v<To, From>) return x;
  else if constexpr (std::is_same_v<From, mpq_class>) return To(x.get_mpq_t());
  else return mpq_class(x.backend().data());
}
}  // namespace detail

// Epeck: lazy exact rationals (mpq_class underneath when CGAL uses gmpxx).
struct CgalEpeckKernel : CgalKernelBase<CGAL::Epeck> {
  using FT = CGAL::Epeck::FT;
  static constexpr bool exact_constructions = true;
  std::string name() const { return "cgal-epeck"; }
  FT number(double x, bool* inexact = nullptr) const {
    require_finite(x);
    if (inexact) *inexact = false;
    return FT(x);
  }
  FT number(const mpq_class& q, bool* inexact = nullptr) const {
    if (inexact) *inexact = false;
    return FT(detail::convert_rational<CGAL::Epeck::FT::ET>(q));
  }
  FT unit_roundoff() const { return FT(0); }  // exact constructions
  double to_double(const FT& x) const { return round_to_double(to_rational(x)); }
  mpq_class to_rational(const FT& x) const {
    return detail::convert_rational<mpq_class>(x.exact());
  }
};

static_assert(Kernel<CgalEpickKernel>);
static_assert(Kernel<CgalEpeckKernel>);

}  // namespace sightline
