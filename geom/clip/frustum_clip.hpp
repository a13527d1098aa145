// Whole-frustum clipping in homogeneous clip space (Blinn and Newell, "Clipping using
// homogeneous coordinates", 1978): six Sutherland–Hodgman passes against
//   w + x ≥ 0, w − x ≥ 0, w + y ≥ 0, w − y ≥ 0, w + z ≥ 0 (gl) or z ≥ 0 (zero-to-one), w − z ≥ 0,
// before any perspective divide. Points with w ≤ 0 need no special case: w ± x ≥ 0 for
// both signs implies w ≥ |x|, so a vertex behind the eye is outside some plane and its
// edges are cut where they enter the view volume. Attributes are interpolated in clip
// space, linearly in t, which is what keeps them perspective-correct after the divide.
//
// Each side is an exact comparison of two stored coordinates (w against ±x), so the
// decisions are exact in every kernel; a cut is put exactly on its plane (x = w, ...),
// though later passes may move it off again by rounding (measured by the clip_frustum op:
// outside-boundary, spurious-empty, wrong-attribute, duplicate-vertex). Under `implicit`
// the cuts are kept exactly as the input that defines them (ImplicitPoint4Ref, by index,
// while the passes run; ImplicitPoint4 in the result), and the sides of cut points are
// indirect predicates (predicates/clip_space.hpp).
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/clip/sutherland_hodgman.hpp>
#include <sightline/predicates/error.hpp>

