// render --visible-only's exact regions (visible_regions.hpp): CGAL's Boolean set
// operations on the exact-constructions kernel, with a uniform grid over the picture so
// that each fragment is clipped only against the fragments in front of it whose bounding
// boxes meet its own. Bounding boxes are doubles rounded outwards (a filter only: every
// decision about the geometry is CGAL's exact one or an exact rational comparison).
#include "visible_regions.hpp"

#include "box_grid.hpp"

#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/Polygon_with_holes_2.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <unordered_map>
#include <utility>

#include <sightline/geom/kernel/cgal.hpp>

namespace sightline {
namespace {

using screen::Box;
using screen::Grid;

using EK = CGAL::Epeck;
using P2 = EK::Point_2;
using Poly = CGAL::Polygon_2<EK>;
using Pwh = CGAL::Polygon_with_holes_2<EK>;
using PSet = CGAL::Polygon_set_2<EK>;

EK::FT to_ft(const mpq_class& q) { return EK::FT(detail::convert_rational<EK::FT::ET>(q)); }
mpq_class to_q(const EK::FT& x) { return detail::convert_rational<mpq_class>(CGAL::exact(x)); }

Box box_of(const ScreenRing& r) {
  Box b;
  for (const auto& p : r) b.add(p[0], p[1]);
  return b;
}

// The distinct exact points, each once: an id and one CGAL point per point, so that equal
// points are recognised by their ids (exact equality of rationals, found by hashing their
// nearest doubles) and not by CGAL comparisons, whose interval filters cannot decide
// equality and fall back to exact arithmetic.
class Points {
 public:
  std::size_t id(const mpq_class& x, const mpq_class& y) {
    const std::size_t h = std::hash<double>{}(x.get_d()) * 1000003u ^ std::hash<double>{}(y.get_d());
    const auto [lo, hi] = index_.equal_range(h);
    for (auto it = lo; it != hi; ++it)
      if (xy_[it->second][0] == x && xy_[it->second][1] == y) return it->second;
    xy_.push_back({x, y});
    points_.push_back(P2(to_ft(x), to_ft(y)));
    index_.emplace(h, xy_.size() - 1);
    return xy_.size() - 1;
  }
  std::size_t id(const P2& p) { return id(to_q(p.x()), to_q(p.y())); }
  const P2& point(std::size_t i) const { return points_[i]; }
  const ScreenPoint& exact(std::size_t i) const { return xy_[i]; }
  std::size_t size() const { return xy_.size(); }

