// Sutherland–Hodgman clipping: a polygon against one half-space at a time, each pass
// keeping the vertices on the inside and cutting every edge that crosses the boundary
// with the canonical cut (geom/cut.hpp), so neighbours that share an edge get
// bitwise identical cut points. The pass is generic over the point type and the
// half-space; clip2d (below), clip_near (near_plane.hpp) and clip_frustum
// (frustum_clip.hpp) are passes with different half-spaces.
//
// Errata of the classic listings (docs/design.md), corrected here:
// - the cut parameter is t = f(C) / (f(C) − f(D)) for the affine function f of the
//   boundary, i.e. t = ((P − C)·n) / ((D − C)·n), never the edge's length;
// - a vertex exactly on the boundary is neither dropped nor duplicated: an edge is cut
//   only when its endpoints are *strictly* on opposite sides, so an on-line vertex is
//   emitted once, as itself. The policy says whether it counts as inside:
//     closed — every on-line vertex is kept (the result is the closed intersection, and
//              may contain zero-area parts: a subject touching the line from outside
//              leaves that vertex);
//     open   — an on-line vertex is kept only next to a vertex that is not strictly
//              outside, and a pass with no vertex strictly inside returns empty (the
//              closure of the intersection with the open half-plane).
//   Both have the exact intersection area. Optional cleanup removes duplicate vertices and
//   collinear (180°) vertices by exact predicates.
//
// Failure modes in inexact kernels (measured by the clip2d op): a rounded cut lies a hair
// outside the boundary (outside-boundary), the result shrinks or vanishes (lost-area,
// spurious-empty), rounded cut points coincide or become collinear (duplicate-vertex,
// degenerate-edge), interpolated attributes drift (wrong-attribute).
#pragma once

#include <cstddef>
#include <type_traits>
#include <utility>
#include <vector>

#include <sightline/geom/cut.hpp>
#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/point.hpp>
#include <sightline/geom/polygon.hpp>
#include <sightline/predicates/error.hpp>
#include <sightline/predicates/sign.hpp>

namespace sightline {

enum class InsidePolicy { closed, open };

// A polygon vertex with its per-vertex attributes (colours, texture coordinates, depth),
// which clipping interpolates linearly along the cut edge, and (kernels with implicit 2D
// points only; an empty member otherwise) the label of the edge leaving it: the line
// through two input points that edge lies on.
template <class P, class FT, class L = NoEdgeLabel>
struct ClipVertex {
  P point;
  std::vector<FT> attributes;
  [[no_unique_address]] L edge{};
};

template <class P, class FT, class L = NoEdgeLabel>
using ClipPolygon = std::vector<ClipVertex<P, FT, L>>;

// The 2D polygon clip2d takes and returns under kernel K: ClipPolygon<Point2<FT>, FT> for
// every coordinate kernel; implicit points, exact attributes and edge labels under a
// kernel with implicit 2D points (ImplicitPoints2).
template <class K>
using ClipPolygon2Of = ClipPolygon<PointOf2<K>, AttributeOf<K>, LineLabelOf<K>>;

// Builds a ClipPolygon of kernel K from points and (optionally, one list per point)
// attributes; the kernel fixes the number type, the points the point type. Under a kernel
// with implicit 2D points, 2D input points become its input vertices, each edge is
// labelled with its own line, and attributes are converted exactly to its Attribute type
// (also the attributes' default type, so that clip_near's 3D input polygon under such a
// kernel has exact attributes).
template <Kernel K, class P, class FT = AttributeOf<K>>
auto make_clip_polygon(const K& k, const std::vector<P>& points, const std::vector<std::vector<FT>>& attributes = {}) {
  if (!attributes.empty() && attributes.size() != points.size())
    throw Error(ErrorCode::wrong_arity, "attributes: expected one list per vertex");
  constexpr bool implicit = ImplicitPoints2<K> && std::is_same_v<P, Point2<typename K::FT>>;
  using Out = std::conditional_t<implicit, ClipPolygon2Of<K>, ClipPolygon<P, FT>>;
  using A = typename Out::value_type;
  Out poly;
  poly.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    if constexpr (implicit) {
      poly.push_back({k.input_point(points[i]), {}, k.input_edge(points[i], points[(i + 1) % points.size()])});
      if (!attributes.empty())
        for (const auto& a : attributes[i]) poly.back().attributes.push_back(AttributeOf<K>(a));
    } else {
      (void)k;
      poly.push_back(A{points[i], attributes.empty() ? std::vector<FT>{} : attributes[i]});
    }
    if (poly.back().attributes.size() != poly.front().attributes.size())
      throw Error(ErrorCode::wrong_arity, "attributes: every vertex needs the same number of attributes");
  }
  return poly;
}

