// The predicates of every kernel that evaluates the polynomials directly in its own number
// type: float, double and mpfr:N (each operation rounded, so Inexact) and exact (GMP
// rationals, so Exact). One body, shared through CRTP; the derived kernel supplies its
// number type, its conversions and `sign_of`.
#pragma once

#include <cmath>
#include <string>
#include <type_traits>

#include <gmpxx.h>

#include <sightline/geom/plane.hpp>
#include <sightline/geom/point.hpp>
#include <sightline/predicates/error.hpp>
#include <sightline/predicates/polynomials.hpp>
#include <sightline/predicates/sign.hpp>

namespace sightline {

// The throw is out of line and cold so that naive_sign and compare stay small enough to be
// inlined into the algorithms' loops (with the throw inline, GCC kept them as calls, which
// cost watertight ray/triangle tests about half their time).
[[noreturn, gnu::cold, gnu::noinline]] inline void throw_non_finite(const char* what) {
  throw Error(ErrorCode::non_finite_result, what);
}

// det2_sign's operands are constructed numbers (sheared vertex coordinates, differences of
// points): a non-finite one means a construction overflowed, so every kernel whose numbers
// can be non-finite answers Error(non_finite_result) for it, never a sign and never
// non_finite (which names bad input).
template <class T>
void require_finite_operands(T a, T b, T c, T d) {
  if (!(std::isfinite(a) && std::isfinite(b) && std::isfinite(c) && std::isfinite(d))) [[unlikely]]
    throw_non_finite("det2_sign: a constructed number is not finite (a construction overflowed)");
}

// The sign of a rounded float or double value. A NaN means the evaluation overflowed
// (inf - inf): the kernel has no answer, and says so rather than guessing.
template <class T>
Sign naive_sign(T v) {
  if (v != v) [[unlikely]]
    throw_non_finite("the evaluation overflowed to NaN");
  return sign_of(v);
}

// Precision block shared by every predicate below.
//   Tag: Inexact for float, double and mpfr:N (each operation rounded to nearest in FT);
//        Exact for exact (GMP rationals, no rounding at all).
//   Range: every finite input. An evaluation that overflows to +-inf gives that sign
//        (possibly wrong); one that overflows to NaN (inf - inf) throws
//        Error(non_finite_result). mpfr:N has MPFR's exponent range: it never overflows.
//   Preconditions: finite coordinates (k.number() rejects NaN and infinities).
//   Source: the textbook expressions in predicates/polynomials.hpp, evaluated as written.
template <class Derived, class FTType>
struct NaiveKernelBase {
  using FT = FTType;

  // zero, one — the constants in FT (through the derived kernel's number(), so an mpfr:N
  // constant has N bits).
  FT zero() const {
    if constexpr (std::is_floating_point_v<FT>) return FT(0);
    else return self().number(0.0);
  }
  FT one() const {
    if constexpr (std::is_floating_point_v<FT>) return FT(1);
    else return self().number(1.0);
  }

  // sign, compare — Exact on the stored values: the sign of a, of a - b (no subtraction
  // is rounded: FT's comparison operators are exact).
  Sign sign(const FT& a) const { return self().sign_of(a); }
  Sign compare(const FT& a, const FT& b) const {
    if (a < b) return Sign::negative;
    if (b < a) return Sign::positive;
    if (!(a == b)) [[unlikely]]
      throw_non_finite("a constructed number is NaN");
    return Sign::zero;
  }

  // abs, max — exact constructions (no rounding in any FT). A NaN argument gives NaN (or
  // Error(non_finite_result) for mpfr:N), so the decision that consumes it throws. Branch
  // free for float and double: the ray tests take several per call.
  FT abs(const FT& a) const {
    if constexpr (std::is_floating_point_v<FT>) return std::fabs(a);
    else return self().sign_of(a) == Sign::negative ? FT(-a) : a;
  }
  FT max(const FT& a, const FT& b) const {
    if constexpr (std::is_floating_point_v<FT>) return ((b > a) | (b != b)) ? b : a;
    else return compare(a, b) == Sign::negative ? b : a;
  }

