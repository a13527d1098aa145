// Mesh faces made into what the scene model accepts (planar, convex polygons), in one
// place for `sightline render` and eval's mesh scenes. Every decision is a kernel
// predicate on the face's vertices in the kernel's numbers:
//   - triangle: three non-collinear vertices, kept as they are;
//   - convex: planar and convex (source_plane accepts it and, with repeated and 180°
//     vertices removed, it is strictly convex: it winds once), kept as it is;
//   - concave: planar, not convex, a simple polygon: split into the triangles of a
//     constrained Delaunay triangulation of its boundary (CGAL's
//     Constrained_Delaunay_triangulation_2 with exact predicates), projected along the
//     dominant axis of its normal (decided exactly); no new vertices;
//   - self_intersecting: planar, but its boundary crosses or touches itself (the
//     triangulation of the boundary needs a vertex that is not the face's): fanned;
//   - non_planar: a vertex off the plane of the others: fanned from vertex 0;
//   - degenerate: fewer than three vertices or all of them collinear: no pieces.
// Pieces are lists of indices into the face's vertices; a fan or triangulation piece can
// itself be degenerate in the kernel (the caller checks it with source_plane).
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include <gmpxx.h>

#include <sightline/geom/split.hpp>
#include <sightline/geom/polygon.hpp>
#include <sightline/predicates/error.hpp>

namespace sightline::io {

enum class FaceKind { triangle, convex, concave, self_intersecting, non_planar, degenerate };

struct FaceSplit {
  FaceKind kind = FaceKind::degenerate;
  std::vector<std::vector<std::size_t>> pieces;
};

// The triangles of a constrained Delaunay triangulation of the simple polygon `boundary`
// (double coordinates, decided by CGAL's exact predicates), as index triples into
// `boundary`, counter-clockwise. Throws Error(bad_argument) when the boundary is not simple
// (two edges cross or touch, or a vertex repeats).
std::vector<std::array<std::size_t, 3>> triangulate_simple_polygon(const std::vector<std::array<double, 2>>& boundary);

// The axis (0: x, 1: y, 2: z) of the largest component, in absolute value, of the exact
// normal (b - a) × (c - a); the points must not be collinear.
int dominant_normal_axis(const std::array<double, 3>& a, const std::array<double, 3>& b, const std::array<double, 3>& c);

namespace detail {
template <class FT>
struct IndexedPoint2 {
  Point2<FT> point;
  std::size_t index;
};
inline std::array<double, 2> drop(const std::array<double, 3>& p, int axis) {
  if (axis == 0) return {p[1], p[2]};
  if (axis == 1) return {p[2], p[0]};
  return {p[0], p[1]};
}
}  // namespace detail

template <Kernel K>
FaceSplit split_face(const K& k, const std::vector<std::array<double, 3>>& pts) {
  using FT = typename K::FT;
  FaceSplit out;
  const std::size_t n = pts.size();
  if (n < 3) return out;
  Polygon3<FT> poly;
  poly.reserve(n);
  for (const auto& p : pts) poly.push_back({k.number(p[0]), k.number(p[1]), k.number(p[2])});
  // A non-collinear triple (0, i1, j), as source_plane finds it.
  std::size_t i1 = 1, j = 0;
  for (std::size_t i = 2; i < n && j == 0; ++i)
    if (!collinear3(k, poly[0], poly[1], poly[i])) j = i;
  for (std::size_t a = 1; a < n && j == 0; ++a)
    for (std::size_t b = a + 1; b < n && j == 0; ++b)
      if (!collinear3(k, poly[0], poly[a], poly[b])) i1 = a, j = b;
  if (j == 0) return out;  // degenerate
  auto fan = [&](FaceKind kind) {
    out.kind = kind;
    for (std::size_t i = 1; i + 1 < n; ++i) out.pieces.push_back({0, i, i + 1});
    return out;
  };
  if (n == 3) {
    out.kind = FaceKind::triangle;
    out.pieces.push_back({0, 1, 2});
    return out;
  }
  const PlaneThroughPoints<FT> through{poly[0], poly[i1], poly[j]};
  for (std::size_t v = 1; v < n; ++v)
    if (v != i1 && v != j && k.side_of_plane(through, poly[v]) != Sign::zero) return fan(FaceKind::non_planar);
  // Planar. Project along the dominant normal axis; drop repeated and 180° vertices.
  const int axis = dominant_normal_axis(pts[0], pts[i1], pts[j]);
  std::vector<detail::IndexedPoint2<FT>> flat;
  flat.reserve(n);
  for (std::size_t v = 0; v < n; ++v) flat.push_back({drop_axis(poly[v], axis), v});
  const auto clean = remove_degenerate_vertices(k, flat);
  if (clean.empty()) return out;  // no area
  bool convex = false;
  try {
    source_plane(k, poly, 0);
    std::vector<Point2<FT>> b;
    for (const auto& v : clean) b.push_back(v.point);
    convex_orientation(k, b);
    convex = true;
  } catch (const Error&) {
  }
  if (convex) {
    out.kind = FaceKind::convex;
    std::vector<std::size_t> all(n);
    for (std::size_t v = 0; v < n; ++v) all[v] = v;
    out.pieces.push_back(std::move(all));
    return out;
  }
  std::vector<std::array<double, 2>> boundary;
  for (const auto& v : clean) boundary.push_back(detail::drop(pts[v.index], axis));
  std::vector<std::array<std::size_t, 3>> tris;
  try {
    tris = triangulate_simple_polygon(boundary);
  } catch (const Error&) {
    return fan(FaceKind::self_intersecting);
  }
  // Keep the face's orientation: the triangles are counter-clockwise in the projection.
  mpq_class area2 = 0;
  for (std::size_t i = 0; i < boundary.size(); ++i) {
    const auto& a = boundary[i];
    const auto& b = boundary[(i + 1) % boundary.size()];
    area2 += mpq_class(a[0]) * mpq_class(b[1]) - mpq_class(b[0]) * mpq_class(a[1]);
  }
  const bool ccw = sgn(area2) > 0;
  out.kind = FaceKind::concave;
  for (const auto& t : tris) {
    if (ccw) out.pieces.push_back({clean[t[0]].index, clean[t[1]].index, clean[t[2]].index});
    else out.pieces.push_back({clean[t[0]].index, clean[t[2]].index, clean[t[1]].index});
  }
  return out;
}

}  // namespace sightline::io
