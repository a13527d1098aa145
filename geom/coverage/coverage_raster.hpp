// Whole-picture exact coverage (CG:PP 36.9; issue 18): given non-overlapping regions (the
// exactly visible regions of a picture, each a set of rings with one colour) and a picture
// size, the exact area of each region inside every pixel it touches, and the picture
// composited by area: pixel = Σ_regions colour × area + (1 − Σ area) × background. No
// OVER: coverages of regions that share an edge add up, so a pixel that the union of
// same-coloured regions covers entirely gets exactly that colour (under the exact kernels:
// the areas are exact rationals that sum to exactly 1) and a flat-coloured mesh shows no
// seam at any shared edge. OVER would give 1 − Π(1 − a_i) < 1 there (composite.hpp).
//
// Pixel (x, y) is the square [x, x + 1] × [y, y + 1], as in pixel_coverage.hpp; picture rows
// are y = 0 .. height − 1 in the regions' own y direction. Each region is clipped row by
// row and then pixel by pixel (Sutherland–Hodgman against the lines y = r, y = r + 1, then
// x = c, x = c + 1; the argument in pixel_coverage.hpp that this gives the winding-number
// integral over the pixel holds for each clip against a half-plane), so only the pixels of
// the region's bounding box are visited, and a row costs one clip of each ring plus one
// clip of its strip per pixel. A region's rings are summed with their signs before the
// absolute value: outer boundaries of one orientation and holes of the other (what
// render --visible-only produces) give area = the even-odd area.
//
// Precision. Exact under `exact` and `cgal-epeck`: every cut and area is an exact rational
// construction. In the rounded kernels every cut is the canonical cut (geom/cut.hpp) of an
// input edge by a pixel line, computed from the input edge's two end points in the
// picture's own coordinates, so regions that share an edge get bitwise identical cut
// points there (translating each region into its own frame first, as pixel_coverage does,
// would break that: neighbours have different frames). Each cut then errs by a few units
// of roundoff times the picture's coordinate size (≈ 2^-53 · 2^14 pixel in double for the
// largest pictures), and the clipped piece is translated into the pixel's frame before its
// shoelace area (x − c is exact in binary floating point for x in [c, c + 1], c a small
// integer: Sterbenz), so the area's rounding is that of numbers in [0, 1]. Pixel bounds
// are found by exact comparisons (k.compare) with the integers 0 .. max(width, height).
#pragma once

#include <algorithm>
#include <array>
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

template <class FT>
using CoverageRing = std::vector<Point2<FT>>;

// One region: rings (at least 3 vertices each), outer boundaries of one orientation and
// holes of the other; regions must not overlap one another.
template <class FT, std::size_t Channels>
struct CoverageRegion {
  std::vector<CoverageRing<FT>> rings;
  std::array<FT, Channels> colour;
};

struct CoverageRasterOptions {
  // The most region-pixel visits (pixels of the regions' row-clipped boxes) before
  // Error(limit_exceeded); 0: no bound.
  std::size_t max_pixel_visits = 0;
};

template <class FT, std::size_t Channels>
struct CoveragePicture {
  int width = 0, height = 0;
  std::vector<std::array<FT, Channels>> colour;  // row-major, pixel (x, y) at y · width + x
  std::vector<FT> covered;                       // Σ of the regions' areas in each pixel, in [0, 1] when they do not overlap
  std::size_t pixel_visits = 0;                  // region-pixel pairs clipped (the work done)
  std::size_t fragments = 0;                     // region-pixel pairs with a non-zero area
};

// The integers 0 .. n as numbers of kernel K (exact in every kernel for n < 2^24).
template <Kernel K>
std::vector<typename K::FT> coverage_integers(const K& k, int n) {
  std::vector<typename K::FT> v{k.zero()};
  for (int i = 1; i <= n; ++i) v.push_back(FieldOf<K>(v.back() + k.one()));
  return v;
}

