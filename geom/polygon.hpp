// Polygon helpers shared by the clippers: twice the signed area (a construction), the
// orientation and strict convexity of a boundary (decided by orient2d only), and the
// cleanup that removes duplicate vertices and degenerate (collinear, 180°) vertices.
#pragma once

#include <cstddef>
#include <string>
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

// The orientation of a strictly convex polygon (positive: counter-clockwise). Every vertex
// must lie strictly on the same side of every edge it is not on, which rejects repeated
// vertices, collinear vertices, reflex vertices and polygons that wind more than once
// (pentagrams): Error(degenerate) for fewer than 3 vertices or a zero-area boundary,
// Error(bad_argument) for a non-convex one. O(n²) orient2d calls.
template <Kernel K>
Sign convex_orientation(const K& k, const std::vector<Point2<typename K::FT>>& b) {
  const std::size_t n = b.size();
  if (n < 3) throw Error(ErrorCode::degenerate, "boundary: a convex polygon needs at least 3 vertices, got " + std::to_string(n));
  Sign orientation = Sign::zero;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i || j == (i + 1) % n) continue;
      const Sign s = k.orient2d(b[i], b[(i + 1) % n], b[j]);
      if (s == Sign::zero)
        throw Error(ErrorCode::degenerate, "boundary: vertex " + std::to_string(j) + " lies on the line of edge " + std::to_string(i) +
                                               " (repeated or collinear vertices)");
      if (orientation == Sign::zero) orientation = s;
      else if (s != orientation)
        throw Error(ErrorCode::bad_argument, "boundary: not convex (vertex " + std::to_string(j) + " is on the outer side of edge " +
                                                 std::to_string(i) + ")");
    }
  }
  return orientation;
}

// Removes, until none is left, vertices equal to their successor and vertices collinear
// with their two neighbours (a straight 180° pass-through or a 180° spike): neither changes
// the area. Decided by exact comparisons of the stored coordinates and by orient2d on the
// stored points. Fewer than 3 remaining vertices means the polygon had no area: returns
// empty. V has a member `point` (a Point2) and is otherwise carried along.
template <Kernel K, class V>
std::vector<V> remove_degenerate_vertices(const K& k, std::vector<V> poly) {
  auto same = [&](const V& a, const V& b) {
    return k.compare(a.point.x, b.point.x) == Sign::zero && k.compare(a.point.y, b.point.y) == Sign::zero;
  };
  bool changed = true;
  while (changed && poly.size() >= 3) {
    changed = false;
    for (std::size_t i = 0; i < poly.size() && poly.size() >= 3; ++i) {
      const std::size_t n = poly.size();
      const V& prev = poly[(i + n - 1) % n];
      const V& cur = poly[i];
      const V& next = poly[(i + 1) % n];
      if (same(cur, next) || k.orient2d(prev.point, cur.point, next.point) == Sign::zero) {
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
