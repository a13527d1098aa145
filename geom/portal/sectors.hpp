// Sectors and portals of an indoor scene (Airey 1990; Teller and Séquin 1991): the leaf
// cells of a BSP tree of the walls' planes, bounded by a box, are the sectors (convex
// cells, each kept as its bounding planes and its faces); a portal is a part of a face
// shared by two sectors that no wall covers; sectors and portals form the adjacency graph.
//
// Everything decides through kernel predicates on stored coordinates (side_of_plane of
// three points, orient2d on a coordinate projection), and constructs only cut points
// (geom/cut.hpp) and the plane ∩ box quads a face starts from. Under exact kernels the
// sectors, their faces and the portals are exact. Under inexact kernels a rounded cut can
// lose or invent slivers of a portal (the differential op `pvs` measures the consequence,
// `missed-visible`).
//
// The portal difference (a convex shared face minus the convex walls on its plane) is
// written here with the kernel's own predicates and cut constructions rather than with
// CGAL's Boolean_set_operations_2: CGAL's exact Booleans need an exact kernel and 2D
// points in their own number type, so the inexact kernels could not be measured by the
// same code; a convex polygon minus a convex polygon is at most one cut per edge of the
// wall (the pieces outside each edge line in turn), which keeps every piece convex.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include <sightline/geom/box.hpp>
#include <sightline/geom/bsp/bsp_tree.hpp>
#include <sightline/geom/convex_polygon.hpp>
#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/plane.hpp>
#include <sightline/geom/point.hpp>
#include <sightline/geom/ray/ray.hpp>
#include <sightline/geom/scene.hpp>
#include <sightline/geom/split.hpp>
#include <sightline/predicates/error.hpp>
#include <sightline/predicates/sign.hpp>

