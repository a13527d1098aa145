// Exact analytic pixel coverage (CG:PP 36.9): the area of the part of a polygon inside the
// pixel square [x, x + 1] × [y, y + 1], computed by clipping the polygon to the square with
// Sutherland–Hodgman (four axis-aligned passes) and taking the shoelace area of the result.
// Under the exact kernels every step is an exact rational construction, so the coverage is
// the exact area; in the rounded kernels it is what their arithmetic gives (the
// pixel_coverage op measures how far that is from exact).
//
// Why clipping a NON-convex polygon by the (convex) square with Sutherland–Hodgman gives the
// right area. One pass against a half-plane H keeps the polygon's path where it is inside
// H and replaces every excursion outside H, from its exit point a to its re-entry point b,
// by the segment a → b along H's line. The excursion followed by the segment back, b → a,
// is a closed path in the closed complement of H, a convex set: its winding number about
// any point strictly inside H is 0. So the pass leaves the winding number w(p) of every
// point p strictly inside H unchanged, and the output (which lies in closed H) winds 0
// times around points strictly outside H. After the four passes the output's winding
// number is w(p) inside the open square and 0 outside it, and the shoelace formula (which is
// the integral of the winding number) gives the integral of w over the square. For a
// simple polygon w is +1 inside (counter-clockwise) or −1 (clockwise) and 0 outside, so the
// absolute value is the covered area, whatever the polygon's shape: the zero-width bridges
// that Sutherland–Hodgman leaves along the square's edges when a non-convex polygon enters
// the pixel several times have no area. Nothing in the argument needs the subject to be
// convex; it needs the clip region to be convex (the complement of each half-plane).
//
// Self-intersecting polygons: the same argument makes the result |∫ w| over the pixel for
// any closed polygon, so a figure-eight's lobes cancel and a pentagram's centre counts
// twice. That is the winding-number integral, not a covered area: callers that promise an
// area (the pixel_coverage eval op) reject polygons that are not simple.
//
// Precision. Exact under `exact` and `cgal-epeck` (rational constructions). The polygon is
// first translated into the pixel's frame (q = p − (x, y), one rounded subtraction per
// coordinate in the rounded kernels), so the clip and the shoelace work on numbers of the
// size of the pixel rather than of the picture: rounding then costs about the unit
// roundoff times the length of the edges that cross the pixel, not times the squared
// distance from the origin. The cut coordinate on each pixel edge is set exactly (to 0 or
// 1), so every clipped vertex lies in the closed square in every kernel. Decisions are the
// kernel's exact sign and comparison of stored values (k.sign, k.compare).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <sightline/geom/clip/sutherland_hodgman.hpp>
#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/point.hpp>
#include <sightline/geom/polygon.hpp>
#include <sightline/predicates/error.hpp>
#include <sightline/predicates/sign.hpp>

namespace sightline {

struct PixelCoverageOptions {
  // The most polygon vertices accepted (Error(limit_exceeded) above); 0: no bound.
  std::size_t max_vertices = 0;
};

template <class FT>
struct PixelCoverage {
  FT coverage;         // the covered area, in [0, 1] (pixel areas), either orientation
  FT signed_coverage;  // the integral of the winding number over the pixel: + for counter-clockwise
  std::vector<Point2<FT>> clipped;  // the clipped polygon, in the pixel's frame ([0, 1]²), empty when nothing is inside
};

// The part of `polygon` (at least 3 vertices, either orientation, convex or not) inside the
// unit pixel square whose lower-left corner is `corner`.
template <Kernel K>
PixelCoverage<typename K::FT> pixel_coverage(const K& k, const std::vector<Point2<typename K::FT>>& polygon,
                                             const Point2<typename K::FT>& corner, PixelCoverageOptions options = {}) {
  using FT = typename K::FT;
  using P = Point2<FT>;
  if (polygon.size() < 3)
    throw Error(ErrorCode::wrong_arity, "pixel_coverage: a polygon needs at least 3 vertices, got " + std::to_string(polygon.size()));
  if (options.max_vertices != 0 && polygon.size() > options.max_vertices)
    throw Error(ErrorCode::limit_exceeded, "pixel_coverage: " + std::to_string(polygon.size()) + " vertices, at most " +
                                               std::to_string(options.max_vertices));
  const FT zero = k.zero(), one = k.one();
  std::vector<P> local;
  local.reserve(polygon.size());
  for (const P& p : polygon) local.push_back({FT(p.x - corner.x), FT(p.y - corner.y)});
  auto poly = make_clip_polygon(k, local);
  // The four half-planes of the square: coordinate `axis` >= 0 (low) or <= 1 (high).
  for (int axis = 0; axis < 2 && !poly.empty(); ++axis)
    for (bool high : {false, true}) {
      auto coord = [axis](const P& p) -> const FT& { return axis == 0 ? p.x : p.y; };
      auto side = [&](const P& p) { return high ? k.compare(one, coord(p)) : k.sign(coord(p)); };
      auto value = [&](const P& p) { return high ? FT(one - coord(p)) : coord(p); };
      auto snap = [&](ClipVertex<P, FT>& v) { (axis == 0 ? v.point.x : v.point.y) = high ? one : zero; };
      poly = clip_pass(k, poly, side, value, snap, InsidePolicy::closed);
      if (poly.empty()) break;
    }
  PixelCoverage<FT> r{zero, zero, {}};
  if (poly.size() < 3) return r;
  for (const auto& v : poly) r.clipped.push_back(v.point);
  const FT half = FT(one / FT(one + one));
  r.signed_coverage = FT(twice_signed_area(k, r.clipped) * half);
  r.coverage = k.abs(r.signed_coverage);
  return r;
}

}  // namespace sightline
