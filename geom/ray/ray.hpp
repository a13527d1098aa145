// Rays, segments and the result of a ray/triangle test, over a kernel's number type, and
// the few numeric helpers the ray algorithms share (the dominant axis, pbrt's gamma(n) of
// the kernel's k.unit_roundoff()). All of them are FT constructions decided through
// k.sign / k.compare, so they obey the one rule.
#pragma once

#include <optional>

#include <sightline/geom/kernel/concept.hpp>

#include <sightline/geom/point.hpp>
#include <sightline/predicates/error.hpp>
#include <sightline/predicates/sign.hpp>

namespace sightline {

// The ray origin + t direction, t > 0 (open at the origin). A segment (p, q) is the ray
// from p with direction q - p restricted to 0 < t < 1; `end` keeps q itself, so that the
// exact method decides on the input endpoint rather than on the rounded p + (q - p).
template <class FT>
struct Ray3 {
  Point3<FT> origin;
  Vector3<FT> direction;
  std::optional<Point3<FT>> end;  // set for segments: the open segment (origin, end)
};

template <class FT>
Ray3<FT> segment_ray(const Point3<FT>& p, const Point3<FT>& q) {
  return {p, q - p, q};
}

// The outcome of one ray/triangle test. `facing` is the sign of direction . n with
// n = (b - a) x (c - a) the geometric normal: positive for a backface (the normal faces
// along the ray). b0, b1, b2 are the barycentric weights of a, b, c at the hit.
template <class FT>
struct TriangleHit {
  bool hit;
  FT t, b0, b1, b2;
  Sign facing;
};

// A miss (FT may have no default value: an MPFR number needs its precision).
template <Kernel K, class FT = typename K::FT>
TriangleHit<FT> no_hit(const K& k) {
  const FT zero = k.zero();
  return {false, zero, zero, zero, zero, Sign::zero};
}

enum class RayMethod { moller_trumbore, watertight, exact };

// --- numeric helpers -----------------------------------------------------------------------

namespace detail {
// Coordinate `axis` (0, 1, 2) of a point or vector.
template <class FT>
const FT& component(const Vector3<FT>& v, int axis) {
  return axis == 0 ? v.x : (axis == 1 ? v.y : v.z);
}
template <class FT>
const FT& component(const Point3<FT>& v, int axis) {
  return axis == 0 ? v.x : (axis == 1 ? v.y : v.z);
}
}  // namespace detail

// The axis of the largest |v_i| (the first on ties); throws Error(degenerate) for v = 0.
template <Kernel K, class FT = typename K::FT>
int dominant_axis(const K& k, const Vector3<FT>& v) {
  const FT ax = k.abs(v.x), ay = k.abs(v.y), az = k.abs(v.z);
  int axis = 0;
  const FT* best = &ax;
  if (k.compare(ay, *best) == Sign::positive) axis = 1, best = &ay;
  if (k.compare(az, *best) == Sign::positive) axis = 2, best = &az;
  if (k.sign(*best) == Sign::zero) throw Error(ErrorCode::degenerate, "the ray direction is the zero vector");
  return axis;
}

// The largest |v_i|, and v divided by it (a unit vector in the max norm: no square root,
// which is not a field operation). Throws Error(degenerate) for v = 0.
template <Kernel K, class FT = typename K::FT>
Vector3<FT> max_norm_unit(const K& k, const Vector3<FT>& v) {
  const FT m = k.abs(detail::component(v, dominant_axis(k, v)));
  return {FT(v.x / m), FT(v.y / m), FT(v.z / m)};
}

// pbrt's gamma(n) = n u / (1 - n u): the relative error bound of n rounded operations.
template <Kernel K, class FT = typename K::FT>
FT gamma_bound(const K& k, const FT& u, int n) {
  const FT nu = FT(k.number(1.0 * n) * u);
  return FT(nu / FT(k.one() - nu));
}

}  // namespace sightline