// The canonical cut of edge (a, b), where f(a) = fa and f(b) = fb are on strictly opposite
// sides by the caller's predicate, with every attribute interpolated at the same parameter.
// If the rounded values fa and fb are equal (an inexact kernel whose predicate saw a
// crossing its rounded values cannot resolve), the cut is the lexicographically first
// endpoint: still the same for both polygons that share the edge.
template <Kernel K, class P>
ClipVertex<P, typename K::FT> cut_vertex(const K& k, const ClipVertex<P, typename K::FT>& a, const ClipVertex<P, typename K::FT>& b,
                                         const typename K::FT& fa, const typename K::FT& fb) {
  if (k.compare(fa, fb) == Sign::zero) return compare_lexicographic(k, a.point, b.point) != Sign::positive ? a : b;
  const auto c = canonical_cut(k, a.point, b.point, fa, fb);
  // A cut at t = 0 or t = 1 (exactly, or by rounding or clamping) is that endpoint itself,
  // bit for bit: lerp would round c + 1 (d - c) to a point a hair from d.
  if (k.sign(c.t) == Sign::zero) return c.from_a ? a : b;
  if (k.compare(c.t, FieldOf<K>(c.t / c.t)) == Sign::zero) return c.from_a ? b : a;
  ClipVertex<P, typename K::FT> v{c.apply(a.point, b.point), {}};
  v.attributes.reserve(a.attributes.size());
  for (std::size_t j = 0; j < a.attributes.size(); ++j) v.attributes.push_back(c.apply(a.attributes[j], b.attributes[j]));
  return v;
}

inline bool strictly_opposite(Sign a, Sign b) {
  return (a == Sign::positive && b == Sign::negative) || (a == Sign::negative && b == Sign::positive);
}

// One Sutherland–Hodgman pass against the half-space { side(p) > 0 } (closed: ≥ 0), with
// the cut construction given:
//   side(p)   -> Sign, the exact-as-the-kernel-allows predicate (positive inside);
//   cut(a, b) -> V, the vertex where edge (a, b) crosses the boundary (called only when
//                side(a) and side(b) are strictly opposite);
//   boundary  the label of an edge the pass adds along the boundary (edge labels are
//             empty, and every assignment to them a no-op, for coordinate kernels).
// Each output vertex's edge label names the line its outgoing edge lies on: its input
// edge's label while the output follows that edge (to the next input vertex or to the
// cut on it), the boundary's where the output leaves the input along the boundary (after
// an exiting cut, or after an on-line vertex whose successor is outside).
//
// clip_pass_into writes the result into caller-owned buffers (out: the vertices, its old
// contents dropped and its capacity kept; s: the sides), so a clipper running several
// passes allocates for them once, and returns false, leaving out untouched, when every
// vertex is strictly inside (the result is `in` itself, not copied). clip_pass_with
// returns the result as a new vector.
template <Kernel K, class V, class Side, class Cut, class L>
bool clip_pass_into(const K& k, const std::vector<V>& in, std::vector<V>& out, std::vector<Sign>& s, Side&& side, Cut&& cut, const L& boundary,
                    InsidePolicy policy) {
  (void)k;
  const std::size_t n = in.size();
  if (n == 0) return out.clear(), true;
  s.resize(n);
  bool any_inside = false, any_kept = false, all_inside = true;
  for (std::size_t i = 0; i < n; ++i) {
    s[i] = side(in[i].point);
    any_inside = any_inside || s[i] == Sign::positive;
    any_kept = any_kept || s[i] != Sign::negative;
    all_inside = all_inside && s[i] == Sign::positive;
  }
  if (all_inside) return false;
  out.clear();
  if (policy == InsidePolicy::open ? !any_inside : !any_kept) return true;
  out.reserve(n + 2);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t prev = (i + n - 1) % n, next = (i + 1) % n;
    bool keep = s[i] == Sign::positive;
    if (s[i] == Sign::zero)
      keep = policy == InsidePolicy::closed || s[prev] != Sign::negative || s[next] != Sign::negative;
    if (keep) {
      out.push_back(in[i]);
      if (s[i] == Sign::zero && s[next] == Sign::negative) out.back().edge = boundary;
    }
    if (strictly_opposite(s[i], s[next])) {
      out.push_back(cut(in[i], in[next]));
      out.back().edge = s[i] == Sign::positive ? boundary : in[i].edge;
    }
  }
  return true;
}

template <Kernel K, class V, class Side, class Cut, class L>
std::vector<V> clip_pass_with(const K& k, const std::vector<V>& in, Side&& side, Cut&& cut, const L& boundary, InsidePolicy policy) {
  std::vector<V> out;
  std::vector<Sign> s;
  if (!clip_pass_into(k, in, out, s, side, cut, boundary, policy)) return in;
  return out;
}