namespace sightline {

// A plane of the subdivision: three points on it (what the predicates decide on) and its
// equation n·x + d = 0 (what cut points are computed from), n = (q − p) × (r − p).
template <class FT>
struct SectorPlane {
  PlaneThroughPoints<FT> through;
  Plane3<FT> equation;
};

// A face of a sector: the part of the sector's boundary in plane `plane`; the sector lies
// on side `inside` of it (positive: the side the plane's normal points to).
template <class FT>
struct SectorFace {
  std::size_t plane;
  Sign inside;
  Polygon3<FT> polygon;
};

template <class FT>
struct Sector {
  std::vector<SectorFace<FT>> faces;  // every bounding plane with a face of positive area
};

// The part of wall `wall` on face `face` (an index into the sector's faces) of a sector:
// the wall clipped to the sector's other bounding planes, of positive area.
template <class FT>
struct SectorWall {
  std::size_t wall, face;
  Polygon3<FT> polygon;
};

// A convex part of a face shared by sectors `front` and `back` that no wall covers: `front`
// lies on the positive side of plane `plane`, `back` on the negative side.
template <class FT>
struct Portal {
  std::size_t back, front, plane;
  Polygon3<FT> polygon;
};

struct SectorOptions {
  BspOptions bsp = {};
};

namespace detail {

// Precision: an orientation decision on stored coordinates (orient2d on the projection
// that drops `axis`); exact in every kernel with exact predicates, for points as stored.
template <Kernel K>
bool has_area(const K& k, const Polygon3<typename K::FT>& poly, int axis) {
  for (std::size_t i = 1; i + 1 < poly.size(); ++i)
    if (k.orient2d(drop_axis(poly[0], axis), drop_axis(poly[i], axis), drop_axis(poly[i + 1], axis)) != Sign::zero) return true;
  return false;
}

template <class FT>
FT& coordinate(Point3<FT>& p, int axis) { return axis == 0 ? p.x : axis == 1 ? p.y : p.z; }
template <class FT>
const FT& coordinate(const Point3<FT>& p, int axis) { return axis == 0 ? p.x : axis == 1 ? p.y : p.z; }

template <Kernel K>
SectorPlane<typename K::FT> plane_through(const Point3<typename K::FT>& p, const Point3<typename K::FT>& q, const Point3<typename K::FT>& r) {
  using FT = typename K::FT;
  const Vector3<FT> n = cross(q - p, r - p);
  return {{p, q, r}, {n, FT(-dot(n, Vector3<FT>{p.x, p.y, p.z}))}};
}

// The closed part of `poly` on side `keep` of plane h, given the vertex signs against it
// (zero on the plane); a polygon lying in the plane is kept whole. Cuts are the canonical
// cuts of geom/cut.hpp (split_polygon's). When h is the axis-aligned plane x_axis = value
// (snap_axis >= 0), each cut gets that coordinate exactly, as the near-plane clipper sets
// z = zn: otherwise a rounded cut lands an ulp off the plane and a sliver of face appears
// beside a wall that ends on it.
template <Kernel K>
Polygon3<typename K::FT> keep_side(const K& k, const Plane3<typename K::FT>& h, const Polygon3<typename K::FT>& poly,
                                   const std::vector<Sign>& signs, Sign keep, int snap_axis = -1,
                                   const typename K::FT* snap_value = nullptr) {
  bool ahead = false, against = false;
  for (Sign s : signs) ahead = ahead || s == keep, against = against || (s != Sign::zero && s != keep);
  if (!against) return poly;
  Polygon3<typename K::FT> out;
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    if (signs[i] != Sign::zero && signs[i] != keep) {
      if (signs[j] == keep) out.push_back(coordinate_cut(k, h, poly[i], poly[j]));
    } else {
      out.push_back(poly[i]);
      if (signs[i] == keep && signs[j] != Sign::zero && signs[j] != keep) out.push_back(coordinate_cut(k, h, poly[i], poly[j]));
    }
    if (snap_axis >= 0 && !out.empty() && signs[i] != Sign::zero && signs[j] != Sign::zero && signs[i] != signs[j])
      coordinate(out.back(), snap_axis) = *snap_value;
  }
  (void)ahead;  // touching the plane at most: `out` holds the vertices on it (a point or an edge)
  return out;
}

// The axis of an axis-aligned plane (two zero normal components), or -1.
template <Kernel K>
int aligned_axis(const K& k, const Vector3<typename K::FT>& n) {
  const Sign sx = k.sign(n.x), sy = k.sign(n.y), sz = k.sign(n.z);
  if (sy == Sign::zero && sz == Sign::zero) return 0;
  if (sz == Sign::zero && sx == Sign::zero) return 1;
  if (sx == Sign::zero && sy == Sign::zero) return 2;
  return -1;
}

// keep_side against a subdivision plane, the signs by side_of_plane of its three points.
template <Kernel K>
Polygon3<typename K::FT> clip_to_plane(const K& k, const SectorPlane<typename K::FT>& h, const Polygon3<typename K::FT>& poly, Sign keep) {
  std::vector<Sign> signs(poly.size());
  for (std::size_t i = 0; i < poly.size(); ++i) signs[i] = k.side_of_plane(h.through, poly[i]);
  const int axis = aligned_axis(k, h.equation.normal);
  return keep_side(k, h.equation, poly, signs, keep, axis, axis >= 0 ? &coordinate(h.through.p, axis) : nullptr);
}

// Removes consecutive equal vertices (a cut at a vertex on the plane repeats it).
template <Kernel K>
Polygon3<typename K::FT> without_repeats(const K& k, Polygon3<typename K::FT> poly) {
  Polygon3<typename K::FT> out;
  for (const auto& p : poly)
    if (out.empty() || compare_lexicographic(k, out.back(), p) != Sign::zero) out.push_back(p);
  while (out.size() > 1 && compare_lexicographic(k, out.front(), out.back()) == Sign::zero) out.pop_back();
  return out;
}

}  // namespace detail

// The sectors and portals of a set of walls inside a box.
template <Kernel K>
class Sectors {
 public:
  using FT = typename K::FT;
  static constexpr std::size_t box_planes = 6;  // planes()[0..5]: x = min, y = min, z = min, x = max, y = max, z = max

