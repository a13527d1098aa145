// Depth encodings (docs/depth.md): the map from the camera-space distance D = -z > 0 of a
// surface to the window depth that the depth buffer stores, written as the row of the
// projection that a GPU applies, so that one body gives the exact value (exact kernel), the
// binary32 pipeline (float kernel) and the binary64 one (double kernel).
//
// With near distance n and far distance f (f unused by the infinite encodings):
//
//   name                  window depth v(D)            depth test  row: zc = a z + b, wc = c z + d
//   hyperbolic            f (D - n) / (D (f - n))      less        a = f/(n-f),     b = f n/(n-f),  c = -1, d = 0
//   hyperbolic-signed     (ndc + 1) / 2, where         less        a = (f+n)/(n-f), b = 2fn/(n-f),  c = -1, d = 0
//                         ndc = (f+n)/(f-n) - 2fn/((f-n)D) in [-1, 1]
//   reversed              n (f - D) / (D (f - n))      greater     a = n/(f-n),     b = f n/(f-n),  c = -1, d = 0
//   hyperbolic-infinite   1 - n / D                    less        a = -1,          b = -n,         c = -1, d = 0
//   reversed-infinite     n / D                        greater     a = 0,           b = n,          c = -1, d = 0
//   linear                (D - n) / (f - n)            less        a = -1/(f-n),    b = -n/(f-n),   c = 0,  d = 1
//   linear-complementary  (f - D) / (f - n)            greater     a = 1/(f-n),     b = f/(f-n),    c = 0,  d = 1
//   w                     D                            less        a = -1,          b = 0,          c = 0,  d = 1
//
// The point is (0, 0, z, 1) with z = -D; the symmetric frustum's x and y columns contribute
// exact zeros, so the 4x4 product reduces to the row above. The window depth is zc / wc,
// except for hyperbolic-signed, whose normalized z in [-1, 1] goes through the default
// depth-range transform 0.5 ndc + 0.5 (glDepthRange(0, 1)) before it is stored: exactly it
// equals hyperbolic, in rounded arithmetic it loses what the signed range costs.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>

#include <sightline/geom/kernel/concept.hpp>
#include <sightline/predicates/error.hpp>

