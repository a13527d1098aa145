// Portal rendering (Luebke and Georges 1995; the chapter's Listing 36.5): from the viewer's
// sector, recurse through every front-facing portal; each portal is clipped to the near
// plane, projected, and intersected with the current clip region, which becomes the region
// of the sector behind it; every reached sector's walls that face the eye are drawn clipped
// to its region. No depth buffer is involved: for convex sectors without detail objects the
// walls drawn are the walls some line of sight through the screen meets first
// (docs/portals.md).
//
// Two clip regions, as in the chapter:
//   polygon   — the exact convex intersection of the projected portals on the path and the
//               screen, kept as the lines that bound it (a line that a portal's projected
//               vertices all lie strictly inside of is dropped there: it bounds nothing);
//   rectangle — the screen rectangle shrunk to each projected portal's bounding box, a
//               conservative superset (cheaper, and never smaller than the polygon).
// Regions, portals and walls are closed sets, and a portal or wall that meets the region
// only in a segment or a point still counts: a sight line through the corner of two windows
// is a sight line.
//
// Mirrors (Luebke and Georges): a wall marked as a mirror is drawn, and when it faces the
// eye and meets the region it is also a portal into the reflected world. The renderer then
// takes a virtual camera, the eye and its frame reflected through the mirror's plane (a
// rational map: exact under exact kernels), and visits the sector the mirror lies on again
// from it, with the mirror's projection as the region. The virtual frame has the opposite
// handedness (odd parity: windings on the screen flip, which is the chapter's "front faces
// flip"); the facing tests here ask which side of a plane the virtual eye is on, so they
// need no flip. Everything a mirror view draws or passes is first clipped to the closed
// side of the mirror's plane that its sector lies on (the virtual world is clipped against
// the mirror plane: what lies behind the mirror is between the virtual eye and the mirror,
// and no reflected line of sight meets it). At most max_reflections mirrors on one path;
// a mirror met beyond that is drawn as a wall and not passed.
//
// Detail objects (SectorDetails): polygons that take no part in the BSP, each clipped
// (closed) to the cell of every sector it meets and drawn, two-sided, clipped to the region of
// every visit of that sector, as the chapter's Listing 36.5 does. With them the result is
// conservative, not exact: a wall hidden behind a detail is drawn anyway.
//
// Precision: decisions are side_of_plane of stored points (facing), orient2d on projected
// points (the polygon region's lines) and compare (the rectangle, the near plane); the
// camera-space points, their projections (x / −z, y / −z), the cuts and the virtual cameras
// are constructions,
// exact under exact kernels, rounded otherwise. Under float or double a rounded cut can lose
// a sliver of region behind a long sequence of portals (a wall missing: the `portal_render`
// op's `missed-visible`) or invent one (a wall drawn that nothing sees).
#pragma once

#include <algorithm>
#include <cstddef>
#include <deque>
#include <string>
#include <utility>
#include <vector>

#include <sightline/geom/clip/near_plane.hpp>
#include <sightline/geom/clip/sutherland_hodgman.hpp>
#include <sightline/geom/convex_polygon.hpp>
#include <sightline/geom/cut.hpp>
#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/point.hpp>
#include <sightline/geom/portal/sectors.hpp>
#include <sightline/predicates/error.hpp>
#include <sightline/predicates/sign.hpp>