// One pass with the canonical cut of the coordinate kernels:
//   value(p) -> FT, a function affine along edges with side's sign in exact arithmetic,
//               evaluated the same way for equal points (the canonical cut needs it);
//   snap(v)  -> void, puts a cut vertex exactly on the boundary where the boundary is a
//               coordinate equation (z = zn, x = w), else does nothing.
template <Kernel K, class P, class Side, class Value, class Snap>
ClipPolygon<P, typename K::FT> clip_pass(const K& k, const ClipPolygon<P, typename K::FT>& in, Side&& side, Value&& value, Snap&& snap,
                                         InsidePolicy policy) {
  auto cut = [&](const ClipVertex<P, typename K::FT>& a, const ClipVertex<P, typename K::FT>& b) {
    auto v = cut_vertex(k, a, b, value(a.point), value(b.point));
    snap(v);
    return v;
  };
  return clip_pass_with(k, in, side, cut, NoEdgeLabel{}, policy);
}

// clip2d's cut of edge (a, b) by the boundary line through c and d, where f is the line's
// edge function (affine in p): a customization point with a default, as split_fragment's
// cut is. Coordinate kernels: the canonical cut from the values f(a), f(b) (cut_vertex),
// bit for bit as before. A kernel with implicit 2D points builds the cut with k.cut_edge
// from the edge's label and the boundary's two input points, so every cut is the
// intersection of two input lines (never a point of a constructed point), and interpolates
// the attributes exactly at the cut's parameter along the edge.
template <Kernel K, class V, class P, class Value>
V cut_at_line(const K& k, const V& a, const V& b, const P& c, const P& d, Value&& value) {
  if constexpr (!ImplicitPoints2<K>) {
    (void)c, (void)d;
    return cut_vertex(k, a, b, value(a.point), value(b.point));
  } else {
    (void)value;
    V v{k.cut_edge(a.edge, c, d), {}, a.edge};
    if (!a.attributes.empty()) {
      const auto t = k.cut_parameter(a.point, b.point, c, d);
      v.attributes.reserve(a.attributes.size());
      for (std::size_t j = 0; j < a.attributes.size(); ++j) v.attributes.push_back(a.attributes[j] + t * (b.attributes[j] - a.attributes[j]));
    }
    return v;
  }
}

struct Clip2dOptions {
  InsidePolicy inside = InsidePolicy::closed;
  bool cleanup = false;  // remove duplicate and collinear (180°) vertices at the end
  // The most vertex visits (the sum of the polygon sizes the passes clip: from m n up to
  // m (n + m) for n subject and m boundary vertices) before Error(limit_exceeded); 0: no
  // bound.
  std::size_t max_work = 0;
};

// Clips a polygon (any simple polygon, convex or not, either orientation) against a
// strictly convex boundary of either orientation (Error otherwise, see
// convex_orientation). The result keeps the subject's orientation; with a non-convex
// subject it may have zero-width bridges along the boundary (Sutherland–Hodgman's
// single-polygon output).
// Under a kernel with implicit 2D points (ImplicitPoints2) the boundary's points and the
// subject's input vertices are its inputs, every cut is a line-line intersection of input
// points (cut_at_line) and every decision an exact predicate on such points.
template <Kernel K>
ClipPolygon2Of<K> clip2d(const K& k, ClipPolygon2Of<K> subject, const std::vector<Point2<typename K::FT>>& boundary, Clip2dOptions options = {}) {
  using FT = typename K::FT;
  using P = Point2<FT>;
  using V = typename ClipPolygon2Of<K>::value_type;
  const Sign orientation = convex_orientation(k, boundary);
  const std::size_t m = boundary.size();
  std::size_t work = 0;
  for (std::size_t e = 0; e < m && !subject.empty(); ++e) {
    work += subject.size();
    if (options.max_work != 0 && work > options.max_work)
      throw Error(ErrorCode::limit_exceeded, "clip2d: more than " + std::to_string(options.max_work) + " vertex visits (at boundary edge " +
                                                 std::to_string(e) + " of " + std::to_string(m) + ")");
    const P& c = boundary[e];
    const P& d = boundary[(e + 1) % m];
    const FT dx = FT(d.x - c.x), dy = FT(d.y - c.y);
    // Inside is the side the boundary turns to: left of each edge when counter-clockwise.
    auto side = [&](const PointOf2<K>& p) {
      const Sign s = k.orient2d(c, d, p);
      return orientation == Sign::positive ? s : Sign(-static_cast<int>(s));
    };
    // f(p) = (d − c) × (p − c), the edge function of the line, affine in p.
    auto value = [&](const P& p) { return FT(dx * FT(p.y - c.y) - dy * FT(p.x - c.x)); };
    auto cut = [&](const V& a, const V& b) { return cut_at_line(k, a, b, c, d, value); };
    LineLabelOf<K> on_boundary{};
    if constexpr (ImplicitPoints2<K>) on_boundary = k.input_edge(c, d);
    subject = clip_pass_with(k, subject, side, cut, on_boundary, options.inside);
  }
  if (options.cleanup) subject = remove_degenerate_vertices(k, std::move(subject));
  return subject;
}

}  // namespace sightline
