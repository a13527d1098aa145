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
// outside-boundary, spurious-empty, wrong-attribute, duplicate-vertex).
#pragma once

#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/clip/sutherland_hodgman.hpp>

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

// Not for kernels with implicit points: its cuts of cuts are rounded coordinates there
// (docs/kernels.md, "Supported, and not yet").
template <Kernel K>
  requires(!ImplicitPoints<K>)
ClipPolygon<Point4<typename K::FT>, typename K::FT> clip_frustum(const K& k, ClipPolygon<Point4<typename K::FT>, typename K::FT> polygon,
                                                                const FrustumClipOptions& options = {}) {
  using FT = typename K::FT;
  using P = Point4<FT>;
  const DepthRange depth = options.depth;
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

}  // namespace sightline