namespace detail {

// The index range [lo, hi) of the unit intervals [i, i + 1] ⊂ [0, n] that meet [low, high]:
// lo = ⌊low⌋ and hi = ⌈high⌉, clamped to [0, n]; integers[i] = i.
template <Kernel K>
std::array<int, 2> coverage_span(const K& k, const std::vector<typename K::FT>& integers, int n, const typename K::FT& low,
                                 const typename K::FT& high) {
  // The first integer > low, minus one, is ⌊low⌋; the first integer ≥ high is ⌈high⌉.
  const auto first = integers.begin(), last = integers.begin() + n + 1;
  const auto above = std::partition_point(first, last, [&](const auto& i) { return k.compare(i, low) != Sign::positive; });
  const auto ceiling = std::partition_point(first, last, [&](const auto& i) { return k.compare(i, high) == Sign::negative; });
  const int lo = std::max(0, static_cast<int>(above - first) - 1);
  const int hi = std::min(n, static_cast<int>(ceiling - first));
  return {lo, hi};
}

// The pixel columns [c0, c1) and rows [r0, r1) of the picture that the rings' bounding box
// meets (empty when it misses the picture); checks that every ring has 3 vertices.
template <Kernel K>
std::array<int, 4> region_box(const K& k, const std::vector<std::vector<Point2<typename K::FT>>>& rings, int width, int height,
                              const std::vector<typename K::FT>& integers) {
  using P = Point2<typename K::FT>;
  if (width < 1 || height < 1) throw Error(ErrorCode::bad_argument, "coverage raster: the picture needs at least one pixel");
  if (static_cast<int>(integers.size()) <= std::max(width, height))
    throw Error(ErrorCode::bad_argument, "coverage raster: the integer table must reach max(width, height)");
  bool any = false;
  P lo{k.zero(), k.zero()}, hi{k.zero(), k.zero()};
  for (const auto& ring : rings) {
    if (ring.size() < 3)
      throw Error(ErrorCode::wrong_arity, "coverage raster: a ring needs at least 3 vertices, got " + std::to_string(ring.size()));
    for (const P& p : ring) {
      if (!any) lo = hi = p, any = true;
      if (k.compare(p.x, lo.x) == Sign::negative) lo.x = p.x;
      if (k.compare(p.y, lo.y) == Sign::negative) lo.y = p.y;
      if (k.compare(p.x, hi.x) == Sign::positive) hi.x = p.x;
      if (k.compare(p.y, hi.y) == Sign::positive) hi.y = p.y;
    }
  }
  if (!any) return {0, 0, 0, 0};
  const auto [c0, c1] = coverage_span(k, integers, width, lo.x, hi.x);
  const auto [r0, r1] = coverage_span(k, integers, height, lo.y, hi.y);
  return {c0, c1, r0, r1};
}

// One Sutherland–Hodgman pass keeping coordinate `axis` >= bound (high = false) or <= bound
// (high = true), the cut coordinate set exactly to the bound.
template <Kernel K>
ClipPolygon<Point2<typename K::FT>, typename K::FT> clip_axis(const K& k, const ClipPolygon<Point2<typename K::FT>, typename K::FT>& poly,
                                                               int axis, const typename K::FT& bound, bool high) {
  using FT = typename K::FT;
  using P = Point2<FT>;
  auto coord = [axis](const P& p) -> const FT& { return axis == 0 ? p.x : p.y; };
  auto side = [&](const P& p) { return high ? k.compare(bound, coord(p)) : k.compare(coord(p), bound); };
  auto value = [&](const P& p) { return high ? FT(bound - coord(p)) : FT(coord(p) - bound); };
  auto snap = [&](ClipVertex<P, FT>& v) { (axis == 0 ? v.point.x : v.point.y) = bound; };
  return clip_pass(k, poly, side, value, snap, InsidePolicy::closed);
}

}  // namespace detail