 private:
  std::unordered_multimap<std::size_t, std::size_t> index_;
  std::vector<ScreenPoint> xy_;
  std::vector<P2> points_;
};

constexpr std::size_t no_id = static_cast<std::size_t>(-1);

// A CGAL polygon and the ids of its vertices (no_id where unknown).
struct IdPoly {
  Poly poly;
  std::vector<std::size_t> ids;
};

// The ring as a counter-clockwise simple CGAL polygon; nothing when it has no area;
// `not_simple` set when it crosses itself.
std::optional<IdPoly> to_polygon(const ScreenRing& ring, Points& points, bool& not_simple) {
  not_simple = false;
  std::vector<std::size_t> ids;
  for (const auto& p : ring) {
    const std::size_t i = points.id(p[0], p[1]);
    if (ids.empty() || i != ids.back()) ids.push_back(i);
  }
  while (ids.size() > 1 && ids.front() == ids.back()) ids.pop_back();
  if (ids.size() < 3) return std::nullopt;
  IdPoly out;
  for (std::size_t i : ids) out.poly.push_back(points.point(i));
  // (CGAL's orientation() requires a simple polygon; a triangle that is not simple has its
  // three vertices on a line: no area, which is not the ring crossing itself.)
  if (!out.poly.is_simple()) {
    not_simple = ids.size() > 3;
    return std::nullopt;
  }
  const CGAL::Orientation o = out.poly.orientation();
  if (o == CGAL::COLLINEAR) return std::nullopt;
  if (o == CGAL::CLOCKWISE) out.poly.reverse_orientation(), std::reverse(ids.begin() + 1, ids.end());
  out.ids = std::move(ids);
  return out;
}

// Whether the interiors of two convex counter-clockwise polygons are disjoint: an edge of
// one with every vertex of the other on its closed right side (exact orientations; a
// vertex shared with the edge is on its line).
bool interiors_disjoint(const IdPoly& a, const IdPoly& b) {
  auto separates = [](const IdPoly& p, const IdPoly& q) {
    const std::size_t n = p.poly.size(), m = q.poly.size();
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = (i + 1) % n;
      const std::size_t ia = p.ids.empty() ? no_id : p.ids[i], ib = p.ids.empty() ? no_id : p.ids[j];
      bool all = true;
      for (std::size_t k = 0; k < m && all; ++k) {
        const std::size_t iv = q.ids.empty() ? no_id : q.ids[k];
        all = (iv != no_id && (iv == ia || iv == ib)) || CGAL::orientation(p.poly[i], p.poly[j], q.poly[k]) != CGAL::LEFT_TURN;
      }
      if (all) return true;
    }
    return false;
  };
  return separates(a, b) || separates(b, a);
}

// Whether every vertex of p is in the closed convex counter-clockwise polygon c.
bool inside_convex(const IdPoly& p, const IdPoly& c) {
  for (std::size_t i = 0; i < c.poly.size(); ++i) {
    const std::size_t j = (i + 1) % c.poly.size();
    for (std::size_t k = 0; k < p.poly.size(); ++k)
      if (p.ids[k] != c.ids[i] && p.ids[k] != c.ids[j] && CGAL::orientation(c.poly[i], c.poly[j], p.poly[k]) == CGAL::RIGHT_TURN) return false;
  }
  return true;
}

// Whether two id cycles are one cycle (the same polygon, both counter-clockwise).
bool same_cycle(const std::vector<std::size_t>& a, const std::vector<std::size_t>& b) {
  if (a.size() != b.size() || a.empty()) return false;
  const auto start = std::find(b.begin(), b.end(), a[0]);
  if (start == b.end()) return false;
  const std::size_t s = static_cast<std::size_t>(start - b.begin());
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i] != b[(s + i) % b.size()]) return false;
  return true;
}

// The shape as one convex polygon (its ids unknown), if it is one.
std::optional<IdPoly> convex_hull_of(const std::vector<Pwh>& shape) {
  if (shape.size() != 1 || shape[0].has_holes() || !shape[0].outer_boundary().is_convex()) return std::nullopt;
  return IdPoly{shape[0].outer_boundary(), {}};
}

// What has been covered so far: pieces (polygons with holes) by their boxes, and each
// piece that is one convex polygon as that polygon (for the disjointness test).
struct Cover {
  std::vector<std::vector<Pwh>> pieces;
  std::vector<std::optional<IdPoly>> convex;
  Grid grid;
  void add(std::vector<Pwh> shape, const Box& b, std::optional<IdPoly> hull) {
    grid.insert(pieces.size(), b);
    convex.push_back(std::move(hull));
    pieces.push_back(std::move(shape));
  }
  // `shape` (in box b) minus every covered piece whose box meets b, except those that
  // `shape`, when it is the convex polygon `hull`, provably does not overlap; nothing when
  // no piece is left to subtract (the shape is unchanged).
  std::optional<std::vector<Pwh>> subtract(const std::vector<Pwh>& shape, const Box& b, const std::optional<IdPoly>& hull) {
    std::vector<Pwh> front;
    for (std::size_t id : grid.query(b))
      if (!(hull && convex[id] && interiors_disjoint(*hull, *convex[id]))) front.insert(front.end(), pieces[id].begin(), pieces[id].end());
    if (front.empty()) return std::nullopt;
    PSet set;
    set.join(shape.begin(), shape.end());
    PSet u;
    u.join(front.begin(), front.end());
    set.difference(u);
    std::vector<Pwh> out;
    set.polygons_with_holes(std::back_inserter(out));
    return out;
  }
};