  // Throws Error(degenerate) for a box without volume or a degenerate wall,
  // Error(bad_argument) for a wall that is not convex and planar or leaves the box,
  // Error(limit_exceeded) when the BSP exceeds its fragment limit.
  Sectors(const K& k, const Scene<FT>& walls, const Box3<FT>& box, const SectorOptions& options = {}) : k_(k), box_(box) {
    for (int a = 0; a < 3; ++a)
      if (k.compare(detail::coordinate(box.min, a), detail::coordinate(box.max, a)) != Sign::negative)
        throw Error(ErrorCode::degenerate, "bounds: the box has no volume (min is not below max in every coordinate)");
    for (std::size_t w = 0; w < walls.polygons.size(); ++w)
      for (const auto& p : walls.polygons[w])
        for (int a = 0; a < 3; ++a)
          if (k.compare(detail::coordinate(p, a), detail::coordinate(box.min, a)) == Sign::negative ||
              k.compare(detail::coordinate(p, a), detail::coordinate(box.max, a)) == Sign::positive)
            throw Error(ErrorCode::bad_argument, "wall " + std::to_string(w) + " leaves the bounds");
    add_box_planes();
    if (walls.polygons.empty()) {
      build_cell({});
    } else {
      const BspTree<K> tree(k, walls, options.bsp);  // validates every wall (geom/convex_polygon.hpp)
      std::vector<std::pair<std::size_t, Sign>> tree_plane(tree.planes().size());
      for (std::size_t i = 0; i < tree.planes().size(); ++i) tree_plane[i] = canonical_plane(tree.planes()[i].through);
      wall_plane_.resize(walls.polygons.size());
      for (std::size_t w = 0; w < walls.polygons.size(); ++w) wall_plane_[w] = tree_plane[w].first;
      std::vector<std::pair<std::size_t, Sign>> path;
      collect_leaves(tree, tree.root(), tree_plane, path);
    }
    walls_ = walls;
    find_portals();
    find_sector_walls();
  }

  const std::vector<SectorPlane<FT>>& planes() const { return planes_; }
  const std::vector<Sector<FT>>& sectors() const { return sectors_; }
  const std::vector<Portal<FT>>& portals() const { return portals_; }
  const Box3<FT>& box() const { return box_; }
  // The walls as given, and the index in planes() of each wall's plane.
  const Scene<FT>& walls() const { return walls_; }
  const std::vector<std::size_t>& wall_planes() const { return wall_plane_; }
  // The walls on each sector's faces (the polygons portal rendering draws).
  const std::vector<std::vector<SectorWall<FT>>>& sector_walls() const { return sector_walls_; }
  // The portals of each sector (indices into portals()).
  const std::vector<std::vector<std::size_t>>& sector_portals() const { return sector_portals_; }

  // The sectors whose closed cell contains p (several on a shared face, none outside the
  // box). Precision: side_of_plane on three stored points per bounding plane.
  std::vector<std::size_t> sectors_containing(const Point3<FT>& p) const {
    std::vector<std::size_t> out;
    for (std::size_t s = 0; s < sectors_.size(); ++s) {
      bool in = true;
      for (std::size_t i = 0; i < sectors_[s].faces.size() && in; ++i) {
        const auto& f = sectors_[s].faces[i];
        const Sign side = k_.side_of_plane(planes_[f.plane].through, p);
        in = side == Sign::zero || side == f.inside;
      }
      if (in) out.push_back(s);
    }
    return out;
  }

 private:
  // Normals +x, +y, +z (q - p and r - p chosen so), through the min corner, then the max.
  void add_box_planes() {
    const Point3<FT>& a = box_.min;
    const Point3<FT>& b = box_.max;
    for (const Point3<FT>& c : {a, b}) {
      planes_.push_back(detail::plane_through<K>({c.x, a.y, a.z}, {c.x, b.y, a.z}, {c.x, a.y, b.z}));
      planes_.push_back(detail::plane_through<K>({a.x, c.y, a.z}, {a.x, c.y, b.z}, {b.x, c.y, a.z}));
      planes_.push_back(detail::plane_through<K>({a.x, a.y, c.z}, {b.x, a.y, c.z}, {a.x, b.y, c.z}));
    }
  }