  // orient2d — Inexact (float, double, mpfr:N) or Exact (exact): the sign of the rounded
  // (resp. exact) value of det[q - p, r - p]; positive when p, q, r turn counter-clockwise.
  Sign orient2d(const Point2<FT>& p, const Point2<FT>& q, const Point2<FT>& r) const {
    return self().sign_of(poly::orient2d(p.x, p.y, q.x, q.y, r.x, r.y));
  }
  // orient3d — as orient2d, for det[q - p, r - p, s - p].
  Sign orient3d(const Point3<FT>& p, const Point3<FT>& q, const Point3<FT>& r, const Point3<FT>& s) const {
    return self().sign_of(poly::orient3d(p.x, p.y, p.z, q.x, q.y, q.z, r.x, r.y, r.z, s.x, s.y, s.z));
  }
  // orient3d_exact — Exact in every kernel: the sign of det[q - p, r - p, s - p] for the
  //   points as stored. The exact kernel evaluates it as orient3d; mpfr:N converts its
  //   N-bit values to rationals exactly and evaluates in GMP; float and double override it
  //   with the filtered predicate (their values are doubles, exactly).
  //   Range: finite values (NaN throws non_finite_result). Source: as orient3d.
  Sign orient3d_exact(const Point3<FT>& p, const Point3<FT>& q, const Point3<FT>& r, const Point3<FT>& s) const {
    if constexpr (Derived::predicate_tag == PrecisionTag::exact) {
      return orient3d(p, q, r, s);
    } else {
      const Derived& d = self();
      auto rat = [&](const Point3<FT>& a) {
        for (const FT* c : {&a.x, &a.y, &a.z}) compare(*c, *c);  // a NaN throws non_finite_result
        return Point3<mpq_class>{d.to_rational(a.x), d.to_rational(a.y), d.to_rational(a.z)};
      };
      const auto a = rat(p), b = rat(q), c = rat(r), e = rat(s);
      const mpq_class v = poly::orient3d(a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z, e.x, e.y, e.z);
      return sgn(v) > 0 ? Sign::positive : (sgn(v) < 0 ? Sign::negative : Sign::zero);
    }
  }
  // side_of_plane — the sign of n . s + d, positive on the side the normal points to.
  Sign side_of_plane(const Plane3<FT>& h, const Point3<FT>& s) const {
    return self().sign_of(poly::plane_value(h.normal.x, h.normal.y, h.normal.z, h.offset, s.x, s.y, s.z));
  }
  // side_of_plane — through three points: orient3d(p, q, r, s).
  Sign side_of_plane(const PlaneThroughPoints<FT>& h, const Point3<FT>& s) const { return orient3d(h.p, h.q, h.r, s); }
  // dot_sign — the sign of a . b.
  Sign dot_sign(const Vector2<FT>& a, const Vector2<FT>& b) const { return self().sign_of(poly::dot2(a.x, a.y, b.x, b.y)); }
  Sign dot_sign(const Vector3<FT>& a, const Vector3<FT>& b) const {
    return self().sign_of(poly::dot3(a.x, a.y, a.z, b.x, b.y, b.z));
  }
  // compare_coordinate — the sign of p[axis] - q[axis]; exact in every kernel (no rounding).
  Sign compare_coordinate(const Point2<FT>& p, const Point2<FT>& q, int axis) const {
    return compare(axis == 0 ? p.x : p.y, axis == 0 ? q.x : q.y, axis, 2);
  }
  Sign compare_coordinate(const Point3<FT>& p, const Point3<FT>& q, int axis) const {
    const FT& a = axis == 0 ? p.x : (axis == 1 ? p.y : p.z);
    const FT& b = axis == 0 ? q.x : (axis == 1 ? q.y : q.z);
    return compare(a, b, axis, 3);
  }
  // compare_squared_distance — the sign of |p - q|^2 - |p - r|^2.
  Sign compare_squared_distance(const Point2<FT>& p, const Point2<FT>& q, const Point2<FT>& r) const {
    return self().sign_of(poly::sqdist_difference2(p.x, p.y, q.x, q.y, r.x, r.y));
  }
  Sign compare_squared_distance(const Point3<FT>& p, const Point3<FT>& q, const Point3<FT>& r) const {
    return self().sign_of(poly::sqdist_difference3(p.x, p.y, p.z, q.x, q.y, q.z, r.x, r.y, r.z));
  }

 private:
  const Derived& self() const { return static_cast<const Derived&>(*this); }
  Sign compare(const FT& a, const FT& b, int axis, int dim) const {
    if (axis < 0 || axis >= dim)
      throw Error(ErrorCode::bad_argument, "axis " + std::to_string(axis) + " out of range for dimension " + std::to_string(dim));
    return compare(a, b);
  }
};

}  // namespace sightline
