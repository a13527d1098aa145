// Splitting convex polygons by the plane of another polygon, the step shared by BSP trees
// and Newell's depth sort.
//
// Precision: a fragment keeps its source polygon's plane (the source's own input points,
// never its constructed vertices), and vertices are classified against a splitting plane
// with k.side_of_plane(PlaneThroughPoints of the splitter's source). Cut points come from
// geom/cut.hpp, so the two fragments of a split (and every neighbour cut by the same
// plane along a shared edge) get bitwise identical cut vertices. Under exact kernels all of
// this is exact. Under inexact kernels a rounded cut vertex can land a hair on the wrong
// side of a later splitting plane (failure mode `wrong-side-fragment`) and the fragments
// of a polygon no longer cover exactly its area (`crack`).
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include <sightline/geom/convex_polygon.hpp>
#include <sightline/geom/cut.hpp>
#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/plane.hpp>
#include <sightline/geom/point.hpp>
#include <sightline/geom/scene.hpp>
#include <sightline/predicates/error.hpp>
#include <sightline/predicates/sign.hpp>

namespace sightline {

// The plane of a source polygon: three of its input vertices (what predicates decide on)
// and the equation n·x + d = 0 constructed from them (what cut points are computed from).
// `axis` is a coordinate axis along which the polygon projects to a non-degenerate
// polygon, and `orientation` the sign of its projection's turn there.
template <class FT>
struct SourcePlane {
  PlaneThroughPoints<FT> through;
  Plane3<FT> equation;
  int axis;
  Sign orientation;
};

// A convex piece of a source polygon. P is the kernel's vertex type and Labels its
// per-edge labels (PointOf3<K>, EdgeLabelsOf<K>: Point3<FT> and no labels for the kernels
// whose points are coordinates; see FragmentOf). edges[i], when the kernel keeps labels,
// says what edge (polygon[i], polygon[i + 1]) lies on besides the source's plane: an edge
// of the source polygon, or the plane of an earlier split.
template <class FT, class P = Point3<FT>, class Labels = NoEdgeLabels>
struct Fragment {
  std::size_t source;
  std::vector<P> polygon;
  Labels edges{};
};

template <class K>
using FragmentOf = Fragment<typename K::FT, PointOf3<K>, EdgeLabelsOf<K>>;

// The whole source polygon `poly` (index `index`) as a fragment of kernel K: its input
// vertices, and (implicit kernels) its input edges as labels.
template <Kernel K>
FragmentOf<K> source_fragment(const K& k, std::size_t index, const Polygon3<typename K::FT>& poly) {
  if constexpr (ImplicitPoints<K>) {
    FragmentOf<K> f{index, {}, {}};
    f.polygon.reserve(poly.size());
    f.edges.reserve(poly.size());
    for (std::size_t i = 0; i < poly.size(); ++i) {
      f.polygon.push_back(k.input_point(poly[i]));
      f.edges.push_back(k.input_edge(poly[i], poly[(i + 1) % poly.size()]));
    }
    return f;
  } else {
    return {index, poly};
  }
}

// The plane of polygon `poly` (index `index`, for messages). Checks what the scene formats
// promise with the one validator (geom/convex_polygon.hpp): at least three vertices, not all
// collinear, planar, convex (non-strictly); Error(wrong_arity | degenerate | bad_argument)
// naming the polygon otherwise.
template <Kernel K>
SourcePlane<typename K::FT> source_plane(const K& k, const Polygon3<typename K::FT>& poly, std::size_t index) {
  using FT = typename K::FT;
  const PolygonFrame f = check_convex_planar(k, poly, "polygon " + std::to_string(index));
  const PlaneThroughPoints<FT> through{poly[0], poly[f.i1], poly[f.j]};
  const Vector3<FT> n = cross(poly[f.i1] - poly[0], poly[f.j] - poly[0]);
  return SourcePlane<FT>{through, Plane3<FT>{n, FT(-dot(n, Vector3<FT>{poly[0].x, poly[0].y, poly[0].z}))}, f.axis, f.orientation};
}

// Every polygon's plane, in scene order.
template <Kernel K>
std::vector<SourcePlane<typename K::FT>> source_planes(const K& k, const Scene<typename K::FT>& scene) {
  std::vector<SourcePlane<typename K::FT>> out;
  out.reserve(scene.polygons.size());
  for (std::size_t i = 0; i < scene.polygons.size(); ++i) out.push_back(source_plane(k, scene.polygons[i], i));
  return out;
}

// Where a polygon lies with respect to a plane.
enum class PlaneSide { front, back, coplanar, straddling };

// Classifies `poly` against plane `h` (exact predicates on the stored vertices); the
// vertex signs go to `signs` for split().
template <Kernel K, class P>
PlaneSide classify(const K& k, const PlaneThroughPoints<typename K::FT>& h, const std::vector<P>& poly,
                   std::vector<Sign>& signs) {
  signs.resize(poly.size());
  bool pos = false, neg = false;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    signs[i] = k.side_of_plane(h, poly[i]);
    pos = pos || signs[i] == Sign::positive;
    neg = neg || signs[i] == Sign::negative;
  }
  if (pos && neg) return PlaneSide::straddling;
  if (pos) return PlaneSide::front;
  if (neg) return PlaneSide::back;
  return PlaneSide::coplanar;
}