namespace sightline {

// A pinhole camera: camera coordinates of p are ((p − eye)·right, (p − eye)·up,
// −(p − eye)·forward), so the camera looks down −z; the screen is the rectangle
// [−tan_x, tan_x] × [−tan_y, tan_y] of the plane at distance 1, and the near plane is
// z = −near (near > 0).
template <class FT>
struct PortalCamera {
  Point3<FT> eye;
  Vector3<FT> right, up, forward;
  FT tan_x, tan_y, near_;
};

enum class ClipRegion { polygon, rectangle };

struct PortalRenderOptions {
  ClipRegion region = ClipRegion::polygon;
  std::size_t max_visits = 1'000'000;  // sector visits (Error(limit_exceeded) beyond)
  std::vector<bool> mirrors = {};      // per wall of the scene (missing: not a mirror); both faces reflect
  std::size_t max_reflections = 4;     // mirrors passed on one path (mirrors facing mirrors)
};

template <class FT>
using ScreenPolygon = ClipPolygon<Point2<FT>, FT>;

// One sector visit: reached from visit `parent` (none for a sector holding the eye) through
// portal `portal`, or through mirror wall `mirror` drawn in visit `parent` (then the sector
// is the mirror's own, seen from the reflected eye); `depth` portals and mirrors from the
// viewer's sector, `reflections` of them mirrors (odd: the parity of the view is flipped).
struct PortalVisit {
  static constexpr std::size_t none = static_cast<std::size_t>(-1);
  std::size_t sector, depth, parent = none, portal = none, mirror = none, reflections = 0;
};

// One wall drawn: wall `face` (its index in the scene; with `detail`, the detail polygon's
// index in the details) seen in sector `sector` during visit `visit`, its part in the
// region on the screen, seen through the mirror walls `mirrors` (in the order the line of
// sight meets them; empty when seen directly).
template <class FT>
struct DrawnWall {
  std::size_t sector, face, visit;
  ScreenPolygon<FT> polygon;
  std::vector<std::size_t> mirrors = {};
  bool detail = false;
};

// A drawn wall or detail without its polygon: what the `portal_render` op reports.
struct DrawnEntry {
  std::size_t sector, face;
  std::vector<std::size_t> mirrors;
  bool detail = false;
  auto operator<=>(const DrawnEntry&) const = default;
};

// A piece of detail polygon `detail` in a sector: the polygon clipped (closed) to the
// sector's cell, of positive area; `plane` is three of the detail's input vertices.
template <class FT>
struct SectorDetail {
  std::size_t detail;
  PlaneThroughPoints<FT> plane;
  Polygon3<FT> polygon;
};

// Detail objects assigned to sectors: each polygon (convex and planar, validated as walls
// are) clipped to the cell of every sector, kept where it has area; a polygon on a face
// shared by two sectors goes to both. Error(bad_argument) names a polygon that leaves the
// box or is not convex and planar, Error(degenerate) one without area, Error(wrong_arity)
// one with fewer than three vertices. Precision: side_of_plane on stored points and
// canonical cuts (exact under exact kernels), as the sectors' own faces.
template <Kernel K>
class SectorDetails {
 public:
  using FT = typename K::FT;
  SectorDetails(const K& k, const Sectors<K>& s, const Scene<FT>& details) : per_sector_(s.sectors().size()) {
    for (std::size_t d = 0; d < details.polygons.size(); ++d) {
      const auto& poly = details.polygons[d];
      const std::string name = "details polygon " + std::to_string(d);
      const PolygonFrame f = check_convex_planar(k, poly, name);
      for (const auto& p : poly)
        if (k.compare(p.x, s.box().min.x) == Sign::negative || k.compare(p.y, s.box().min.y) == Sign::negative ||
            k.compare(p.z, s.box().min.z) == Sign::negative || k.compare(p.x, s.box().max.x) == Sign::positive ||
            k.compare(p.y, s.box().max.y) == Sign::positive || k.compare(p.z, s.box().max.z) == Sign::positive)
          throw Error(ErrorCode::bad_argument, name + " leaves the bounds");
      const PlaneThroughPoints<FT> plane{poly[0], poly[f.i1], poly[f.j]};
      for (std::size_t sec = 0; sec < s.sectors().size(); ++sec) {
        Polygon3<FT> piece = poly;
        for (const auto& face : s.sectors()[sec].faces)
          if (piece.size() >= 3) piece = detail::clip_to_plane(k, s.planes()[face.plane], piece, face.inside);
        piece = detail::without_repeats(k, std::move(piece));
        if (piece.size() >= 3 && detail::has_area(k, piece, f.axis)) per_sector_[sec].push_back({d, plane, std::move(piece)});
      }
    }
  }
  // The detail pieces of each sector.
  const std::vector<std::vector<SectorDetail<FT>>>& per_sector() const { return per_sector_; }

 private:
  std::vector<std::vector<SectorDetail<FT>>> per_sector_;
};

template <class FT>
struct PortalRenderResult {
  std::vector<PortalVisit> visits;
  std::vector<DrawnWall<FT>> drawn;  // in drawing order; a wall may be drawn once per visit
  std::size_t depth = 0;             // the most portals and mirrors passed on one path
  std::size_t reflections = 0;       // the most mirrors passed on one path
  // The distinct (sector, face, mirrors) drawn, ascending.
  std::vector<DrawnEntry> drawn_entries() const {
    std::vector<DrawnEntry> out;
    for (const auto& d : drawn) out.push_back({d.sector, d.face, d.mirrors, d.detail});
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }
  // The distinct (sector, face) pairs of walls drawn, ascending.
  std::vector<std::pair<std::size_t, std::size_t>> drawn_pairs() const {
    std::vector<std::pair<std::size_t, std::size_t>> out;
    for (const auto& d : drawn)
      if (!d.detail) out.push_back({d.sector, d.face});
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }
};

namespace detail {

template <Kernel K>
class PortalRenderer {
 public:
  using FT = typename K::FT;
  using P2 = Point2<FT>;
  using Screen = ScreenPolygon<FT>;

