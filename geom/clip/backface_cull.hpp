// Back-face culling of closed, consistently oriented meshes: which polygons of a scene
// cannot be seen from a viewpoint because each is hidden by its own mesh.
//
// The scene's polygons come with the mesh vertex of every polygon vertex (equal ids: the
// same vertex). The polygons fall into connected components (sharing an edge). A component
// is *closed and consistently oriented* when each of its directed edges (a, b) occurs once
// and its reverse (b, a) occurs once: every edge has exactly two polygons, traversed in
// opposite directions (the polygon pieces of one triangulated face share their diagonals
// this way too). Such a component bounds a solid; which side is inside is the sign of its
// signed volume, 6V = Σ det[b − a, c − a, r − a] over the fan triangles (a, b, c) of its
// polygons, r one of its vertices: negative when the polygons are counter-clockwise seen
// from outside (orient3d's convention, det[q − p, r − p, s − p]).
//
// Why culling is then right: seen from an eye outside the solid, the ray to a point of a
// polygon whose interior side faces the eye leaves the solid there, so it was inside just
// before, and it entered through the component's own surface nearer to the eye: the point
// is hidden. This needs the solid to be well defined (a component whose surface crosses
// itself can have regions of negative winding, where the argument fails) and the eye
// outside it: a component is culled only when the eye lies strictly outside its bounding
// box (always, for a view direction at infinity). Polygons seen edge-on are kept.
//
// Precision: closedness is combinatorial (vertex ids). The facing of each polygon is
// backface() (orient3d, plus a constructed sum for mixed fans) or, for a direction d, the
// sign of N·d with N the polygon's constructed Newell normal; the signed volume is
// constructed; the bounding box test is compare_coordinate. Under exact kernels every
// decision is exact; under rounded constructions a near-zero volume or a polygon nearly
// edge-on can be misjudged (measured, not asserted).
#pragma once

#include <algorithm>
#include <cstddef>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include <sightline/geom/clip/backface.hpp>
#include <sightline/geom/depth_sort/paint_order.hpp>
#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/scene.hpp>
#include <sightline/predicates/error.hpp>
#include <sightline/predicates/sign.hpp>

