// Enclosures of a kernel's numbers by doubles: lo <= x <= hi, exact for every kernel. The
// one bridge from a kernel's numbers to the binary64 box filter (predicates/box_filter.hpp)
// that every kernel's BVH runs: the BVH itself never names a number type.
#pragma once

#include <cmath>
#include <limits>

#include <sightline/geom/kernel/concept.hpp>
#include <sightline/predicates/box_filter.hpp>

namespace sightline {

// k.to_double rounds to nearest; the exact comparison of that double with x (k.compare on
// k.number(d), which is exact: d is a double, and a value of FT rounded to a double and
// back is x itself in every kernel with at most 53 bits, and exact in the others) says on
// which side x lies, and the neighbouring double on the other side closes the enclosure.
// A non-finite double (a kernel value beyond the double range) gives (-inf, +inf).
template <Kernel K>
boxfilter::Enclosure enclose(const K& k, const typename K::FT& x) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const double d = k.to_double(x);
  if (!std::isfinite(d)) return {-inf, inf};
  switch (k.compare(k.number(d, nullptr), x)) {
    case Sign::zero: return {d, d};
    case Sign::positive: return {std::nextafter(d, -inf), d};
    case Sign::negative: return {d, std::nextafter(d, inf)};
  }
  return {-inf, inf};
}

}  // namespace sightline