namespace sightline {

enum class DepthRange { gl, zero_to_one };  // −w ≤ z ≤ w, or 0 ≤ z ≤ w (Direct3D, Vulkan)

// The sign of a homogeneous point against plane `plane` (0..5 as listed above): positive
// inside. Exact in every kernel (a comparison of stored numbers; negation is exact).
template <Kernel K>
Sign frustum_side(const K& k, const Point4<typename K::FT>& p, int plane, DepthRange depth) {
  using FT = typename K::FT;
  switch (plane) {
    case 0: return k.compare(p.w, FT(-p.x));
    case 1: return k.compare(p.w, p.x);
    case 2: return k.compare(p.w, FT(-p.y));
    case 3: return k.compare(p.w, p.y);
    case 4: return depth == DepthRange::gl ? k.compare(p.w, FT(-p.z)) : k.sign(p.z);
    default: return k.compare(p.w, p.z);
  }
}

struct FrustumClipOptions {
  DepthRange depth = DepthRange::gl;           // -w <= z <= w (OpenGL) or 0 <= z <= w
  InsidePolicy inside = InsidePolicy::closed;  // whether vertices on a plane count as inside
};

// The clip-space polygon clip_frustum returns under kernel K: ClipPolygon<Point4<FT>, FT>
// for every coordinate kernel; the kernel's vertices (input points and cuts of them), exact
// attributes and edge labels under a kernel with implicit clip-space points.
template <class K>
using ClipPolygon4Of = ClipPolygon<PointOf4<K>, AttributeOf<K>, Line4LabelOf<K>>;


// Clips a clip-space polygon against the view volume. Under a kernel with implicit
// clip-space points (ImplicitPoints4) the polygon's points are its inputs, each cut is an
// input edge cut by a clip plane or the polygon's plane cut by two (never a point of a
// constructed point), every side an exact indirect predicate (predicates/clip_space.hpp),
// and attributes exact; the polygon must be planar in clip space (the kernel's
// plane_spanning_vertices says why, and refuses one that is not).
template <Kernel K>
ClipPolygon4Of<K> clip_frustum(const K& k, ClipPolygon<Point4<typename K::FT>, AttributeOf<K>> polygon, const FrustumClipOptions& options = {}) {
  using FT = typename K::FT;
  using P = Point4<FT>;
  const DepthRange depth = options.depth;
  if constexpr (ImplicitPoints4<K>) {
    // The passes run on vertices that refer to the input polygon by index (8 bytes a point)
    // and to their attribute list, kept aside once per vertex that has one: 24 bytes,
    // trivially copied by every pass. The result gets the self-contained points once, at the end.
    using R = decltype(k.input_point4(0));
    using A = std::vector<AttributeOf<K>>;
    struct W {
      R point;
      Line4LabelOf<K> edge;
      std::size_t attributes;  // index into lists
    };
    const std::size_t n = polygon.size();
    ClipPolygon4Of<K> out;
    if (n == 0) return out;
    // Two buffers and the sides, allocated once for the six passes (next when first needed).
    std::vector<W> poly(n), next;
    std::vector<Sign> sides;
    std::vector<A> lists;  // empty when no vertex has attributes
    bool attributed = false;
    for (std::size_t i = 0; i < n; ++i) {
      poly[i].point = k.input_point4(i), poly[i].edge = k.input_edge(i), poly[i].attributes = i;
      attributed = attributed || !polygon[i].attributes.empty();
    }
    if (attributed)
      for (auto& v : polygon) lists.push_back(std::move(v.attributes));
    // Fewer than three vertices span no plane; their cuts are never cut again (a closing
    // edge joins two cuts of one line by one plane: the same point), so any span will do.
    std::array<std::size_t, 3> span{0, 1 % n, 2 % n};
    if (n > 3) {
      std::vector<P> points;
      for (const auto& v : polygon) points.push_back(v.point);
      span = k.plane_spanning_vertices(points);
    }
    // Indices reach n at most (an edge's second vertex), so the wrap needs no division.
    auto vertex = [&](std::size_t i) -> const P& { return polygon[i < n ? i : i - n].point; };
    const auto in = k.clip_input(vertex, polygon[span[0]].point, polygon[span[1]].point, polygon[span[2]].point);
    for (int plane = 0; plane < 6 && !poly.empty(); ++plane) {
      const int h = plane == 4 && depth == DepthRange::zero_to_one ? 6 : plane;  // clip_space.hpp's numbering
      auto side = [&](const R& p) { return k.clip_side(p, h, in); };
      auto cut = [&](const W& s, const W& e) {
        W v;
        v.point = k.cut_at_clip_plane(s.edge, h, in);
        v.edge = s.edge;
        v.attributes = 0;
        if (attributed) {
          const A& as = lists[s.attributes];
          const A& ae = lists[e.attributes];
          A c;
          if (!as.empty()) {
            const auto t = k.clip_cut_parameter(s.point, e.point, h, in);
            c.reserve(as.size());
            for (std::size_t j = 0; j < as.size(); ++j) c.push_back(as[j] + t * (ae[j] - as[j]));
          }
          v.attributes = lists.size();
          lists.push_back(std::move(c));
        }
        return v;
      };
      if (clip_pass_into(k, poly, next, sides, side, cut, k.clip_plane_edge(h), options.inside)) poly.swap(next);
    }
    // Each result point is built in its slot, through a conversion the slot's initialization
    // calls (a value-initialized slot costs a rep stos of its 144 bytes, a copied temporary a
    // store-forwarding stall).
    struct Built {
      const K& k;
      const R& p;
      const decltype(in)& input;
      operator PointOf4<K>() const { return k.to_point(p, input); }
    };
    out.reserve(poly.size());
    // Each list index occurs once in a polygon (a pass emits each of its vertices and cuts once).
    for (const W& v : poly) {
#if defined(__cpp_aggregate_paren_init)
      out.emplace_back(Built{k, v.point, in}, attributed ? std::move(lists[v.attributes]) : A{}, v.edge);
#else
      // (Without C++20's parenthesized aggregate initialization, as in clang before 16: a
      // temporary, moved into the slot.)
      out.push_back({Built{k, v.point, in}, attributed ? std::move(lists[v.attributes]) : A{}, v.edge});
#endif
    }
    return out;
  } else {
    for (int plane = 0; plane < 6 && !polygon.empty(); ++plane) {
      auto side = [&](const P& p) { return frustum_side(k, p, plane, depth); };
      auto value = [&](const P& p) -> FT {
        switch (plane) {
          case 0: return FT(p.w + p.x);
          case 1: return FT(p.w - p.x);
          case 2: return FT(p.w + p.y);
          case 3: return FT(p.w - p.y);
          case 4: return depth == DepthRange::gl ? FT(p.w + p.z) : p.z;
          default: return FT(p.w - p.z);
        }
      };
      auto snap = [&](ClipVertex<P, FT>& v) {
        P& q = v.point;
        switch (plane) {
          case 0: q.x = FT(-q.w); break;
          case 1: q.x = q.w; break;
          case 2: q.y = FT(-q.w); break;
          case 3: q.y = q.w; break;
          case 4: q.z = depth == DepthRange::gl ? FT(-q.w) : FT(q.w - q.w); break;
          default: q.z = q.w;
        }
      };
      polygon = clip_pass(k, polygon, side, value, snap, options.inside);
    }
    return polygon;
  }
}

}  // namespace sightline