  PortalRenderer(const K& k, const Sectors<K>& s, const PortalCamera<FT>& cam, const PortalRenderOptions& o, const SectorDetails<K>* details)
      : k_(k), s_(s), o_(o), details_(details), zn_(FT(-cam.near_)) {
    if (k.sign(cam.near_) != Sign::positive) throw Error(ErrorCode::bad_argument, "near: the near distance must be positive");
    if (k.sign(cam.tan_x) != Sign::positive || k.sign(cam.tan_y) != Sign::positive)
      throw Error(ErrorCode::bad_argument, "camera: the screen needs a positive width and height");
    if (o.mirrors.size() > s.walls().polygons.size())
      throw Error(ErrorCode::bad_argument, "mirrors: " + std::to_string(o.mirrors.size()) + " marks for " + std::to_string(s.walls().polygons.size()) + " walls");
    add_view(cam, View::none, Sign::zero, {});
  }

  PortalRenderResult<FT> run() {
    const auto start = s_.sectors_containing(views_[0].cam.eye);
    if (start.empty()) throw Error(ErrorCode::bad_argument, "eye: outside every sector (outside the bounds)");
    on_path_.assign(s_.sectors().size(), false);
    const FT tx = views_[0].cam.tan_x, ty = views_[0].cam.tan_y, mx = FT(-tx), my = FT(-ty);
    Region screen;
    screen.rect = {P2{mx, my}, P2{tx, ty}};
    if (o_.region == ClipRegion::polygon) screen.lines = {{{mx, my}, {tx, my}}, {{tx, my}, {tx, ty}}, {{tx, ty}, {mx, ty}}, {{mx, ty}, {mx, my}}};
    for (std::size_t s : start) visit(0, s, screen, {PortalVisit::none, PortalVisit::none, PortalVisit::none, 0, 0});
    return std::move(r_);
  }

 private:
  struct Line {
    P2 c, d;  // the region lies on the closed left side of c → d
  };
  struct Region {
    std::vector<Line> lines;  // polygon regions
    std::vector<P2> rect;     // rectangle regions: the low and the high corner
  };
  // A wall of a sector facing a view's eye, on the screen: wall `wall` on the sector's face
  // in plane `plane`, the sector on side `inside` of it.
  struct OnScreen {
    std::size_t wall, plane;
    Sign inside;
    Screen polygon;
  };
  // A camera, the real one (view 0) or one reflected through the mirrors `mirrors`; a
  // reflected view keeps the closed side `keep` of plane `clip` (its last mirror's).
  struct View {
    static constexpr std::size_t none = static_cast<std::size_t>(-1);
    PortalCamera<FT> cam;
    std::size_t clip;
    Sign keep;
    std::vector<std::size_t> mirrors;
    std::vector<std::pair<bool, std::pair<Screen, bool>>> portal_screen;  // computed, value
    std::vector<std::pair<bool, std::vector<OnScreen>>> walls;            // computed, value
    std::vector<std::pair<bool, std::vector<OnScreen>>> details;          // computed, value (wall: the detail)
  };
  struct From {
    std::size_t parent, portal, mirror, depth, reflections;
  };

  static Sign flip(Sign s) { return s == Sign::positive ? Sign::negative : s == Sign::negative ? Sign::positive : Sign::zero; }

  void add_view(const PortalCamera<FT>& cam, std::size_t clip, Sign keep, std::vector<std::size_t> mirrors) {
    View v{cam, clip, keep, std::move(mirrors), {}, {}};
    v.portal_screen.resize(s_.portals().size());
    v.walls.resize(s_.sectors().size());
    v.details.resize(s_.sectors().size());
    views_.push_back(std::move(v));
  }

  bool is_mirror(std::size_t wall) const { return wall < o_.mirrors.size() && o_.mirrors[wall]; }