std::vector<Pwh> polygons_of(const PSet& s) {
  std::vector<Pwh> out;
  s.polygons_with_holes(std::back_inserter(out));
  return out;
}

using Ring = std::vector<std::size_t>;  // point ids

// Inserts into every ring edge the vertices of all rings that lie strictly inside it
// (CGAL's exact collinearity and order along a line), in order along the edge.
std::size_t insert_junction_vertices(std::vector<std::vector<Ring>>& regions, const Points& points) {
  std::vector<char> used(points.size(), 0);
  Box all;
  for (const auto& r : regions)
    for (const auto& ring : r)
      for (std::size_t id : ring)
        if (!used[id]) used[id] = 1, all.add(points.exact(id)[0], points.exact(id)[1]);
  if (all.empty()) return 0;
  Grid grid(all, points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    if (used[i]) {
      Box b;
      b.add(points.exact(i)[0], points.exact(i)[1]);
      grid.insert(i, b);
    }
  std::size_t inserted = 0;
  for (auto& r : regions)
    for (auto& ring : r) {
      Ring out;
      for (std::size_t i = 0; i < ring.size(); ++i) {
        const std::size_t ia = ring[i], ib = ring[(i + 1) % ring.size()];
        const P2 &a = points.point(ia), &b = points.point(ib);
        out.push_back(ia);
        Box eb;
        eb.add(points.exact(ia)[0], points.exact(ia)[1]), eb.add(points.exact(ib)[0], points.exact(ib)[1]);
        std::vector<std::size_t> on;
        for (std::size_t id : grid.query(eb))
          if (id != ia && id != ib && CGAL::orientation(a, b, points.point(id)) == CGAL::COLLINEAR &&
              CGAL::collinear_are_strictly_ordered_along_line(a, points.point(id), b))
            on.push_back(id);
        std::sort(on.begin(), on.end(),
                  [&](std::size_t x, std::size_t y) { return CGAL::compare_distance_to_point(a, points.point(x), points.point(y)) == CGAL::SMALLER; });
        out.insert(out.end(), on.begin(), on.end());
        inserted += on.size();
      }
      ring = std::move(out);
    }
  return inserted;
}

}  // namespace

