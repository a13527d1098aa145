// Polygon helpers shared by the clippers: twice the signed area (a construction), the
// orientation and strict convexity of a boundary (decided by orient2d and coordinate
// comparisons, in linear time), and the
// cleanup that removes duplicate vertices and degenerate (collinear, 180°) vertices.
#pragma once

#include <cstddef>
#include <string>
#include <type_traits>
#include <vector>

#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/point.hpp>
#include <sightline/predicates/error.hpp>
#include <sightline/predicates/sign.hpp>

namespace sightline {

// Twice the signed area of a polygon (shoelace), positive when counter-clockwise. A
// construction: exact in exact kernels, rounded in the others.
template <Kernel K, class FT = typename K::FT>
FT twice_signed_area(const K& k, const std::vector<Point2<FT>>& p) {
  if (p.empty()) throw Error(ErrorCode::degenerate, "twice_signed_area: empty polygon");
  FT s = k.zero();
  for (std::size_t i = 0, n = p.size(); i < n; ++i) {
    const auto& a = p[i];
    const auto& b = p[(i + 1) % n];
    s = FT(s + FT(a.x * b.y - b.x * a.y));
  }
  return s;
}

// How often the x-direction of a closed polygon's edges changes sign around it (vertical
// and zero-length edges skipped): twice per turn around its inside, so 2 for a convex
// polygon and 4 for a pentagram, whose turns all have one sign. O(n) coordinate comparisons.
template <Kernel K>
std::size_t x_direction_changes(const K& k, const std::vector<Point2<typename K::FT>>& b) {
  const std::size_t n = b.size();
  std::size_t changes = 0;
  Sign last = Sign::zero, first = Sign::zero;
  for (std::size_t i = 0; i < n; ++i) {
    const Sign dx = k.compare(b[(i + 1) % n].x, b[i].x);
    if (dx == Sign::zero) continue;
    if (first == Sign::zero) first = dx;
    if (last != Sign::zero && dx != last) ++changes;
    last = dx;
  }
  if (last != first) ++changes;  // the wrap from the last edge to the first
  return changes;
}

// The orientation of a strictly convex polygon (positive: counter-clockwise), in O(n)
// exact decisions: every turn (orient2d of consecutive vertices) is strict and of one sign,
// and the polygon turns around once (the x-direction of its edges changes sign exactly
// twice around it: a polygon winding w times changes it 2w times, so a pentagram is
// rejected). Together these reject repeated vertices, collinear vertices, reflex vertices
// and polygons that wind more than once: Error(degenerate) for fewer than 3 vertices or a
// zero turn (repeated or collinear vertices), Error(bad_argument) for a non-convex one.
template <Kernel K>
Sign convex_orientation(const K& k, const std::vector<Point2<typename K::FT>>& b) {
  const std::size_t n = b.size();
  if (n < 3) throw Error(ErrorCode::degenerate, "boundary: a convex polygon needs at least 3 vertices, got " + std::to_string(n));
  std::size_t positive = 0, first_negative = n, first_positive = n;
  for (std::size_t i = 0; i < n; ++i) {
    const Sign s = k.orient2d(b[(i + n - 1) % n], b[i], b[(i + 1) % n]);
    if (s == Sign::zero)
      throw Error(ErrorCode::degenerate, "boundary: vertex " + std::to_string(i) + " is on the line of its neighbours (repeated or collinear vertices)");
    if (s == Sign::positive) {
      ++positive;
      if (first_positive == n) first_positive = i;
    } else if (first_negative == n) {
      first_negative = i;
    }
  }
  if (positive != 0 && positive != n) {
    const std::size_t odd = 2 * positive < n ? first_positive : first_negative;  // a vertex of the minority turn
    throw Error(ErrorCode::bad_argument, "boundary: not convex (vertex " + std::to_string(odd) + " turns against the others)");
  }
  const std::size_t changes = x_direction_changes(k, b);
  if (changes != 2)
    throw Error(ErrorCode::bad_argument, "boundary: not convex (it winds " + std::to_string(changes / 2) + " times around its inside)");
  return positive == n ? Sign::positive : Sign::negative;
}

namespace detail {
// Whether V carries a (non-empty) label of its outgoing edge (ClipVertex::edge).
template <class V>
constexpr bool has_edge_label() {
  if constexpr (requires(V v) { v.edge; }) return !std::is_empty_v<decltype(V::edge)>;
  else return false;
}
}  // namespace detail

// Removes, until none is left, vertices equal to their successor and vertices collinear
// with their two neighbours (a straight 180° pass-through or a 180° spike): neither changes
// the area. Decided by exact comparisons of the stored coordinates and by orient2d on the
// stored points. Fewer than 3 remaining vertices means the polygon had no area: returns
// empty. V has a member `point` (a Point2, or a kernel's implicit 2D point, compared by
// its k.same_point) and is otherwise carried along. A vertex whose `edge` labels the line
// its outgoing edge lies on (clip2d under implicit points) keeps that true: removing a
// vertex equal to its predecessor hands its label to the predecessor (the merged edge is
// the removed vertex's outgoing one); otherwise the predecessor's line already holds it.
template <Kernel K, class V>
std::vector<V> remove_degenerate_vertices(const K& k, std::vector<V> poly) {
  auto same = [&](const V& a, const V& b) {
    if constexpr (requires { k.same_point(a.point, b.point); }) return k.same_point(a.point, b.point);
    else return k.compare(a.point.x, b.point.x) == Sign::zero && k.compare(a.point.y, b.point.y) == Sign::zero;
  };
  constexpr bool labelled = detail::has_edge_label<V>();
  bool changed = true;
  while (changed && poly.size() >= 3) {
    changed = false;
    for (std::size_t i = 0; i < poly.size() && poly.size() >= 3; ++i) {
      const std::size_t n = poly.size();
      const V& prev = poly[(i + n - 1) % n];
      const V& cur = poly[i];
      const V& next = poly[(i + 1) % n];
      if (same(cur, next) || k.orient2d(prev.point, cur.point, next.point) == Sign::zero) {
        if constexpr (labelled)
          if (same(prev, cur)) poly[(i + n - 1) % n].edge = cur.edge;
        poly.erase(poly.begin() + static_cast<std::ptrdiff_t>(i));
        changed = true;
        --i;  // re-examine place i (wraps to SIZE_MAX and back to 0 at i = 0: unsigned)
      }
    }
  }
  if (poly.size() < 3) poly.clear();
  return poly;
}

}  // namespace sightline
