// The one result type of every predicate in sightline.
#pragma once

#include <string_view>

namespace sightline {

// A predicate answers with a sign, never with a raw number (CGAL's convention).
enum class Sign : signed char { negative = -1, zero = 0, positive = 1 };

// A domain alias, as CGAL has it; the same type.
using Orientation = Sign;

constexpr int to_int(Sign s) noexcept { return static_cast<int>(s); }

// The sign of a number, computed without a branch. NaN gives zero: callers that can see a
// NaN must test for it first.
template <class T>
constexpr Sign sign_of(T v) noexcept {
  return static_cast<Sign>(static_cast<int>(v > T(0)) - static_cast<int>(v < T(0)));
}

constexpr Sign opposite(Sign s) noexcept { return static_cast<Sign>(-static_cast<int>(s)); }

constexpr std::string_view to_string(Sign s) noexcept {
  switch (s) {
    case Sign::negative: return "negative";
    case Sign::zero: return "zero";
    case Sign::positive: return "positive";
  }
  return "?";
}

// How a predicate's answer can be trusted: the tag of every precision block.
enum class PrecisionTag : unsigned char {
  exact,     // the sign is always the sign of the exact expression
  filtered,  // a floating-point filter decides when it can certify, exact arithmetic otherwise
  inexact,   // the sign of a rounded evaluation; it can be wrong
};

constexpr std::string_view to_string(PrecisionTag t) noexcept {
  switch (t) {
    case PrecisionTag::exact: return "exact";
    case PrecisionTag::filtered: return "filtered";
    case PrecisionTag::inexact: return "inexact";
  }
  return "?";
}

}  // namespace sightline