  // The index of the plane through `t` among planes_ (appended when new) and how `t`'s own
  // orientation relates to it. Precision: side_of_plane on stored points decides
  // coincidence exactly; the relative orientation is the sign of the dot product of the
  // two constructed normals (exact under exact kernels; for coincident planes the normals
  // are parallel, so only a rounding of their whole magnitude could flip it).
  std::pair<std::size_t, Sign> canonical_plane(const PlaneThroughPoints<FT>& t) {
    for (std::size_t i = 0; i < planes_.size(); ++i) {
      const auto& h = planes_[i].through;
      if (k_.side_of_plane(h, t.p) == Sign::zero && k_.side_of_plane(h, t.q) == Sign::zero && k_.side_of_plane(h, t.r) == Sign::zero)
        return {i, k_.dot_sign(planes_[i].equation.normal, cross(t.q - t.p, t.r - t.p))};
    }
    planes_.push_back(detail::plane_through<K>(t.p, t.q, t.r));
    return {planes_.size() - 1, Sign::positive};
  }

  void collect_leaves(const BspTree<K>& tree, std::size_t node, const std::vector<std::pair<std::size_t, Sign>>& tree_plane,
                      std::vector<std::pair<std::size_t, Sign>>& path) {
    const auto& n = tree.nodes()[node];
    const auto [plane, orientation] = tree_plane[n.plane];
    for (const Sign side : {Sign::positive, Sign::negative}) {
      path.push_back({plane, side == Sign::positive ? orientation : flip(orientation)});
      const std::size_t child = side == Sign::positive ? n.front : n.back;
      if (child == BspTree<K>::none) build_cell(path);
      else collect_leaves(tree, child, tree_plane, path);
      path.pop_back();
    }
  }

  static Sign flip(Sign s) { return s == Sign::positive ? Sign::negative : s == Sign::negative ? Sign::positive : Sign::zero; }

