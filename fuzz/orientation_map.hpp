// The orientation map of Kettner, Mehlhorn, Pion, Schirra and Yap ("Classroom examples of
// robustness problems in geometric computations", 2008): the sign of orient2d(p, q, r) for
// q = (12, 12), r = (24, 24) and p = (0.5 + X step, 0.5 + Y step) on a 256 x 256 grid.
// Exactly, the line y = x splits the grid; rounded arithmetic scatters wrong cells around it.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <sightline/geom/point.hpp>
#include <sightline/predicates/sign.hpp>

namespace sightline {

struct OrientationMap {
  static constexpr int size = 256;
  std::vector<Sign> cells = std::vector<Sign>(size * size, Sign::zero);  // row Y, column X
  Sign at(int x, int y) const { return cells[static_cast<std::size_t>(y) * size + x]; }
};

// `step` is 2^-53 for double and 2^-24 for float (so that every p is a float there); each
// coordinate reaches the kernel through k.number.
template <class K>
OrientationMap orientation_map(const K& k, double step) {
  OrientationMap map;
  const Point2<typename K::FT> q{k.number(12.0), k.number(12.0)}, r{k.number(24.0), k.number(24.0)};
  for (int y = 0; y < OrientationMap::size; ++y)
    for (int x = 0; x < OrientationMap::size; ++x) {
      const Point2<typename K::FT> p{k.number(0.5 + x * step), k.number(0.5 + y * step)};
      map.cells[static_cast<std::size_t>(y) * OrientationMap::size + x] = k.orient2d(p, q, r);
    }
  return map;
}

// Cells of `a` that differ from `b`.
inline int count_differences(const OrientationMap& a, const OrientationMap& b) {
  int n = 0;
  for (std::size_t i = 0; i < a.cells.size(); ++i) n += a.cells[i] != b.cells[i];
  return n;
}

}  // namespace sightline
