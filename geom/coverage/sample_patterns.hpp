// Sample positions inside a pixel for the sampling schemes of CG:PP 36.9.1, as integer
// numerators over a common denominator, measured from the pixel's lower-left corner
// (x, y): sample (i, j) / denominator lies at (x + i / d, y + j / d). Integers, so every
// kernel constructs the same positions (exactly in all of them for pixels of moderate
// size: d is a power of two).
//
// - grid(m): the m × m ordered grid, samples at the centres of m × m cells (SSAA's grid).
// - rotated_grid(m): m² samples on the lattice spanned by (m, 1) and (−1, m) modulo m² on
//   the m² × m² cell grid, i.e. the grid rotated by atan(1/m): every row and every column of
//   cells holds exactly one sample (the "N-rooks" property that makes near-horizontal and
//   near-vertical edges resolve N levels instead of m).
// - standard(n), n = 1, 2, 4, 8, 16: the standard multisample patterns of Direct3D
//   (D3D11_STANDARD_MULTISAMPLE_PATTERN, positions in 1/16 pixel around the centre) and
//   Vulkan (the "standard sample locations" table of the Multisampling chapter, the same
//   positions in [0, 1]², origin at the pixel's upper-left corner). We keep Vulkan's
//   coordinates as they are, with y measured from the corner the pixel is named by; the
//   error statistics do not depend on that reflection because every test family is
//   measured over slopes of both signs.
// - abuffer(): Carpenter's 4 × 8 subpixel mask (8 columns, 4 rows), one sample at the centre
//   of each subpixel cell, bit 8 r + c for row r, column c.
#pragma once

#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include <sightline/predicates/error.hpp>

namespace sightline {

struct SamplePattern {
  std::string name;
  int denominator = 1;                          // a power of two
  std::vector<std::array<int, 2>> positions;    // numerators, in [0, denominator]
  std::size_t size() const { return positions.size(); }
};

namespace sample_patterns {

inline SamplePattern grid(int m) {
  if (m < 1 || m > 16) throw Error(ErrorCode::bad_argument, "grid: 1 to 16 samples per side, got " + std::to_string(m));
  SamplePattern p{"grid:" + std::to_string(m * m), 2 * m, {}};
  // 2m is not a power of two for every m; the positions (2i + 1) / 2m are still exact in
  // the exact kernels, and m is a power of two in every pattern the report uses.
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < m; ++i) p.positions.push_back({2 * i + 1, 2 * j + 1});
  return p;
}

inline SamplePattern rotated_grid(int m) {
  if (m < 1 || m > 16) throw Error(ErrorCode::bad_argument, "rotated grid: 1 to 16 samples per side, got " + std::to_string(m));
  const int n = m * m;
  SamplePattern p{"rotated-grid:" + std::to_string(n), 2 * n, {}};
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < m; ++i) {
      const int cx = ((i * m - j) % n + n) % n, cy = (i + j * m) % n;
      p.positions.push_back({2 * cx + 1, 2 * cy + 1});
    }
  return p;
}

inline SamplePattern standard(int n) {
  // Direct3D's offsets from the pixel centre in 1/16 pixel; +8 gives Vulkan's [0, 1]²
  // positions in sixteenths ((1, -3) is Vulkan's (0.5625, 0.3125)).
  static const std::vector<std::array<int, 2>> s1{{0, 0}}, s2{{4, 4}, {-4, -4}},
      s4{{-2, -6}, {6, -2}, {-6, 2}, {2, 6}},
      s8{{1, -3}, {-1, 3}, {5, 1}, {-3, -5}, {-5, 5}, {-7, -1}, {3, 7}, {7, -7}},
      s16{{1, 1}, {-1, -3}, {-3, 2}, {4, -1}, {-5, -2}, {2, 5}, {5, 3}, {3, -5},
          {-2, 6}, {0, -7}, {-4, -6}, {-6, 4}, {-8, 0}, {7, -4}, {6, 7}, {-7, -8}};
  const std::vector<std::array<int, 2>>* d = nullptr;
  switch (n) {
    case 1: d = &s1; break;
    case 2: d = &s2; break;
    case 4: d = &s4; break;
    case 8: d = &s8; break;
    case 16: d = &s16; break;
    default: throw Error(ErrorCode::bad_argument, "standard pattern: 1, 2, 4, 8 or 16 samples, got " + std::to_string(n));
  }
  SamplePattern p{"standard:" + std::to_string(n), 16, {}};
  for (const auto& o : *d) p.positions.push_back({o[0] + 8, o[1] + 8});
  return p;
}

inline SamplePattern abuffer() {
  SamplePattern p{"abuffer:4x8", 16, {}};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 8; ++c) p.positions.push_back({2 * c + 1, 4 * r + 2});
  return p;
}

}  // namespace sample_patterns
}  // namespace sightline
