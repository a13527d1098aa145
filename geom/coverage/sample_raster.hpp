// Whole-picture point sampling (CG:PP 36.9.1): for one region (rings, read with the
// even-odd rule) and a sample pattern, the coverage mask of every pixel the region
// touches — which of the pattern's samples in pixel (x, y) it covers, under the fill rule
// of sample_coverage.hpp (a sample on an edge or vertex shared by regions is covered by
// exactly one of them). This is what SSAA, MSAA, the A-buffer and CSAA rasterize before
// they resolve (render --aa), computed for a whole picture instead of one pixel at a time.
//
// Scanline form of covers_sample: the samples of one pattern row (one y offset) in one
// pixel row of the region's box lie on a horizontal line, in increasing x. For an edge that
// crosses the line in the half-open sense, the samples whose rightward ray crosses it
// (left of or on the edge) are a prefix of that sorted list, because orient2d(a, b, s) is
// affine in s.x along the line; the prefix is found by binary search with orient2d, and
// the parity of the crossings is accumulated in a difference array. So a row costs
// O(edges · lines · log samples) decisions instead of O(edges · samples), and every
// decision is the same orient2d on the same sample as covers_sample makes.
//
// Precision. As sample_coverage.hpp: the samples are constructions x + i/d, y + j/d (exact
// in the exact kernels, and in the rounded ones for the patterns' power-of-two d and
// pixels below 2^(p − log2 d)); the decisions are the kernel's orient2d and exact
// comparisons. With a rounded orient2d (float, double) the signs along a line need not be
// monotone; the binary search then takes one of the sign changes, so a sample within
// rounding distance of an edge may be decided otherwise than covers_sample decides it
// (the fill rule is only as good as the predicate, as there).
#pragma once

#include <algorithm>
#include <array>
#include <bitset>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <sightline/geom/coverage/coverage_raster.hpp>
#include <sightline/geom/coverage/sample_coverage.hpp>
#include <sightline/geom/coverage/sample_patterns.hpp>
#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/point.hpp>
#include <sightline/predicates/error.hpp>
#include <sightline/predicates/sign.hpp>

namespace sightline {

// One bit per pattern sample, in the pattern's order (patterns have at most 16 × 16 samples).
using SampleMaskBits = std::bitset<256>;

// Calls visit(x, y, mask) for every pixel of the picture in which the region covers at
// least one sample, row by row; `integers` is coverage_integers(k, max(width, height)).
// Returns the number of pixels whose samples were decided.
template <Kernel K, class Visit>
std::size_t for_each_region_sample_mask(const K& k, const std::vector<CoverageRing<typename K::FT>>& rings, int width, int height,
                                        const SamplePattern& pattern, const std::vector<typename K::FT>& integers, Visit&& visit) {
  using FT = typename K::FT;
  using P = Point2<FT>;
  if (pattern.size() == 0 || pattern.size() > 256)
    throw Error(ErrorCode::bad_argument, "sample raster: a pattern has 1 to 256 samples, got " + std::to_string(pattern.size()));
  for (const auto& s : pattern.positions)
    if (s[0] < 0 || s[0] >= pattern.denominator || s[1] < 0 || s[1] >= pattern.denominator)
      throw Error(ErrorCode::bad_argument, "sample raster: pattern " + pattern.name + " has a sample outside [0, 1)²");
  const std::array<int, 4> box = detail::region_box(k, rings, width, height, integers);
  const int c0 = box[0], r0 = box[2], r1 = box[3];  // plain names: a lambda below captures c0
  if (c0 >= box[1] || r0 >= r1) return 0;
  // A sample on the box's right side (x offset 0 in column c1) is covered when it lies on a
  // right-hand edge of the region (the fill rule counts the crossing at the sample).
  const int c1 = std::min(box[1] + 1, width);
  // The pattern's rows: for each y offset, the samples in increasing x.
  const FT d = detail::small_integer(k, pattern.denominator);
  struct Line {
    FT dy;
    std::vector<FT> dx;
    std::vector<std::size_t> sample;
  };
  std::map<int, std::vector<std::pair<int, std::size_t>>> by_row;
  for (std::size_t i = 0; i < pattern.size(); ++i) by_row[pattern.positions[i][1]].push_back({pattern.positions[i][0], i});
  std::vector<Line> lines;
  for (auto& [j, row] : by_row) {
    std::sort(row.begin(), row.end());
    Line line{FT(detail::small_integer(k, j) / d), {}, {}};
    for (const auto& [i, s] : row) line.dx.push_back(FT(detail::small_integer(k, i) / d)), line.sample.push_back(s);
    lines.push_back(std::move(line));
  }
  const std::size_t columns = static_cast<std::size_t>(c1 - c0);
  std::vector<SampleMaskBits> masks(columns);
  std::vector<std::uint8_t> parity;
  std::size_t decided = 0;
  for (int r = r0; r < r1; ++r) {
    for (auto& m : masks) m.reset();
    for (const Line& line : lines) {
      const FT y = FT(integers[r] + line.dy);
      const std::size_t per = line.dx.size(), count = columns * per;
      auto sample_at = [&](std::size_t i) { return P{FT(integers[c0 + static_cast<int>(i / per)] + line.dx[i % per]), y}; };
      parity.assign(count + 1, 0);
      for (const auto& ring : rings)
        for (std::size_t e = 0, n = ring.size(); e < n; ++e) {
          const P& a = ring[e];
          const P& b = ring[(e + 1) % n];
          const bool a_below = k.compare(a.y, y) != Sign::positive, b_below = k.compare(b.y, y) != Sign::positive;
          if (a_below == b_below) continue;
          // covers_sample's toggle: upward edge (a below) when s is left of or on a → b.
          std::size_t lo = 0, hi = count;  // the first sample that does not toggle
          while (lo < hi) {
            const std::size_t mid = lo + (hi - lo) / 2;
            const Sign o = k.orient2d(a, b, sample_at(mid));
            if (a_below ? o != Sign::negative : o != Sign::positive)
              lo = mid + 1;
            else
              hi = mid;
          }
          parity[0] ^= 1, parity[lo] ^= 1;
        }
      std::uint8_t inside = 0;
      for (std::size_t i = 0; i < count; ++i) {
        inside ^= parity[i];
        if (inside) masks[i / per].set(line.sample[i % per]);
      }
    }
    decided += columns;
    for (std::size_t c = 0; c < columns; ++c)
      if (masks[c].any()) visit(c0 + static_cast<int>(c), r, masks[c]);
  }
  return decided;
}

}  // namespace sightline