  // The plane ∩ box footprint: the box's rectangle in the two other coordinates lifted onto
  // the plane along its dominant axis (a construction: one division per corner).
  Polygon3<FT> footprint(const SectorPlane<FT>& h) const {
    const int a = dominant_axis(k_, h.equation.normal), u = (a + 1) % 3, v = (a + 2) % 3;
    const auto& n = h.equation.normal;
    Polygon3<FT> quad;
    const FT us[2] = {detail::coordinate(box_.min, u), detail::coordinate(box_.max, u)};
    const FT vs[2] = {detail::coordinate(box_.min, v), detail::coordinate(box_.max, v)};
    const int corners[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    for (const auto& c : corners) {
      Point3<FT> p{k_.zero(), k_.zero(), k_.zero()};
      detail::coordinate(p, u) = us[c[0]];
      detail::coordinate(p, v) = vs[c[1]];
      // From a point o of the plane: x_a = o_a − (n_u (u − o_u) + n_v (v − o_v)) / n_a, so an
      // axis-aligned plane (n_u = n_v = 0) gets its own coordinate exactly in every kernel.
      const Point3<FT>& o = h.through.p;
      const FT du = FT(us[c[0]] - detail::coordinate(o, u)), dv = FT(vs[c[1]] - detail::coordinate(o, v));
      detail::coordinate(p, a) =
          FT(detail::coordinate(o, a) - FT(FT(FT(detail::component(n, u) * du) + FT(detail::component(n, v) * dv)) / detail::component(n, a)));
      quad.push_back(p);
    }
    return quad;
  }

  // One leaf of the tree: the box's six half-spaces and the path's, each face the plane's
  // footprint clipped by all the others. A leaf whose path repeats a plane with the other
  // side (a wall on the box's boundary) is flat and has no sector.
  void build_cell(const std::vector<std::pair<std::size_t, Sign>>& path) {
    std::vector<std::pair<std::size_t, Sign>> bounds;
    for (std::size_t i = 0; i < box_planes; ++i) bounds.push_back({i, i < 3 ? Sign::positive : Sign::negative});
    for (const auto& b : path) {
      bool seen = false;
      for (const auto& c : bounds)
        if (c.first == b.first) {
          if (c.second != b.second) return;  // flat
          seen = true;
        }
      if (!seen) bounds.push_back(b);
    }
    Sector<FT> cell;
    for (std::size_t i = 0; i < bounds.size(); ++i) {
      const auto& h = planes_[bounds[i].first];
      Polygon3<FT> poly = footprint(h);
      for (std::size_t j = 0; j < bounds.size() && poly.size() >= 3; ++j)
        if (j != i) poly = detail::clip_to_plane(k_, planes_[bounds[j].first], poly, bounds[j].second);
      poly = detail::without_repeats(k_, std::move(poly));
      if (poly.size() >= 3 && detail::has_area(k_, poly, dominant_axis(k_, h.equation.normal)))
        cell.faces.push_back({bounds[i].first, bounds[i].second, std::move(poly)});
    }
    if (cell.faces.size() >= 4) sectors_.push_back(std::move(cell));
  }

  // `poly` (convex, in plane `h`) minus the convex wall `wall` in that plane: the pieces
  // outside each edge line of the wall in turn (convex, with disjoint interiors); the rest,
  // inside the wall, is dropped. Signs by orient2d on the projection along `axis`; cuts by
  // the plane through the edge along that axis.
  void subtract(const Polygon3<FT>& poly, const Polygon3<FT>& wall, int axis, std::vector<Polygon3<FT>>& out) const {
    // The wall's winding in the projection (its vertices are input points, at least three
    // not collinear: validated by the BSP).
    Sign winding = Sign::zero;
    for (std::size_t i = 1; i + 1 < wall.size() && winding == Sign::zero; ++i)
      winding = k_.orient2d(drop_axis(wall[0], axis), drop_axis(wall[i], axis), drop_axis(wall[i + 1], axis));
    Polygon3<FT> rest = poly;
    const Vector3<FT> e{axis == 0 ? k_.one() : k_.zero(), axis == 1 ? k_.one() : k_.zero(), axis == 2 ? k_.one() : k_.zero()};
    for (std::size_t i = 0; i < wall.size() && rest.size() >= 3; ++i) {
      const Point3<FT>& a = wall[i];
      const Point3<FT>& b = wall[(i + 1) % wall.size()];
      if (compare_lexicographic(k_, a, b) == Sign::zero) continue;
      const Vector3<FT> n = cross(e, b - a);
      const Plane3<FT> h{n, FT(-dot(n, Vector3<FT>{a.x, a.y, a.z}))};
      std::vector<Sign> signs(rest.size());
      for (std::size_t v = 0; v < rest.size(); ++v) signs[v] = k_.orient2d(drop_axis(a, axis), drop_axis(b, axis), drop_axis(rest[v], axis));
      const int snap = detail::aligned_axis(k_, n);
      const FT* snap_value = snap >= 0 ? &detail::coordinate(a, snap) : nullptr;
      // `winding` is the wall's inside; the other side is outside this edge.
      Polygon3<FT> outside = detail::without_repeats(k_, detail::keep_side(k_, h, rest, signs, flip(winding), snap, snap_value));
      if (outside.size() >= 3 && detail::has_area(k_, outside, axis)) out.push_back(std::move(outside));
      rest = detail::without_repeats(k_, detail::keep_side(k_, h, rest, signs, winding, snap, snap_value));
      if (rest.size() < 3 || !detail::has_area(k_, rest, axis)) return;
    }
  }

  // Portals: for every two sectors with faces in one plane on opposite sides, the shared
  // face (one face clipped by the other sector's planes) minus the walls in that plane.
  void find_portals() {
    sector_portals_.assign(sectors_.size(), {});
    // Bounding boxes of the faces' own vertices (at least three each), compared exactly in the
    // kernel: they only skip pairs of faces that cannot meet.
    struct Bounds { std::array<FT, 3> lo, hi; };
    auto bounds_of = [&](const Polygon3<FT>& poly) {
      Bounds b{{detail::coordinate(poly[0], 0), detail::coordinate(poly[0], 1), detail::coordinate(poly[0], 2)},
               {detail::coordinate(poly[0], 0), detail::coordinate(poly[0], 1), detail::coordinate(poly[0], 2)}};
      for (const auto& p : poly)
        for (int a = 0; a < 3; ++a) {
          const FT& x = detail::coordinate(p, a);
          if (k_.compare(x, b.lo[a]) == Sign::negative) b.lo[a] = x;
          if (k_.compare(x, b.hi[a]) == Sign::positive) b.hi[a] = x;
        }
      return b;
    };
    std::vector<std::vector<Bounds>> face_bounds(sectors_.size());
    for (std::size_t s = 0; s < sectors_.size(); ++s)
      for (const auto& f : sectors_[s].faces) face_bounds[s].push_back(bounds_of(f.polygon));
    for (std::size_t s = 0; s < sectors_.size(); ++s)
      for (std::size_t fi = 0; fi < sectors_[s].faces.size(); ++fi) {
        const auto& f = sectors_[s].faces[fi];
        if (f.plane < box_planes || f.inside != Sign::negative) continue;  // each shared face once, from its back sector
        for (std::size_t t = 0; t < sectors_.size(); ++t)
          for (std::size_t gi = 0; gi < sectors_[t].faces.size(); ++gi) {
            const auto& g = sectors_[t].faces[gi];
            if (t == s || g.plane != f.plane || g.inside != Sign::positive) continue;
            const Bounds &bf = face_bounds[s][fi], &bg = face_bounds[t][gi];
            bool apart = false;
            for (int a = 0; a < 3; ++a)
              apart = apart || k_.compare(bf.hi[a], bg.lo[a]) == Sign::negative || k_.compare(bg.hi[a], bf.lo[a]) == Sign::negative;
            if (apart) continue;
            add_shared_face(s, t, f, t);
          }
      }
  }

  void add_shared_face(std::size_t back, std::size_t front, const SectorFace<FT>& f, std::size_t other) {
    const int axis = dominant_axis(k_, planes_[f.plane].equation.normal);
    Polygon3<FT> shared = f.polygon;
    for (const auto& g : sectors_[other].faces)
      if (g.plane != f.plane && shared.size() >= 3) shared = detail::clip_to_plane(k_, planes_[g.plane], shared, g.inside);
    shared = detail::without_repeats(k_, std::move(shared));
    if (shared.size() < 3 || !detail::has_area(k_, shared, axis)) return;
    std::vector<Polygon3<FT>> pieces{std::move(shared)};
    for (std::size_t w = 0; w < walls_.polygons.size(); ++w) {
      if (wall_plane_[w] != f.plane) continue;
      std::vector<Polygon3<FT>> next;
      for (const auto& piece : pieces) subtract(piece, walls_.polygons[w], axis, next);
      pieces = std::move(next);
    }
    for (auto& piece : pieces) {
      sector_portals_[back].push_back(portals_.size());
      sector_portals_[front].push_back(portals_.size());
      portals_.push_back({back, front, f.plane, std::move(piece)});
    }
  }

  // Each wall on a face's plane clipped (closed) to the sector's other bounding planes, kept
  // when the part has positive area.
  void find_sector_walls() {
    sector_walls_.assign(sectors_.size(), {});
    for (std::size_t s = 0; s < sectors_.size(); ++s) {
      const auto& faces = sectors_[s].faces;
      for (std::size_t fi = 0; fi < faces.size(); ++fi) {
        if (faces[fi].plane < box_planes) continue;  // the bounds are not walls
        const int axis = dominant_axis(k_, planes_[faces[fi].plane].equation.normal);
        for (std::size_t w = 0; w < walls_.polygons.size(); ++w) {
          if (wall_plane_[w] != faces[fi].plane) continue;
          Polygon3<FT> piece = walls_.polygons[w];
          for (std::size_t gi = 0; gi < faces.size() && piece.size() >= 3; ++gi)
            if (gi != fi) piece = detail::clip_to_plane(k_, planes_[faces[gi].plane], piece, faces[gi].inside);
          piece = detail::without_repeats(k_, std::move(piece));
          if (piece.size() >= 3 && detail::has_area(k_, piece, axis)) sector_walls_[s].push_back({w, fi, std::move(piece)});
        }
      }
    }
  }

  K k_;
  Box3<FT> box_;
  Scene<FT> walls_;
  std::vector<std::size_t> wall_plane_;  // each wall's plane in planes_
  std::vector<SectorPlane<FT>> planes_;
  std::vector<Sector<FT>> sectors_;
  std::vector<Portal<FT>> portals_;
  std::vector<std::vector<std::size_t>> sector_portals_;
  std::vector<std::vector<SectorWall<FT>>> sector_walls_;
};

}  // namespace sightline