  // The reflection x − 2 ((n·x + d) / n·n) n through plane h, and of a vector v − 2 (n·v /
  // n·n) n: field operations on the plane's equation (from three stored points), exact
  // under exact kernels.
  FT reflection_scale(const Plane3<FT>& h, const FT& along) const {
    const FT nn = dot(h.normal, h.normal);
    if (k_.sign(nn) != Sign::positive) throw Error(ErrorCode::degenerate, "mirrors: a mirror's plane has no normal in this kernel");
    return FT(FT(along + along) / nn);
  }
  Point3<FT> reflect(const Plane3<FT>& h, const Point3<FT>& x) const {
    return x - reflection_scale(h, FT(dot(h.normal, Vector3<FT>{x.x, x.y, x.z}) + h.offset)) * h.normal;
  }
  Vector3<FT> reflect(const Plane3<FT>& h, const Vector3<FT>& v) const { return v - reflection_scale(h, dot(h.normal, v)) * h.normal; }

  // The closed part of `poly` left of c → d (one Sutherland–Hodgman pass, canonical cuts).
  Screen clip_line(const Screen& poly, const Line& l) const {
    const FT dx = FT(l.d.x - l.c.x), dy = FT(l.d.y - l.c.y);
    auto side = [&](const P2& p) { return k_.orient2d(l.c, l.d, p); };
    auto value = [&](const P2& p) { return FT(FT(dx * FT(p.y - l.c.y)) - FT(dy * FT(p.x - l.c.x))); };
    return clip_pass(k_, poly, side, value, [](auto&) {}, InsidePolicy::closed);
  }

  // The closed part of `poly` in the rectangle [lo, hi]; cuts get the boundary's coordinate
  // exactly, as the near-plane clipper's get z = zn.
  Screen clip_rectangle(Screen poly, const P2& lo, const P2& hi) const {
    for (int pass = 0; pass < 4 && !poly.empty(); ++pass) {
      const bool x = pass % 2 == 0, low = pass < 2;
      const FT& bound = x ? (low ? lo.x : hi.x) : (low ? lo.y : hi.y);
      auto coord = [x](const P2& p) -> const FT& { return x ? p.x : p.y; };
      auto side = [&](const P2& p) { return low ? k_.compare(coord(p), bound) : k_.compare(bound, coord(p)); };
      auto value = [&](const P2& p) { return low ? FT(coord(p) - bound) : FT(bound - coord(p)); };
      auto snap = [&](ClipVertex<P2, FT>& v) { (x ? v.point.x : v.point.y) = bound; };
      poly = clip_pass(k_, poly, side, value, snap, InsidePolicy::closed);
    }
    return poly;
  }

  Screen clip_to(const Screen& poly, const Region& r) const {
    if (o_.region == ClipRegion::rectangle) return clip_rectangle(poly, r.rect[0], r.rect[1]);
    Screen out = poly;
    for (std::size_t i = 0; i < r.lines.size() && !out.empty(); ++i) out = clip_line(out, r.lines[i]);
    return out;
  }

  // A world polygon on view v's screen: clipped to the view's mirror side (reflected views),
  // to camera coordinates, clipped to the closed far side of the near plane, projected to
  // (x / −z, y / −z). Empty when nothing is left.
  Screen project(const View& v, const Polygon3<FT>& world) const {
    Polygon3<FT> clipped;
    if (v.clip != View::none) clipped = detail::clip_to_plane(k_, s_.planes()[v.clip], world, v.keep);
    ClipPolygon<Point3<FT>, FT> cam;
    for (const auto& p : v.clip == View::none ? world : clipped) {
      const Vector3<FT> w = p - v.cam.eye;
      cam.push_back({{dot(w, v.cam.right), dot(w, v.cam.up), FT(-dot(w, v.cam.forward))}, {}});
    }
    if (cam.size() < 3) return {};
    cam = clip_near(k_, cam, zn_);
    Screen out;
    for (const auto& c : cam) {
      const FT depth = FT(-c.point.z);
      out.push_back({{FT(c.point.x / depth), FT(c.point.y / depth)}, {}});
    }
    return out;
  }

  // `p` counter-clockwise, and whether it has area (a polygon that meets the near plane's
  // far side in a segment or a point only has none, and is not passed).
  std::pair<Screen, bool> oriented(Screen p) const {
    Sign orientation = Sign::zero;
    for (std::size_t j = 1; j + 1 < p.size() && orientation == Sign::zero; ++j)
      orientation = k_.orient2d(p[0].point, p[j].point, p[j + 1].point);
    if (orientation == Sign::negative) std::reverse(p.begin(), p.end());
    return {std::move(p), orientation != Sign::zero};
  }