namespace detail {

// The canonical cut of edge (a, b) by plane h from its coordinates (geom/cut.hpp), for the
// kernels whose points are coordinates. When the rounded plane values cannot tell where
// the edge crosses (an inexact kernel only), the cut is the canonical endpoint: still the
// same bits from both sides.
template <Kernel K>
Point3<typename K::FT> coordinate_cut(const K& k, const Plane3<typename K::FT>& h, const Point3<typename K::FT>& a,
                                      const Point3<typename K::FT>& b) {
  using FT = typename K::FT;
  const FT fa = plane_value(h, a), fb = plane_value(h, b);
  return k.compare(fa, fb) == Sign::zero ? (compare_lexicographic(k, a, b) != Sign::positive ? a : b)
                                         : canonical_cut(k, a, b, fa, fb).apply(a, b);
}

}  // namespace detail

// Splits a straddling polygon with vertex signs `signs` against plane `h` into its front
// and back parts. Vertices on the plane go to both; each crossing edge gets its canonical
// cut (the same bits from both sides and from every polygon sharing the edge).
template <Kernel K>
void split_polygon(const K& k, const Plane3<typename K::FT>& h, const Polygon3<typename K::FT>& poly,
                   const std::vector<Sign>& signs, Polygon3<typename K::FT>& front, Polygon3<typename K::FT>& back) {
  front.clear(), back.clear();
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    const Sign si = signs[i], sj = signs[j];
    if (si != Sign::negative) front.push_back(poly[i]);
    if (si != Sign::positive) back.push_back(poly[i]);
    if ((si == Sign::positive && sj == Sign::negative) || (si == Sign::negative && sj == Sign::positive)) {
      const Point3<typename K::FT> x = detail::coordinate_cut(k, h, poly[i], poly[j]);
      front.push_back(x);
      back.push_back(x);
    }
  }
}

// Splits a straddling fragment `f` of source plane `own`, with vertex signs `signs`
// against the splitter's plane `h`, into its front and back fragments: split_polygon for
// any kernel. Kernels whose points are coordinates cut exactly as split_polygon does (the
// same bits). A kernel with implicit points builds each cut with k.cut_edge from what the
// edge lies on (its label: an input edge gives the line through two input points, an
// earlier split the plane pair own ∩ that plane) and the splitter's input points, so
// every cut is a line-plane or three-plane intersection of input points, never a point of
// a constructed point; and each new edge is labelled with the plane it lies on and the
// side of it its fragment keeps.
template <Kernel K>
void split_fragment(const K& k, const SourcePlane<typename K::FT>& h, const SourcePlane<typename K::FT>& own,
                    const FragmentOf<K>& f, const std::vector<Sign>& signs, FragmentOf<K>& front, FragmentOf<K>& back) {
  if constexpr (!ImplicitPoints<K>) {
    (void)own;
    front.source = back.source = f.source;
    split_polygon(k, h.equation, f.polygon, signs, front.polygon, back.polygon);
  } else {
    front = {f.source, {}, {}}, back = {f.source, {}, {}};
    const auto front_on_h = k.plane_edge(h.through, Sign::positive), back_on_h = k.plane_edge(h.through, Sign::negative);
    const auto& poly = f.polygon;
    const std::size_t n = poly.size();
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = (i + 1) % n;
      const Sign si = signs[i], sj = signs[j];
      // The label of the edge leaving each pushed vertex: the source edge i, unless the
      // next vertex of that side is across the plane (then the new edge lies in h).
      if (si != Sign::negative) front.polygon.push_back(poly[i]), front.edges.push_back(si == Sign::zero && sj == Sign::negative ? front_on_h : f.edges[i]);
      if (si != Sign::positive) back.polygon.push_back(poly[i]), back.edges.push_back(si == Sign::zero && sj == Sign::positive ? back_on_h : f.edges[i]);
      if ((si == Sign::positive && sj == Sign::negative) || (si == Sign::negative && sj == Sign::positive)) {
        const auto x = k.cut_edge(f.edges[i], own.through, h.through);
        front.polygon.push_back(x), front.edges.push_back(si == Sign::positive ? front_on_h : f.edges[i]);
        back.polygon.push_back(x), back.edges.push_back(si == Sign::negative ? back_on_h : f.edges[i]);
      }
    }
  }
}

}  // namespace sightline
