// Depth-buffer storage formats (docs/depth.md): how a depth value in the window range is
// stored, as the Vulkan and Direct3D conversion rules say, modelled exactly.
//
//   unorm16, unorm24, unorm32  the code k = round-to-nearest of v * (2^b - 1), v clamped to
//                              [0, 1] first; ties (v * (2^b - 1) a half-integer) go to the
//                              even code. The stored value is k / (2^b - 1).
//   float16, float32, float64  IEEE binary16/32/64, round to nearest even (subnormals
//                              included); the code is the bit pattern.
//   exact                      the value itself, no code.
//
// Everything here is exact: the value comes in as a rational, is rounded once, and the
// rounding cell of a stored value (every real that rounds to it) is given exactly, so that
// the resolvable step of an encoding is the distance to the cell's edge.
#pragma once

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

#include <gmpxx.h>

#include <sightline/predicates/error.hpp>
#include <sightline/predicates/rounding.hpp>

namespace sightline {

enum class DepthFormat { unorm16, unorm24, unorm32, float16, float32, float64, exact };

inline constexpr std::array<std::string_view, 7> depth_format_names = {"unorm16", "unorm24", "unorm32", "float16",
                                                                       "float32", "float64", "exact"};

constexpr std::string_view to_string(DepthFormat f) noexcept { return depth_format_names[static_cast<std::size_t>(f)]; }

inline std::string depth_format_list() {
  std::string s;
  for (auto n : depth_format_names) s += (s.empty() ? "" : ", ") + std::string(n);
  return s;
}

// Throws Error(bad_argument) naming the valid formats.
inline DepthFormat parse_depth_format(std::string_view name) {
  for (std::size_t i = 0; i < depth_format_names.size(); ++i)
    if (depth_format_names[i] == name) return static_cast<DepthFormat>(i);
  throw Error(ErrorCode::bad_argument, "format: unknown depth format \"" + std::string(name) + "\"; formats are " + depth_format_list());
}

constexpr bool is_unorm(DepthFormat f) noexcept {
  return f == DepthFormat::unorm16 || f == DepthFormat::unorm24 || f == DepthFormat::unorm32;
}
constexpr int unorm_bits(DepthFormat f) noexcept { return f == DepthFormat::unorm16 ? 16 : (f == DepthFormat::unorm24 ? 24 : 32); }

// A stored depth: its value exactly, and its integer code (unorm: k; float formats: the bit
// pattern as an unsigned integer; none for `exact`).
struct StoredDepth {
  mpq_class value;
  std::uint64_t code = 0;
  bool has_code = false;
};

// The closure of the set of reals that the format stores as one value: [lo, hi]; a side is
// absent when the cell is unbounded there (unorm 0 and 1 take everything clamped to them).
struct DepthCell {
  mpq_class lo, hi;
  bool has_lo = true, has_hi = true;
};

namespace detail {

struct BinaryFormat {
  int precision;   // significand bits, hidden bit included
  int emin;        // exponent of the smallest normal number
  int emax;        // exponent of the largest finite number
  const char* name;
};

constexpr BinaryFormat binary_format(DepthFormat f) noexcept {
  switch (f) {
    case DepthFormat::float16: return {11, -14, 15, "float16"};
    case DepthFormat::float32: return {24, -126, 127, "float32"};
    default: return {53, -1022, 1023, "float64"};
  }
}

// The gap above a non-negative value x of the format (x finite, exactly representable).
inline double gap_above(double x, const BinaryFormat& b) {
  const int e = x == 0 ? b.emin : std::max(std::ilogb(x), b.emin);
  return std::ldexp(1.0, e - (b.precision - 1));
}
// The gap below a positive value x of the format.
inline double gap_below(double x, const BinaryFormat& b) {
  const int e = std::max(std::ilogb(x), b.emin);
  const bool power_of_two = std::ldexp(1.0, std::ilogb(x)) == x;
  const double g = std::ldexp(1.0, e - (b.precision - 1));
  return power_of_two && std::ilogb(x) > b.emin ? g / 2 : g;
}

inline std::uint64_t binary16_bits(double d) {
  const std::uint64_t sign = std::signbit(d) ? 0x8000u : 0u;
  const double a = std::fabs(d);
  if (a == 0) return sign;
  const int e = std::ilogb(a);
  if (e < -14) return sign | static_cast<std::uint64_t>(std::ldexp(a, 24));  // subnormal: a = m 2^-24
  const auto mant = static_cast<std::uint64_t>(std::ldexp(a, 10 - e)) - 1024u;
  return sign | (static_cast<std::uint64_t>(e + 15) << 10) | mant;
}

}  // namespace detail

// Stores v (a window-range depth value) in format f: one correct rounding.
// Throws Error(out_of_range) when v overflows a float format.
inline StoredDepth store_depth(const mpq_class& v, DepthFormat f) {
  StoredDepth s;
  if (f == DepthFormat::exact) {
    s.value = v;
    return s;
  }
  if (is_unorm(f)) {
    const mpz_class m = (mpz_class(1) << unorm_bits(f)) - 1;
    mpz_class k;
    if (sgn(v) <= 0) {
      k = 0;
    } else if (v >= 1) {
      k = m;
    } else {
      const mpq_class x = v * m;
      mpz_fdiv_q(k.get_mpz_t(), x.get_num_mpz_t(), x.get_den_mpz_t());
      const mpq_class frac = x - k;
      const int c = cmp(frac, mpq_class(1, 2));
      if (c > 0 || (c == 0 && mpz_odd_p(k.get_mpz_t()))) k += 1;
    }
    s.value = mpq_class(k, m);
    s.value.canonicalize();
    s.code = mpz_get_ui(k.get_mpz_t());
    s.has_code = true;
    return s;
  }
  const auto b = detail::binary_format(f);
  double d;
  try {
    d = detail::round_rational(v, b.precision, b.emin - b.precision + 2, b.emax + 1, nullptr, b.name);
  } catch (const Error&) {
    throw Error(ErrorCode::out_of_range, "depth value " + v.get_str() + " overflows the " + b.name + " depth format");
  }
  if (d == 0 && sgn(v) < 0) d = -0.0;
  s.value = mpq_class(d);
  s.has_code = true;
  if (f == DepthFormat::float16) s.code = detail::binary16_bits(d);
  else if (f == DepthFormat::float32) s.code = std::bit_cast<std::uint32_t>(static_cast<float>(d));
  else s.code = std::bit_cast<std::uint64_t>(d);
  return s;
}

// The rounding cell of a stored value (a value store_depth returned for format f).
inline DepthCell depth_cell(const StoredDepth& s, DepthFormat f) {
  DepthCell c;
  if (f == DepthFormat::exact) {
    c.lo = c.hi = s.value;
    return c;
  }
  if (is_unorm(f)) {
    const mpz_class m = (mpz_class(1) << unorm_bits(f)) - 1;
    const mpz_class k(s.code);
    c.has_lo = k != 0;
    c.has_hi = k != m;
    c.lo = (mpq_class(k) - mpq_class(1, 2)) / m;
    c.hi = (mpq_class(k) + mpq_class(1, 2)) / m;
    return c;
  }
  const auto b = detail::binary_format(f);
  const double x = s.value.get_d();  // exact: the value is a number of the format
  const double a = std::fabs(x);
  const double up = a + detail::gap_above(a, b);                    // next number away from zero
  const double down = a == 0 ? -up : a - detail::gap_below(a, b);  // next number toward (or through) zero
  mpq_class outer = (mpq_class(a) + mpq_class(up)) / 2, inner = (mpq_class(a) + mpq_class(down)) / 2;
  if (x < 0 || (x == 0 && std::signbit(x))) {
    c.lo = -outer;
    c.hi = x == 0 ? outer : mpq_class(-inner);
  } else {
    c.lo = x == 0 ? mpq_class(-outer) : inner;
    c.hi = outer;
  }
  return c;
}

}  // namespace sightline