  const std::pair<Screen, bool>& portal_on_screen(View& v, std::size_t i) {
    auto& slot = v.portal_screen[i];
    if (slot.first) return slot.second;
    slot.first = true;
    slot.second = oriented(project(v, s_.portals()[i].polygon));
    return slot.second;
  }

  // The walls of sector s that face view v's eye, on the screen. A line of sight inside the
  // sector meets a face only from the sector's side, and it is on that side all the way back
  // to the eye (it crosses the plane once), so a face whose plane has the eye on the other
  // side, or on it, is never seen from here.
  const std::vector<OnScreen>& walls_on_screen(View& v, std::size_t s) {
    auto& slot = v.walls[s];
    if (slot.first) return slot.second;
    slot.first = true;
    const auto& faces = s_.sectors()[s].faces;
    for (const SectorWall<FT>& w : s_.sector_walls()[s]) {
      const auto& f = faces[w.face];
      if (k_.side_of_plane(s_.planes()[f.plane].through, v.cam.eye) != f.inside) continue;
      if (Screen p = project(v, w.polygon); !p.empty()) slot.second.push_back({w.wall, f.plane, f.inside, std::move(p)});
    }
    return slot.second;
  }

  // The detail pieces of sector s on view v's screen. Details are two-sided: one whose plane
  // holds the eye is seen edge-on (no line of sight meets it) and is skipped.
  const std::vector<OnScreen>& details_on_screen(View& v, std::size_t s) {
    auto& slot = v.details[s];
    if (slot.first) return slot.second;
    slot.first = true;
    if (!details_) return slot.second;
    for (const SectorDetail<FT>& d : details_->per_sector()[s]) {
      if (k_.side_of_plane(d.plane, v.cam.eye) == Sign::zero) continue;
      if (Screen p = project(v, d.polygon); !p.empty()) slot.second.push_back({d.detail, View::none, Sign::zero, std::move(p)});
    }
    return slot.second;
  }

  // The region behind a portal: its projection intersected with `r`; false when empty.
  bool next_region(const Screen& portal, const Region& r, Region& out) const {
    if (o_.region == ClipRegion::rectangle) {
      P2 lo = portal[0].point, hi = portal[0].point;
      for (const auto& v : portal) {
        if (k_.compare(v.point.x, lo.x) == Sign::negative) lo.x = v.point.x;
        if (k_.compare(v.point.y, lo.y) == Sign::negative) lo.y = v.point.y;
        if (k_.compare(v.point.x, hi.x) == Sign::positive) hi.x = v.point.x;
        if (k_.compare(v.point.y, hi.y) == Sign::positive) hi.y = v.point.y;
      }
      const P2 &rlo = r.rect[0], &rhi = r.rect[1];
      out.rect = {P2{k_.compare(lo.x, rlo.x) == Sign::positive ? lo.x : rlo.x, k_.compare(lo.y, rlo.y) == Sign::positive ? lo.y : rlo.y},
                  P2{k_.compare(hi.x, rhi.x) == Sign::negative ? hi.x : rhi.x, k_.compare(hi.y, rhi.y) == Sign::negative ? hi.y : rhi.y}};
      return k_.compare(out.rect[0].x, out.rect[1].x) != Sign::positive && k_.compare(out.rect[0].y, out.rect[1].y) != Sign::positive;
    }
    const Screen inter = clip_to(portal, r);
    if (inter.empty()) return false;
    // The new region's lines: the portal's edges, and the old lines that the portal does
    // not lie strictly inside of. When every vertex of the (convex) portal is strictly
    // inside a line, so is the new region, and the line bounds nothing. The test is on the
    // projected portal's own vertices, never on cut points: a cut vertex on a line can round
    // to its strict inside, and dropping a line that bounds the region grows the region (on
    // turned corridors that made the region after four windows several times too large in
    // float, double and filtered, docs/portals.md).
    for (const Line& l : r.lines) {
      bool inside = true;
      for (std::size_t i = 0; i < portal.size() && inside; ++i) inside = k_.orient2d(l.c, l.d, portal[i].point) == Sign::positive;
      if (!inside) out.lines.push_back(l);
    }
    for (std::size_t i = 0; i < portal.size(); ++i) {
      const P2& c = portal[i].point;
      const P2& d = portal[(i + 1) % portal.size()].point;
      if (compare_lexicographic(k_, c, d) != Sign::zero) out.lines.push_back({c, d});
    }
    return true;
  }