namespace sightline {

struct BackfaceCullOptions {
  bool enabled = true;  // false: keep everything (and still report the components)
};

struct BackfaceCullResult {
  std::vector<bool> keep;             // per scene polygon
  std::size_t components = 0;         // connected components (by shared edges)
  std::size_t closed_components = 0;  // of those, closed and consistently oriented
  std::size_t culled_components = 0;  // closed ones culled (non-zero volume, eye outside the box)
  std::size_t culled = 0;             // polygons culled
};

template <Kernel K>
BackfaceCullResult backface_cull(const K& k, const Scene<typename K::FT>& scene, const std::vector<std::vector<std::size_t>>& vertex_ids,
                                 const Viewpoint<typename K::FT>& viewpoint, const BackfaceCullOptions& options = {}) {
  using FT = typename K::FT;
  const std::size_t n = scene.polygons.size();
  if (vertex_ids.size() != n) throw Error(ErrorCode::bad_argument, "backface_cull: one vertex id list per polygon is needed");
  for (std::size_t i = 0; i < n; ++i)
    if (vertex_ids[i].size() != scene.polygons[i].size())
      throw Error(ErrorCode::bad_argument, "backface_cull: polygon " + std::to_string(i) + " has " + std::to_string(scene.polygons[i].size()) +
                                               " vertices and " + std::to_string(vertex_ids[i].size()) + " vertex ids");
  BackfaceCullResult out;
  out.keep.assign(n, true);

  // Directed edges and their polygons; components by union-find over shared edges.
  std::vector<std::size_t> parent(n);
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  auto find = [&](std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  struct Edge {
    std::size_t a, b, polygon;
    bool operator<(const Edge& o) const { return a != o.a ? a < o.a : (b != o.b ? b < o.b : polygon < o.polygon); }
  };
  std::vector<Edge> edges;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& ids = vertex_ids[i];
    for (std::size_t j = 0; j < ids.size(); ++j) edges.push_back({ids[j], ids[(j + 1) % ids.size()], i});
  }
  std::sort(edges.begin(), edges.end());
  // The polygons of directed edge (a, b): the range [first, last) of `edges`.
  auto range = [&](std::size_t a, std::size_t b) {
    const auto lo = std::lower_bound(edges.begin(), edges.end(), Edge{a, b, 0});
    auto hi = lo;
    while (hi != edges.end() && hi->a == a && hi->b == b) ++hi;
    return std::pair{lo, hi};
  };
  std::vector<bool> open(n, false);
  for (std::size_t i = 0; i < edges.size();) {
    const auto [lo, hi] = range(edges[i].a, edges[i].b);
    const auto [rlo, rhi] = range(edges[i].b, edges[i].a);
    const bool paired = edges[i].a != edges[i].b && hi - lo == 1 && rhi - rlo == 1;
    if (!paired) {
      for (auto it = lo; it != hi; ++it) open[it->polygon] = true;
    } else {
      const std::size_t x = find(lo->polygon), y = find(rlo->polygon);
      if (x != y) parent[x] = y;
    }
    i = static_cast<std::size_t>(hi - edges.begin());
  }
  std::vector<std::vector<std::size_t>> members(n);
  for (std::size_t i = 0; i < n; ++i) members[find(i)].push_back(i);

  for (const auto& comp : members) {
    if (comp.empty()) continue;
    ++out.components;
    if (std::any_of(comp.begin(), comp.end(), [&](std::size_t p) { return open[p]; })) continue;
    ++out.closed_components;
    if (!options.enabled) continue;
    // The eye strictly outside the bounding box (perspective only).
    if (!viewpoint.at_infinity) {
      const Point3<FT>& e = viewpoint.eye;
      bool outside = false;
      for (int axis = 0; axis < 3 && !outside; ++axis) {
        bool below_all = true, above_all = true;
        for (std::size_t p : comp)
          for (const auto& v : scene.polygons[p]) {
            const Sign s = k.compare_coordinate(e, v, axis);
            below_all = below_all && s == Sign::negative;
            above_all = above_all && s == Sign::positive;
          }
        outside = below_all || above_all;
      }
      if (!outside) continue;
    }
    // The side of the surface the interior is on: the sign of the signed volume.
    const Point3<FT>& r = scene.polygons[comp[0]][0];
    FT volume = k.zero();
    for (std::size_t p : comp) {
      const auto& poly = scene.polygons[p];
      for (std::size_t j = 1; j + 1 < poly.size(); ++j)
        volume = volume + dot(cross(poly[j] - poly[0], poly[j + 1] - poly[0]), r - poly[0]);
    }
    const Sign interior = k.sign(volume);
    if (interior == Sign::zero) continue;
    ++out.culled_components;
    for (std::size_t p : comp) {
      const auto& poly = scene.polygons[p];
      Sign eye_side;
      if (viewpoint.at_infinity) {
        Vector3<FT> normal = cross(poly[1] - poly[0], poly[2] - poly[0]);
        for (std::size_t j = 2; j + 1 < poly.size(); ++j) normal = normal + cross(poly[j] - poly[0], poly[j + 1] - poly[0]);
        eye_side = opposite(k.dot_sign(normal, viewpoint.direction));  // the eye is at −∞·d
      } else {
        const Facing f = backface(k, poly, viewpoint.eye);
        eye_side = f == Facing::front ? Sign::positive : (f == Facing::back ? Sign::negative : Sign::zero);
      }
      if (eye_side == interior) {
        out.keep[p] = false;
        ++out.culled;
      }
    }
  }
  return out;
}

}  // namespace sightline
