// A viewpoint for list-priority visibility: an eye point (perspective) or a view
// direction at infinity (orthographic), with the viewing axis along which depth grows and
// a screen frame. Used by the painter's sorts, Newell's depth sort and the sample oracle.
//
// Precision: the side of a polygon's plane the eye is on is a predicate on input points
// for an eye point (side_of_plane) and a sign on the constructed normal for a direction;
// depths and screen coordinates are constructions (exact under exact kernels, rounded
// otherwise), compared with k.compare.
#pragma once

#include <cstddef>
#include <vector>

#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/split.hpp>
#include <sightline/geom/point.hpp>
#include <sightline/geom/scene.hpp>
#include <sightline/predicates/error.hpp>
#include <sightline/predicates/sign.hpp>

namespace sightline {

template <class FT>
struct View {
  bool at_infinity = false;
  Point3<FT> eye;           // the eye (perspective views)
  Vector3<FT> axis;         // depth grows along it; for views at infinity, the rays' direction
  Vector3<FT> right, up;    // the screen frame: axis, right, up are linearly independent
};

namespace detail {
// The view of `axis` with right = axis × e for the first coordinate axis e not parallel to
// it, and up = right × axis.
template <Kernel K>
View<typename K::FT> with_frame(const K& k, bool at_infinity, const Point3<typename K::FT>& eye, const Vector3<typename K::FT>& axis) {
  using FT = typename K::FT;
  const FT zero = k.zero(), one = k.one();
  const Vector3<FT> axes[3] = {{zero, zero, one}, {zero, one, zero}, {one, zero, zero}};
  for (const auto& e : axes) {
    const Vector3<FT> r = cross(axis, e);
    if (k.sign(r.x) != Sign::zero || k.sign(r.y) != Sign::zero || k.sign(r.z) != Sign::zero)
      return View<FT>{at_infinity, eye, axis, r, cross(r, axis)};
  }
  throw Error(ErrorCode::degenerate, "view: the view direction is zero");
}
}  // namespace detail

// The depth of p: (p − eye)·axis, or p·axis at infinity.
template <class FT>
FT view_depth(const View<FT>& v, const Point3<FT>& p) {
  return v.at_infinity ? dot(Vector3<FT>{p.x, p.y, p.z}, v.axis) : dot(p - v.eye, v.axis);
}

// A view from eye point `eye` looking at the scene's centroid (the axis is N times the
// centroid minus the eye, so no division is needed). Throws Error(degenerate) when some
// vertex is not strictly in front of the eye, or the scene is empty.
template <Kernel K>
View<typename K::FT> view_from_eye(const K& k, const Scene<typename K::FT>& scene, const Point3<typename K::FT>& eye) {
  using FT = typename K::FT;
  Vector3<FT> sum{k.zero(), k.zero(), k.zero()};
  std::size_t count = 0;
  for (const auto& poly : scene.polygons)
    for (const auto& p : poly) sum = sum + (p - eye), ++count;
  if (count == 0) throw Error(ErrorCode::degenerate, "view: the scene is empty");
  const View<FT> v = detail::with_frame(k, false, eye, sum);
  for (const auto& poly : scene.polygons)
    for (const auto& p : poly)
      if (k.sign(view_depth(v, p)) != Sign::positive)
        throw Error(ErrorCode::degenerate, "view: the scene is not entirely in front of the eye (depth sorts need that)");
  return v;
}

// A view along direction d at infinity. Throws Error(degenerate) for d = 0.
template <Kernel K>
View<typename K::FT> view_from_direction(const K& k, const Vector3<typename K::FT>& d) {
  return detail::with_frame(k, true, Point3<typename K::FT>{d.x, d.y, d.z}, d);
}

// The side of the plane the eye is on (zero: the eye is in the plane, which it sees edge-on).
template <Kernel K>
Sign eye_side(const K& k, const View<typename K::FT>& v, const SourcePlane<typename K::FT>& h) {
  if (!v.at_infinity) return k.side_of_plane(h.through, v.eye);
  return opposite(k.dot_sign(h.equation.normal, v.axis));
}

// The side of the plane through the eye (or parallel to the rays) and the points a, b on
// which x lies; zero when the plane is degenerate (check edge_plane_is_proper first).
template <Kernel K>
Sign edge_plane_side(const K& k, const View<typename K::FT>& v, const Point3<typename K::FT>& a,
                     const Point3<typename K::FT>& b, const Point3<typename K::FT>& x) {
  if (!v.at_infinity) return k.orient3d(v.eye, a, b, x);
  return k.orient3d(a, b, a + v.axis, x);
}
template <Kernel K>
bool edge_plane_is_proper(const K& k, const View<typename K::FT>& v, const Point3<typename K::FT>& a,
                          const Point3<typename K::FT>& b) {
  if (!v.at_infinity) return !collinear3(k, v.eye, a, b);
  return !collinear3(k, a, b, a + v.axis);
}

// Screen coordinates of p (central projection onto the plane at depth 1, or the parallel
// projection). Throws Error(degenerate) for a point not in front of the eye.
template <Kernel K>
Point2<typename K::FT> screen_point(const K& k, const View<typename K::FT>& v, const Point3<typename K::FT>& p) {
  using FT = typename K::FT;
  if (v.at_infinity) {
    const Vector3<FT> w{p.x, p.y, p.z};
    return {dot(w, v.right), dot(w, v.up)};
  }
  const Vector3<FT> w = p - v.eye;
  const FT z = dot(w, v.axis);
  if (k.sign(z) != Sign::positive) throw Error(ErrorCode::degenerate, "view: a vertex is not in front of the eye");
  return {FT(dot(w, v.right) / z), FT(dot(w, v.up) / z)};
}

}  // namespace sightline
