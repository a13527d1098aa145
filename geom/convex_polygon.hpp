// The one validator of the convex planar polygons that scenes are made of (BSP trees,
// Newell's depth sort, the painter's sorts, ray scenes, backface culling): every caller
// gives the same defect the same error code.
//   fewer than three vertices               Error(wrong_arity)
//   all vertices collinear (no area)        Error(degenerate)
//   a vertex off the polygon's plane        Error(bad_argument)
//   a turn against the polygon's winding,
//   or winding more than once (a pentagram) Error(bad_argument)
// Convexity is not strict: repeated vertices and straight (180°) vertices are accepted.
// Decided by kernel predicates only (orient2d on coordinate projections, side_of_plane
// through three input vertices), so an exact or filtered kernel validates input exactly.
// O(n) predicate calls for a polygon of n vertices whose first three vertices span its plane.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/plane.hpp>
#include <sightline/geom/point.hpp>
#include <sightline/geom/polygon.hpp>
#include <sightline/predicates/error.hpp>
#include <sightline/predicates/sign.hpp>

namespace sightline {

// The projection of a 3D point dropping coordinate `axis` (keeping the other two in
// cyclic order, so orientations are consistent).
template <class FT>
Point2<FT> drop_axis(const Point3<FT>& p, int axis) {
  if (axis == 0) return {p.y, p.z};
  if (axis == 1) return {p.z, p.x};
  return {p.x, p.y};
}

// Whether three points are collinear in 3D: all three coordinate projections degenerate.
template <Kernel K>
bool collinear3(const K& k, const Point3<typename K::FT>& a, const Point3<typename K::FT>& b, const Point3<typename K::FT>& c) {
  for (int axis = 0; axis < 3; ++axis)
    if (k.orient2d(drop_axis(a, axis), drop_axis(b, axis), drop_axis(c, axis)) != Sign::zero) return false;
  return true;
}

// What the validator found: input vertices 0, i1 and j span the polygon's plane; dropping
// coordinate `axis` projects the polygon to a non-degenerate one that turns `orientation`.
struct PolygonFrame {
  std::size_t i1, j;
  int axis;
  Sign orientation;
};

// Checks that `poly` is planar with at least three vertices, not all collinear (codes in
// the header comment); `name` names the polygon in messages ("polygon 3").
template <Kernel K>
PolygonFrame check_planar(const K& k, const std::vector<Point3<typename K::FT>>& poly, const std::string& name) {
  const std::size_t n = poly.size();
  if (n < 3) throw Error(ErrorCode::wrong_arity, name + " has fewer than three vertices (" + std::to_string(n) + ")");
  std::size_t i1 = 1, j = 0;
  for (std::size_t i = 2; i < n && j == 0; ++i)
    if (!collinear3(k, poly[0], poly[1], poly[i])) j = i;
  if (j == 0) {  // v0, v1 may coincide: try v0, va, vb
    for (std::size_t a = 1; a < n && j == 0; ++a)
      for (std::size_t b = a + 1; b < n && j == 0; ++b)
        if (!collinear3(k, poly[0], poly[a], poly[b])) i1 = a, j = b;
  }
  if (j == 0) throw Error(ErrorCode::degenerate, name + " is degenerate (all its vertices are collinear)");
  const PlaneThroughPoints<typename K::FT> through{poly[0], poly[i1], poly[j]};
  for (std::size_t v = 1; v < n; ++v)  // the defining points are on it by definition
    if (v != i1 && v != j && k.side_of_plane(through, poly[v]) != Sign::zero)
      throw Error(ErrorCode::bad_argument, name + " is not planar (vertex " + std::to_string(v) + " is off the plane of vertices 0, " +
                                               std::to_string(i1) + ", " + std::to_string(j) + ")");
  PolygonFrame f{i1, j, 2, Sign::zero};
  for (int a = 2; a >= 0 && f.orientation == Sign::zero; --a) {
    f.orientation = k.orient2d(drop_axis(poly[0], a), drop_axis(poly[i1], a), drop_axis(poly[j], a));
    f.axis = a;
  }
  return f;
}

// Checks that `poly` is a convex planar polygon (codes in the header comment): planar as
// check_planar, no turn of its projected boundary against its orientation, and a boundary
// that turns around its inside once (x_direction_changes of geom/polygon.hpp, the test
// convex_orientation makes in 2D, on the projection along f.axis: a pentagram turns one
// way at every vertex but winds twice).
template <Kernel K>
PolygonFrame check_convex_planar(const K& k, const std::vector<Point3<typename K::FT>>& poly, const std::string& name) {
  const PolygonFrame f = check_planar(k, poly, name);
  const std::size_t n = poly.size();
  std::vector<Point2<typename K::FT>> projected;
  projected.reserve(n);
  for (const auto& p : poly) projected.push_back(drop_axis(p, f.axis));
  for (std::size_t i = 0; i < n; ++i) {
    const Sign t = k.orient2d(projected[i], projected[(i + 1) % n], projected[(i + 2) % n]);
    if (t != Sign::zero && t != f.orientation)
      throw Error(ErrorCode::bad_argument, name + " is not convex (it turns the other way at vertex " + std::to_string((i + 1) % n) + ")");
  }
  if (const std::size_t changes = x_direction_changes(k, projected); changes != 2)
    throw Error(ErrorCode::bad_argument, name + " is not convex (it winds " + std::to_string(changes / 2) + " times around its inside)");
  return f;
}

}  // namespace sightline