  // Through mirror `m` (drawn in visit `id` of view `vi`, in sector `sector`, on plane
  // `plane` with the sector on side `inside`): the view reflected through the mirror's plane
  // visits the sector again, from a fresh path, with the mirror's region.
  void pass_mirror(std::size_t vi, std::size_t id, std::size_t sector, const OnScreen& m, const Region& region, const From& from) {
    const auto& [screen, has_area] = oriented(m.polygon);
    Region next;
    if (!has_area || !next_region(screen, region, next)) return;
    const Plane3<FT>& h = s_.planes()[m.plane].equation;
    const PortalCamera<FT>& c = views_[vi].cam;
    std::vector<std::size_t> mirrors = views_[vi].mirrors;
    mirrors.push_back(m.wall);
    add_view({reflect(h, c.eye), reflect(h, c.right), reflect(h, c.up), reflect(h, c.forward), c.tan_x, c.tan_y, c.near_}, m.plane, m.inside,
             std::move(mirrors));
    std::vector<bool> path(s_.sectors().size(), false);
    std::swap(path, on_path_);
    visit(views_.size() - 1, sector, next, {id, PortalVisit::none, m.wall, from.depth + 1, from.reflections + 1});
    std::swap(path, on_path_);
  }

  void visit(std::size_t vi, std::size_t sector, const Region& region, const From& from) {
    if (r_.visits.size() >= o_.max_visits)
      throw Error(ErrorCode::limit_exceeded, "portal_render: more than " + std::to_string(o_.max_visits) + " sector visits");
    const std::size_t id = r_.visits.size();
    r_.visits.push_back({sector, from.depth, from.parent, from.portal, from.mirror, from.reflections});
    r_.depth = std::max(r_.depth, from.depth);
    r_.reflections = std::max(r_.reflections, from.reflections);
    // views_ is a deque: this view and its caches stay where they are while mirrors add views.
    View& v = views_[vi];
    for (const OnScreen& w : walls_on_screen(v, sector)) {
      Screen part = clip_to(w.polygon, region);
      if (part.empty()) continue;
      r_.drawn.push_back({sector, w.wall, id, std::move(part), v.mirrors});
      if (is_mirror(w.wall) && from.reflections < o_.max_reflections) pass_mirror(vi, id, sector, w, region, from);
    }
    for (const OnScreen& d : details_on_screen(v, sector))
      if (Screen part = clip_to(d.polygon, region); !part.empty()) r_.drawn.push_back({sector, d.wall, id, std::move(part), v.mirrors, true});
    on_path_[sector] = true;
    for (std::size_t i : s_.sector_portals()[sector]) {
      const Portal<FT>& p = s_.portals()[i];
      const std::size_t to = p.back == sector ? p.front : p.back;
      // Front-facing: the eye strictly on this sector's side of the portal's plane (the
      // back sector lies on the plane's negative side). A path never re-enters a sector
      // (a line of sight crosses a convex cell once; the guard only matters when rounded
      // decisions disagree).
      const Sign here = p.back == sector ? Sign::negative : Sign::positive;
      if (on_path_[to] || k_.side_of_plane(s_.planes()[p.plane].through, v.cam.eye) != here) continue;
      const auto& [screen, has_area] = portal_on_screen(v, i);
      if (!has_area) continue;
      Region next;
      if (next_region(screen, region, next)) visit(vi, to, next, {id, i, PortalVisit::none, from.depth + 1, from.reflections});
    }
    on_path_[sector] = false;
  }

  const K& k_;
  const Sectors<K>& s_;
  PortalRenderOptions o_;
  const SectorDetails<K>* details_;
  FT zn_;
  std::deque<View> views_;
  std::vector<bool> on_path_;
  PortalRenderResult<FT> r_;
};

}  // namespace detail

// Portal rendering of `sectors` from `camera`: Error(bad_argument) when the eye is outside
// every sector, the camera has no screen or a near distance that is not positive, or there
// are more mirror marks than walls, Error(limit_exceeded) beyond options.max_visits sector
// visits. An eye on a face shared by sectors starts in each of them. `details`, when given
// (built from the same sectors), are drawn in every visit of the sectors they meet.
template <Kernel K>
PortalRenderResult<typename K::FT> portal_render(const K& k, const Sectors<K>& sectors, const PortalCamera<typename K::FT>& camera,
                                                 const PortalRenderOptions& options = {}, const SectorDetails<K>* details = nullptr) {
  return detail::PortalRenderer<K>(k, sectors, camera, options, details).run();
}

}  // namespace sightline