VisibleRegionsResult visible_regions(const std::vector<ScreenPolygon>& front_to_back, const std::vector<ScreenPolygon>& faces,
                                     const VisibleRegionsOptions& options) {
  VisibleRegionsResult result;
  Points points;
  std::vector<std::optional<IdPoly>> face_poly;
  std::vector<Box> face_box;
  if (options.clip_to_faces) {
    for (const auto& f : faces) {
      bool not_simple = false;
      face_poly.push_back(to_polygon(f.ring, points, not_simple));
      if (face_poly.back() && !face_poly.back()->poly.is_convex()) face_poly.back()->ids.clear();
      face_box.push_back(box_of(f.ring));
    }
  }
  Box all;
  for (const auto& f : front_to_back) all.add(box_of(f.ring));
  for (const auto& b : face_box) all.add(b);
  if (all.empty()) return result;
  Cover cover{{}, {}, Grid(all, front_to_back.size() + face_box.size())};

  std::vector<std::vector<Pwh>> visible;  // by face
  std::vector<std::size_t> order;         // faces in order of their first fragment
  auto note = [&](std::size_t face) -> std::vector<Pwh>& {
    if (face >= visible.size()) visible.resize(face + 1);
    return visible[face];
  };
  std::vector<char> seen;
  auto first = [&](std::size_t face) {
    if (face >= seen.size()) seen.resize(face + 1, 0);
    if (!seen[face]) seen[face] = 1, order.push_back(face);
  };

  std::vector<char> whole;  // by face: a fragment of it is its whole projection (nothing to fill)
  for (const auto& frag : front_to_back) {
    first(frag.face);
    bool not_simple = false;
    std::optional<IdPoly> poly = to_polygon(frag.ring, points, not_simple);
    if (!poly) {
      result.fragments_not_simple += not_simple;
      continue;
    }
    ++result.fragments_used;
    const Box b = box_of(frag.ring);
    std::vector<Pwh> shape{Pwh(poly->poly)};
    std::optional<IdPoly> hull;
    if (poly->poly.is_convex()) hull = std::move(poly);
    if (options.clip_to_faces) {
      const auto& fp = face_poly.at(frag.face);
      if (!fp) continue;
      if (hull && same_cycle(fp->ids, hull->ids)) {
        if (frag.face >= whole.size()) whole.resize(frag.face + 1, 0);
        whole[frag.face] = 1;
      } else if (!(hull && !fp->ids.empty() && inside_convex(*hull, *fp))) {
        PSet clipped(shape[0]);
        clipped.intersection(fp->poly);
        if (clipped.is_empty()) continue;
        shape = polygons_of(clipped);
        hull = convex_hull_of(shape);
      }
    }
    const std::optional<std::vector<Pwh>> seen_part = cover.subtract(shape, b, hull);
    const std::vector<Pwh>& add = seen_part ? *seen_part : shape;
    auto& v = note(frag.face);
    v.insert(v.end(), add.begin(), add.end());
    cover.add(std::move(shape), b, std::move(hull));
  }

  if (options.clip_to_faces) {
    for (std::size_t f = 0; f < faces.size(); ++f) first(f);
    for (std::size_t f : order) {
      if (f >= face_poly.size() || !face_poly[f] || (f < whole.size() && whole[f])) continue;
      const std::vector<Pwh> all_of_it{Pwh(face_poly[f]->poly)};
      const std::optional<IdPoly> hull = face_poly[f]->ids.empty() ? std::nullopt : face_poly[f];
      std::optional<std::vector<Pwh>> left = cover.subtract(all_of_it, face_box[f], hull);
      std::vector<Pwh> shape = left ? std::move(*left) : all_of_it;
      if (shape.empty()) continue;
      result.filled_pieces += shape.size();
      auto& v = note(f);
      v.insert(v.end(), shape.begin(), shape.end());
      cover.add(std::move(shape), face_box[f], std::nullopt);
    }
  }

  std::vector<std::vector<Ring>> rings;
  std::vector<std::size_t> region_face;
  // A region's ring without the vertices straight between their neighbours (cut points of
  // a face's fragments, for one); those that a neighbour needs come back as junctions.
  auto ring_of = [&](const Poly& p) {
    Ring r;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const P2& prev = r.empty() ? p[p.size() - 1] : points.point(r.back());
      if (CGAL::orientation(prev, p[i], p[(i + 1) % p.size()]) != CGAL::COLLINEAR) r.push_back(points.id(p[i]));
    }
    return r;
  };
  for (std::size_t f : order) {
    if (f >= visible.size() || visible[f].empty()) continue;
    std::vector<Pwh> parts = std::move(visible[f]);
    if (parts.size() > 1) {
      PSet s;
      s.join(parts.begin(), parts.end());
      parts = polygons_of(s);
    }
    rings.emplace_back();
    region_face.push_back(f);
    for (const Pwh& p : parts) {
      rings.back().push_back(ring_of(p.outer_boundary()));
      for (auto h = p.holes_begin(); h != p.holes_end(); ++h) rings.back().push_back(ring_of(*h));
    }
  }
  result.junction_vertices = insert_junction_vertices(rings, points);
  for (std::size_t r = 0; r < rings.size(); ++r) {
    VisibleRegion region;
    region.face = region_face[r];
    for (const Ring& ring : rings[r]) {
      region.rings.emplace_back();
      for (std::size_t id : ring) region.rings.back().push_back(points.exact(id));
    }
    result.regions.push_back(std::move(region));
  }
  return result;
}

}  // namespace sightline
