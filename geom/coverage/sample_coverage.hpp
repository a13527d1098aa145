// Point-sampled pixel coverage (CG:PP 36.9.1): which of a pattern's sample points in the
// pixel [x, x + 1] × [y, y + 1] a polygon covers. This is the coverage mask of SSAA and
// MSAA (one bit per sample; SSAA shades every covered sample, MSAA shades once per pixel
// and writes that shade to the covered samples: their coverage is the same mask), of the
// A-buffer's 4 × 8 fragment masks and of CSAA's 16 coverage samples.
//
// A sample on an edge or a vertex is decided by a fill rule, so that in a mesh every sample
// is covered by exactly one of the polygons around it (no sample counted twice, none lost):
// the crossing test along the ray from the sample towards +x, counting an edge when its
// end points are on opposite sides of the sample's horizontal line in the half-open sense
// (a.y <= s.y < b.y or b.y <= s.y < a.y) and its crossing lies at or to the right of the
// sample. A sample on a shared non-horizontal edge so belongs to the polygon on its left
// (smaller x), one on a shared horizontal edge to the polygon above; a shared vertex to one
// polygon. This is the top-left rule of Direct3D and Vulkan, reflected (they measure y
// downwards). Decided by exact comparisons of y (k.compare) and orient2d on the sample.
//
// Precision. The sample points are constructions (x + i/d, y + j/d): exact in the exact
// kernels and for pixels and denominators the rounded kernels hold exactly (integer pixel
// corners below 2^(p − log2 d), p the kernel's precision); the decisions are the kernel's
// orient2d (exact in filtered, rounded in float and double). A rounded orient2d can give a
// sample on a shared edge to both polygons or to neither: the fill rule is only as good
// as the predicate (the coverage_conflation ops measure it).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <sightline/geom/coverage/sample_patterns.hpp>
#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/point.hpp>
#include <sightline/predicates/error.hpp>
#include <sightline/predicates/sign.hpp>

namespace sightline {

struct SampleCoverageOptions {
  std::size_t max_vertices = 0;  // Error(limit_exceeded) above; 0: no bound
};

struct SampleCoverage {
  std::vector<bool> mask;  // one bit per pattern sample, in the pattern's order
  std::size_t covered = 0;
  std::size_t samples() const { return mask.size(); }
};

namespace detail {
// The integer n as a number of kernel K (exact in every kernel for |n| < 2^24).
template <Kernel K>
typename K::FT small_integer(const K& k, long n) {
  using FT = typename K::FT;
  const bool negative = n < 0;
  unsigned long m = negative ? static_cast<unsigned long>(-n) : static_cast<unsigned long>(n);
  FT r = k.zero(), bit = k.one();
  while (m != 0) {
    if (m & 1u) r = FT(r + bit);
    bit = FT(bit + bit);
    m >>= 1;
  }
  return negative ? FT(-r) : r;
}
}  // namespace detail

// The sample points of `pattern` in the pixel with lower-left corner `corner`.
template <Kernel K>
std::vector<Point2<typename K::FT>> sample_points(const K& k, const Point2<typename K::FT>& corner, const SamplePattern& pattern) {
  using FT = typename K::FT;
  const FT d = detail::small_integer(k, pattern.denominator);
  std::vector<Point2<FT>> s;
  s.reserve(pattern.size());
  for (const auto& p : pattern.positions)
    s.push_back({FT(corner.x + FT(detail::small_integer(k, p[0]) / d)), FT(corner.y + FT(detail::small_integer(k, p[1]) / d))});
  return s;
}

// Whether the simple polygon covers sample s under the fill rule above.
template <Kernel K>
bool covers_sample(const K& k, const std::vector<Point2<typename K::FT>>& polygon, const Point2<typename K::FT>& s) {
  bool inside = false;
  for (std::size_t i = 0, n = polygon.size(); i < n; ++i) {
    const auto& a = polygon[i];
    const auto& b = polygon[(i + 1) % n];
    const bool a_below = k.compare(a.y, s.y) != Sign::positive, b_below = k.compare(b.y, s.y) != Sign::positive;
    if (a_below == b_below) continue;
    // Upward edge (a below): the crossing is at or right of s when s is left of or on a → b.
    const Sign o = k.orient2d(a, b, s);
    if (a_below ? o != Sign::negative : o != Sign::positive) inside = !inside;
  }
  return inside;
}

template <Kernel K>
SampleCoverage sample_coverage(const K& k, const std::vector<Point2<typename K::FT>>& polygon, const Point2<typename K::FT>& corner,
                               const SamplePattern& pattern, SampleCoverageOptions options = {}) {
  if (polygon.size() < 3)
    throw Error(ErrorCode::wrong_arity, "sample_coverage: a polygon needs at least 3 vertices, got " + std::to_string(polygon.size()));
  if (options.max_vertices != 0 && polygon.size() > options.max_vertices)
    throw Error(ErrorCode::limit_exceeded, "sample_coverage: " + std::to_string(polygon.size()) + " vertices, at most " +
                                               std::to_string(options.max_vertices));
  SampleCoverage r;
  r.mask.reserve(pattern.size());
  for (const auto& s : sample_points(k, corner, pattern)) {
    const bool c = covers_sample(k, polygon, s);
    r.mask.push_back(c);
    r.covered += c;
  }
  return r;
}

}  // namespace sightline
