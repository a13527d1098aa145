// Rates with 95 % confidence intervals (Wilson score interval: well-behaved at 0 and 1,
// which is where most of our rates are).
#pragma once

#include <cmath>
#include <cstdint>

namespace sightline {

struct Interval {
  double rate, low, high;
};

inline Interval wilson95(std::uint64_t k, std::uint64_t n) {
  if (n == 0) return {0, 0, 1};
  const double z = 1.959963984540054, nn = static_cast<double>(n), p = static_cast<double>(k) / nn;
  const double denom = 1 + z * z / nn;
  const double center = (p + z * z / (2 * nn)) / denom;
  const double half = z * std::sqrt(p * (1 - p) / nn + z * z / (4 * nn * nn)) / denom;
  // At k = 0 (or k = n) the bound is exactly 0 (or 1); computed, it would be off by rounding.
  const double low = k == 0 ? 0.0 : std::fmax(0.0, center - half);
  const double high = k == n ? 1.0 : std::fmin(1.0, center + half);
  return {p, low, high};
}

}  // namespace sightline
