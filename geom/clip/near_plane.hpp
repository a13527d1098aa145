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
// Under `implicit` a cut vertex is the input edge's line cut by z = zn, kept exactly
// (ImplicitPoint3's zcut), and attributes are exact rationals.
#pragma once

#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/clip/sutherland_hodgman.hpp>

namespace sightline {

struct NearClipOptions {
  InsidePolicy inside = InsidePolicy::closed;  // whether vertices on the plane count as inside
};

// The 3D polygon clip_near returns under kernel K: ClipPolygon<Point3<FT>, FT> for every
// coordinate kernel; the kernel's vertices (input points and cuts of input edges) with
// exact attributes under a kernel with implicit points.
template <class K>
using ClipPolygon3Of = ClipPolygon<PointOf3<K>, AttributeOf<K>>;

namespace detail {
// The near plane's customization points, with the coordinate kernels' defaults (bit for
// bit the code before implicit points).
// The input polygon as the pass's vertices: itself for coordinate kernels; input vertices
// of the kernel otherwise.
template <Kernel K, class A>
decltype(auto) near_input(const K& k, const ClipPolygon<Point3<typename K::FT>, A>& polygon) {
  if constexpr (!ImplicitPoints<K>) {
    (void)k;
    return (polygon);
  } else {
    ClipPolygon3Of<K> r;
    r.reserve(polygon.size());
    for (const auto& v : polygon) r.push_back({k.input_point(v.point), v.attributes});
    return r;
  }
}
// The side of z = zn a vertex lies on: positive when z < zn (in front).
template <Kernel K>
Sign near_side(const K& k, const typename K::FT& zn, const PointOf3<K>& p) {
  if constexpr (!ImplicitPoints<K>) return k.compare(zn, p.z);
  else return k.compare_z(zn, p);
}
// The cut of edge (a, b), whose endpoints lie strictly on opposite sides. Coordinate
// kernels: the canonical cut of zn − z (cut_vertex), its z then set to zn exactly (it is
// zn in exact arithmetic), so no cut vertex lands behind the plane in any kernel. Implicit
// points: the exact point where the input edge's line meets z = zn (k.cut_at_z; the pass
// runs once on input vertices, so every cut is of an input edge), attributes interpolated
// exactly at its parameter.
template <Kernel K, class V>
V near_cut(const K& k, const V& a, const V& b, const typename K::FT& zn) {
  using FT = typename K::FT;
  if constexpr (!ImplicitPoints<K>) {
    V v = cut_vertex(k, a, b, FT(zn - a.point.z), FT(zn - b.point.z));
    v.point.z = zn;
    return v;
  } else {
    V v{k.cut_at_z(a.point, b.point, zn), {}};
    if (!a.attributes.empty()) {
      const auto t = k.z_cut_parameter(a.point, b.point, zn);
      v.attributes.reserve(a.attributes.size());
      for (std::size_t j = 0; j < a.attributes.size(); ++j) v.attributes.push_back(a.attributes[j] + t * (b.attributes[j] - a.attributes[j]));
    }
    return v;
  }
}
}  // namespace detail

// Clips a camera-space polygon by the near plane z = zn < 0 (Error(bad_argument)
// otherwise), keeping z <= zn. Under a kernel with implicit points the polygon's points
// are its inputs and the result's cut vertices are exact (ClipPolygon3Of).
template <Kernel K>
ClipPolygon3Of<K> clip_near(const K& k, const ClipPolygon<Point3<typename K::FT>, AttributeOf<K>>& polygon, const typename K::FT& zn,
                            const NearClipOptions& options = {}) {
  using V = typename ClipPolygon3Of<K>::value_type;
  if (k.sign(zn) != Sign::negative) throw Error(ErrorCode::bad_argument, "zn: the near plane must be at z = zn < 0");
  auto side = [&](const PointOf3<K>& p) { return detail::near_side(k, zn, p); };
  auto cut = [&](const V& a, const V& b) { return detail::near_cut(k, a, b, zn); };
  return clip_pass_with(k, detail::near_input(k, polygon), side, cut, NoEdgeLabel{}, options.inside);
}

}  // namespace sightline