// Calls visit(x, y, area) for every pixel of the picture in which the region (its rings)
// has a non-zero area, row by row; `integers` is coverage_integers(k, max(width, height)).
// Returns the number of pixels clipped.
template <Kernel K, class Visit>
std::size_t for_each_region_pixel(const K& k, const std::vector<CoverageRing<typename K::FT>>& rings, int width, int height,
                                  const std::vector<typename K::FT>& integers, Visit&& visit) {
  using FT = typename K::FT;
  using P = Point2<FT>;
  const auto [c0, c1, r0, r1] = detail::region_box(k, rings, width, height, integers);
  if (c0 >= c1 || r0 >= r1) return 0;
  std::vector<ClipPolygon<P, FT>> input;
  for (const auto& ring : rings) input.push_back(make_clip_polygon(k, ring));
  std::vector<FT> row(static_cast<std::size_t>(c1 - c0), k.zero());
  std::vector<char> touched(row.size(), 0);
  std::vector<P> local;
  const FT half = FT(k.one() / FT(k.one() + k.one()));
  std::size_t visits = 0;
  for (int r = r0; r < r1; ++r) {
    std::fill(touched.begin(), touched.end(), 0);
    for (const auto& ring : input) {
      // Each row is cut from the input ring, so every cut is of an input edge (the same in
      // the neighbour that shares it), never of an earlier cut.
      auto strip = detail::clip_axis(k, ring, 1, integers[r], false);
      if (!strip.empty()) strip = detail::clip_axis(k, strip, 1, integers[r + 1], true);
      if (strip.size() < 3) continue;
      FT sx_lo = strip[0].point.x, sx_hi = strip[0].point.x;
      for (const auto& v : strip) {
        if (k.compare(v.point.x, sx_lo) == Sign::negative) sx_lo = v.point.x;
        if (k.compare(v.point.x, sx_hi) == Sign::positive) sx_hi = v.point.x;
      }
      const auto [s0, s1] = detail::coverage_span(k, integers, width, sx_lo, sx_hi);
      for (int c = std::max(s0, c0); c < std::min(s1, c1); ++c) {
        ++visits;
        auto piece = detail::clip_axis(k, strip, 0, integers[c], false);
        if (!piece.empty()) piece = detail::clip_axis(k, piece, 0, integers[c + 1], true);
        if (piece.size() < 3) continue;
        local.clear();
        for (const auto& v : piece) local.push_back({FT(v.point.x - integers[c]), FT(v.point.y - integers[r])});
        const std::size_t i = static_cast<std::size_t>(c - c0);
        row[i] = touched[i] ? FT(row[i] + FT(twice_signed_area(k, local) * half)) : FT(twice_signed_area(k, local) * half);
        touched[i] = 1;
      }
    }
    for (std::size_t i = 0; i < row.size(); ++i)
      if (touched[i] && k.sign(row[i]) != Sign::zero) visit(c0 + static_cast<int>(i), r, k.abs(row[i]));
  }
  return visits;
}

// The picture composited by exact per-region area over `background`.
template <Kernel K, std::size_t Channels>
CoveragePicture<typename K::FT, Channels> rasterize_coverage(const K& k, const std::vector<CoverageRegion<typename K::FT, Channels>>& regions,
                                                             int width, int height, const std::array<typename K::FT, Channels>& background,
                                                             CoverageRasterOptions options = {}) {
  using FT = typename K::FT;
  if (width < 1 || height < 1 || width > (1 << 24) / 2 || height > (1 << 24) / 2)
    throw Error(ErrorCode::bad_argument, "coverage raster: width and height must be between 1 and 2^23 pixels, got " + std::to_string(width) + "x" +
                                             std::to_string(height));
  CoveragePicture<FT, Channels> pic;
  pic.width = width, pic.height = height;
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  std::array<FT, Channels> zero = background;  // FT need not be default-constructible (mpfr:N)
  zero.fill(k.zero());
  pic.colour.assign(n, zero);
  pic.covered.assign(n, k.zero());
  const std::vector<FT> integers = coverage_integers(k, std::max(width, height));
  for (const auto& region : regions) {
    pic.pixel_visits += for_each_region_pixel(k, region.rings, width, height, integers, [&](int x, int y, const FT& area) {
      const std::size_t p = static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x);
      for (std::size_t c = 0; c < Channels; ++c) pic.colour[p][c] = FT(pic.colour[p][c] + FT(region.colour[c] * area));
      pic.covered[p] = FT(pic.covered[p] + area);
      ++pic.fragments;
    });
    if (options.max_pixel_visits != 0 && pic.pixel_visits > options.max_pixel_visits)
      throw Error(ErrorCode::limit_exceeded, "coverage raster: more than " + std::to_string(options.max_pixel_visits) + " pixel visits");
  }
  for (std::size_t p = 0; p < n; ++p) {
    const FT rest = FT(k.one() - pic.covered[p]);
    if (k.sign(rest) == Sign::zero) continue;
    for (std::size_t c = 0; c < Channels; ++c) pic.colour[p][c] = FT(pic.colour[p][c] + FT(background[c] * rest));
  }
  return pic;
}

}  // namespace sightline
