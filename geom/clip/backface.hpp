// Backface classification of a planar polygon against an eye point: `front` when the eye
// sees the vertices counter-clockwise, `back` when clockwise, `contour` when the eye lies
// on the polygon's plane.
//
// The classic test is the sign of N·(e − v_i), N the polygon's normal and v_i any vertex;
// the claim that the answer does not depend on i is exactly true. Here, with v_i the
// chosen vertex, N·(e − v_i) = Σ_j det[v_j − v_i, v_{j+1} − v_i, e − v_i] (Newell's
// normal taken about v_i), a sum of orient3d(v_i, v_j, v_{j+1}, e). When those terms
// never have opposite signs (always, for a convex polygon) the sign of the sum is the sign
// of any non-zero term: decided by orient3d alone, so exactly under filtered. Otherwise
// (a non-convex polygon seen from some eyes) the sum is constructed, in the kernel's
// DecisionOf<K> (geom/kernel/concept.hpp): exact in exact kernels and in `implicit`
// (rationals from its double inputs), rounded in the others.
//
// In float and double the answer does depend on i, since each i evaluates different
// rounded determinants (backface-vertex-dependent, measured by the backface op).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <sightline/geom/convex_polygon.hpp>
#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/point.hpp>
#include <sightline/predicates/error.hpp>
#include <sightline/predicates/sign.hpp>

namespace sightline {

enum class Facing { front, back, contour };

inline const char* to_string(Facing f) {
  return f == Facing::front ? "front" : (f == Facing::back ? "back" : "contour");
}

// Checks that a polygon has at least 3 vertices, not all collinear, all on one plane, with
// the scenes' validator (geom/convex_polygon.hpp; convexity is not needed here):
// Error(wrong_arity / degenerate / bad_argument) otherwise. Decided by the kernel's
// predicates (call it with an exact or filtered kernel to validate input exactly).
template <Kernel K>
void check_planar_polygon(const K& k, const std::vector<Point3<typename K::FT>>& p) {
  check_planar(k, p, "polygon");
}

// The facing of a planar polygon (see check_planar_polygon; not re-checked here) seen
// from `eye`, tested against the plane through vertex `vertex`.
template <Kernel K>
Facing backface(const K& k, const std::vector<Point3<typename K::FT>>& p, const Point3<typename K::FT>& eye, std::size_t vertex = 0) {
  const std::size_t n = p.size();
  if (vertex >= n) throw Error(ErrorCode::bad_argument, "vertex: index " + std::to_string(vertex) + " is not a vertex of the polygon");
  const auto& o = p[vertex];
  bool pos = false, neg = false;
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t next = (j + 1) % n;
    if (j == vertex || next == vertex) continue;  // a zero term
    const Sign s = k.orient3d(o, p[j], p[next], eye);
    pos = pos || s == Sign::positive;
    neg = neg || s == Sign::negative;
  }
  Sign s = pos ? Sign::positive : (neg ? Sign::negative : Sign::zero);
  if (pos && neg) {  // mixed fan: the sign of the constructed sum decides
    const auto& od = decision_value(k, o);
    auto at = [&](std::size_t i) -> decltype(auto) { return decision_value(k, p[i]); };
    Vector3<DecisionOf<K>> normal = cross(at((vertex + 1) % n) - od, at((vertex + 2) % n) - od);
    for (std::size_t j = (vertex + 2) % n; (j + 1) % n != vertex; j = (j + 1) % n) normal = normal + cross(at(j) - od, at((j + 1) % n) - od);
    s = k.sign(dot(normal, decision_value(k, eye) - od));
  }
  return s == Sign::positive ? Facing::front : (s == Sign::negative ? Facing::back : Facing::contour);
}

}  // namespace sightline