namespace sightline {

enum class DepthEncoding {
  hyperbolic,
  hyperbolic_signed,
  reversed,
  hyperbolic_infinite,
  reversed_infinite,
  linear,
  linear_complementary,
  w
};

inline constexpr std::array<std::string_view, 8> depth_encoding_names = {
    "hyperbolic", "hyperbolic-signed", "reversed", "hyperbolic-infinite", "reversed-infinite", "linear", "linear-complementary", "w"};

constexpr std::string_view to_string(DepthEncoding e) noexcept { return depth_encoding_names[static_cast<std::size_t>(e)]; }

inline std::string depth_encoding_list() {
  std::string s;
  for (auto n : depth_encoding_names) s += (s.empty() ? "" : ", ") + std::string(n);
  return s;
}

// Throws Error(bad_argument) naming the valid encodings.
inline DepthEncoding parse_depth_encoding(std::string_view name) {
  for (std::size_t i = 0; i < depth_encoding_names.size(); ++i)
    if (depth_encoding_names[i] == name) return static_cast<DepthEncoding>(i);
  throw Error(ErrorCode::bad_argument,
              "encoding: unknown depth encoding \"" + std::string(name) + "\"; encodings are " + depth_encoding_list());
}

// The f -> infinity limits take no far distance.
constexpr bool is_infinite(DepthEncoding e) noexcept {
  return e == DepthEncoding::hyperbolic_infinite || e == DepthEncoding::reversed_infinite;
}
// Encodings whose window depth decreases with distance: their depth test is `greater`.
constexpr bool is_decreasing(DepthEncoding e) noexcept {
  return e == DepthEncoding::reversed || e == DepthEncoding::reversed_infinite || e == DepthEncoding::linear_complementary;
}

// The z row and w row of the projection (zc = a z + b w, wc = c z + d w at w = 1), and
// whether the depth-range transform 0.5 ndc + 0.5 follows the divide.
template <class FT>
struct DepthRow {
  FT a, b, c, d;
  bool signed_range = false;
};

// The row of encoding e for near n and far f (f ignored by the infinite encodings), with
// k's arithmetic. The GPU pipelines take the exact row rounded entry by entry (convert_row).
// Preconditions: 0 < n < f (the eval ops check them).
template <Kernel K>
DepthRow<typename K::FT> depth_row(const K& k, DepthEncoding e, const typename K::FT& n, const typename K::FT& f) {
  using FT = typename K::FT;
  const FT zero = k.zero(), one = k.one(), two = one + one;
  switch (e) {
    case DepthEncoding::hyperbolic: return {FT(f / (n - f)), FT(f * n / (n - f)), FT(-one), zero};
    case DepthEncoding::hyperbolic_signed: return {FT((f + n) / (n - f)), FT(two * f * n / (n - f)), FT(-one), zero, true};
    case DepthEncoding::reversed: return {FT(n / (f - n)), FT(f * n / (f - n)), FT(-one), zero};
    case DepthEncoding::hyperbolic_infinite: return {FT(-one), FT(-n), FT(-one), zero};
    case DepthEncoding::reversed_infinite: return {zero, n, FT(-one), zero};
    case DepthEncoding::linear: return {FT(-one / (f - n)), FT(-n / (f - n)), zero, one};
    case DepthEncoding::linear_complementary: return {FT(one / (f - n)), FT(f / (f - n)), zero, one};
    case DepthEncoding::w: return {FT(-one), zero, zero, one};
  }
  return {zero, zero, zero, one};
}

// A row computed in kernel J (the exact row, usually) with each entry rounded to nearest
// into kernel K: what a CPU uploads as the projection matrix.
template <Kernel K, Kernel J>
DepthRow<typename K::FT> convert_row(const K& k, const J& j, const DepthRow<typename J::FT>& row) {
  return {k.number(j.to_rational(row.a), nullptr), k.number(j.to_rational(row.b), nullptr), k.number(j.to_rational(row.c), nullptr),
          k.number(j.to_rational(row.d), nullptr), row.signed_range};
}

// The window depth of a surface at distance `distance` (already a number of K), with k's
// arithmetic: z = -D, zc = a z + b, wc = c z + d, ndc = zc / wc, then 0.5 ndc + 0.5 for
// the signed range. Each operation rounds once in a rounded kernel (binary32 for float: the
// GPU's vertex transform and divide), none in the exact one.
template <Kernel K>
typename K::FT window_depth(const K& k, const DepthRow<typename K::FT>& row, const typename K::FT& distance) {
  using FT = typename K::FT;
  const FT z = -distance;
  const FT zc = FT(row.a * z) + row.b;
  const FT wc = FT(row.c * z) + row.d;
  const FT ndc = zc / wc;
  if (!row.signed_range) return ndc;
  const FT half = k.one() / (k.one() + k.one());
  return FT(half * ndc) + half;
}

// The exact inverse: the distance D > 0 whose exact window depth is v under encoding e, or
// none when no positive distance maps to v (v beyond the encoding's limit as D grows).
// Decides through k's sign predicate; meant for an exact kernel.
template <Kernel K>
std::optional<typename K::FT> distance_at(const K& k, DepthEncoding e, const typename K::FT& n, const typename K::FT& f,
                                          const typename K::FT& v) {
  using FT = typename K::FT;
  const FT one = k.one();
  auto positive = [&](const FT& x) { return k.sign(x) == Sign::positive; };
  switch (e) {
    case DepthEncoding::hyperbolic:
    case DepthEncoding::hyperbolic_signed: {
      const FT den = f - FT(v * FT(f - n));
      if (!positive(den)) return std::nullopt;
      return FT(FT(f * n) / den);
    }
    case DepthEncoding::reversed: {
      const FT den = n + FT(v * FT(f - n));
      if (!positive(den)) return std::nullopt;
      return FT(FT(f * n) / den);
    }
    case DepthEncoding::hyperbolic_infinite: {
      const FT den = one - v;
      if (!positive(den)) return std::nullopt;
      return FT(n / den);
    }
    case DepthEncoding::reversed_infinite:
      if (!positive(v)) return std::nullopt;
      return FT(n / v);
    case DepthEncoding::linear: {
      const FT d = n + FT(v * FT(f - n));
      if (!positive(d)) return std::nullopt;
      return d;
    }
    case DepthEncoding::linear_complementary: {
      const FT d = f - FT(v * FT(f - n));
      if (!positive(d)) return std::nullopt;
      return d;
    }
    case DepthEncoding::w:
      if (!positive(v)) return std::nullopt;
      return v;
  }
  return std::nullopt;
}

}  // namespace sightline
