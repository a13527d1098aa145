// Conservative frustum culling: a polygon, an axis-aligned box or a sphere is culled only
// if it lies entirely in the negative (outer) half-space of one of the frustum's planes.
// Objects that straddle two planes outside a corner are kept (the usual conservative
// answer), never the other way round: a culled object is invisible in exact arithmetic.
//
// Polygon and box decide through side_of_plane on input points (exact under filtered). The
// sphere test, n·c + d < −r |n|, is decided without a square root as
// side(c) < 0 and (n·c + d)² − r² (n·n) > 0, the second a construction in the kernel's
// DecisionOf<K> (geom/kernel/concept.hpp): exact in exact kernels and in `implicit`
// (rationals from its double inputs), rounded in the others, where a sphere tangent to a
// plane can be culled wrongly (false-cull, measured by the cull_frustum op).
#pragma once

#include <array>
#include <vector>

#include <sightline/geom/box.hpp>
#include <sightline/geom/cut.hpp>
#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/plane.hpp>
#include <sightline/geom/point.hpp>
#include <sightline/predicates/error.hpp>
#include <sightline/predicates/sign.hpp>

namespace sightline {

// Six planes n·x + d = 0 whose normals point into the frustum (inside: n·x + d ≥ 0).
template <class FT>
struct Frustum {
  std::array<Plane3<FT>, 6> planes;
};

template <class FT>
struct Sphere3 {
  Point3<FT> center;
  FT radius;
};

template <Kernel K>
bool cull_polygon(const K& k, const Frustum<typename K::FT>& f, const std::vector<Point3<typename K::FT>>& polygon) {
  if (polygon.empty()) throw Error(ErrorCode::wrong_arity, "polygon: no vertices");
  for (const auto& h : f.planes) {
    bool all_outside = true;
    for (const auto& p : polygon)
      if (k.side_of_plane(h, p) != Sign::negative) {
        all_outside = false;
        break;
      }
    if (all_outside) return true;
  }
  return false;
}

// The box is outside a plane iff its corner farthest along the normal (the "p-vertex")
// is: choose each coordinate of that corner by the sign of the normal's component.
template <Kernel K>
bool cull_box(const K& k, const Frustum<typename K::FT>& f, const Box3<typename K::FT>& box) {
  for (int axis = 0; axis < 3; ++axis)
    if (k.compare_coordinate(box.min, box.max, axis) == Sign::positive)
      throw Error(ErrorCode::bad_argument, "box: min is greater than max on axis " + std::string(1, "xyz"[axis]));
  for (const auto& h : f.planes) {
    const Point3<typename K::FT> p{k.sign(h.normal.x) != Sign::negative ? box.max.x : box.min.x,
                                   k.sign(h.normal.y) != Sign::negative ? box.max.y : box.min.y,
                                   k.sign(h.normal.z) != Sign::negative ? box.max.z : box.min.z};
    if (k.side_of_plane(h, p) == Sign::negative) return true;
  }
  return false;
}

template <Kernel K>
bool cull_sphere(const K& k, const Frustum<typename K::FT>& f, const Sphere3<typename K::FT>& s) {
  using D = DecisionOf<K>;
  if (k.sign(s.radius) == Sign::negative) throw Error(ErrorCode::bad_argument, "sphere: negative radius");
  for (const auto& h : f.planes) {
    if (k.side_of_plane(h, s.center) != Sign::negative) continue;
    const auto& hd = decision_value(k, h);
    const auto& r = decision_value(k, s.radius);
    const D v = detail::plane_value(hd, decision_value(k, s.center));
    const D q = D(v * v - r * r * dot(hd.normal, hd.normal));
    if (k.sign(q) == Sign::positive) return true;
  }
  return false;
}

// A frustum's planes must have non-zero normals.
template <Kernel K>
void check_frustum(const K& k, const Frustum<typename K::FT>& f) {
  for (std::size_t i = 0; i < f.planes.size(); ++i) {
    const auto& n = f.planes[i].normal;
    if (k.sign(n.x) == Sign::zero && k.sign(n.y) == Sign::zero && k.sign(n.z) == Sign::zero)
      throw Error(ErrorCode::degenerate, "frustum: plane " + std::to_string(i) + " has a zero normal");
  }
}

}  // namespace sightline
