// Near-plane clipping in camera space: the camera looks down −z, so the visible side of
// the near plane z = zn (zn < 0) is z ≤ zn. One Sutherland–Hodgman pass
// (sutherland_hodgman.hpp) with the side decided by an exact comparison of z with zn, in
// every kernel, and the cut taken canonically (crack-free), attributes along.
//
// Erratum (docs/design.md): with a = (zn − s.z) / (e.z − s.z), the clipped point is
// s·(1 − a) + e·a; the listing swaps the weights. Here the cut is s + a (e − s) from the
// canonical endpoint s, and its z is then set to zn exactly (it is zn in exact arithmetic),
// so no cut vertex lands behind the near plane in any kernel. x, y and the attributes
// stay rounded in inexact kernels (measured by the clip_near op: wrong-attribute,
// duplicate-vertex, spurious-empty; behind-near-plane counts vertices with z > zn).
#pragma once

#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/clip/sutherland_hodgman.hpp>

namespace sightline {

struct NearClipOptions {
  InsidePolicy inside = InsidePolicy::closed;  // whether vertices on the plane count as inside
};

template <Kernel K>
ClipPolygon<Point3<typename K::FT>, typename K::FT> clip_near(const K& k, const ClipPolygon<Point3<typename K::FT>, typename K::FT>& polygon,
                                                             const typename K::FT& zn, const NearClipOptions& options = {}) {
  using FT = typename K::FT;
  using P = Point3<FT>;
  if (k.sign(zn) != Sign::negative) throw Error(ErrorCode::bad_argument, "zn: the near plane must be at z = zn < 0");
  auto side = [&](const P& p) { return k.compare(zn, p.z); };  // positive when z < zn: in front
  auto value = [&](const P& p) { return FT(zn - p.z); };
  auto snap = [&](ClipVertex<P, FT>& v) { v.point.z = zn; };
  return clip_pass(k, polygon, side, value, snap, options.inside);
}

}  // namespace sightline
