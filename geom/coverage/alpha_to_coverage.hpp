// Alpha as coverage (CG:PP 36.9.4, alpha-to-coverage): a fragment of opacity α writes a
// coverage mask with round(α N) of the pixel's N samples, so that an MSAA resolve averages it
// back to α. Where fragments overlap, the resolve is the union of their masks, and that is
// the OVER composite only in expectation over masks chosen *independently*: for two
// fragments of opacities a and b the union has a + b − ab of the samples on average. Masks
// chosen the same way for every fragment (a fixed dither order, as hardware does per pixel)
// are correlated: the union of two α = 1/2 masks is the same half of the samples, 1/2 where
// OVER gives 3/4. This header builds the mask from a caller-given sample order, so the same
// code serves both: pass one order for every fragment (correlated) or a fresh random
// permutation per fragment (independent).
//
// The count round(α N) is decided by the kernel's comparisons of α with (j + 1/2) / N (ties
// round up), constructions exact in the exact kernels for dyadic N.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <sightline/geom/coverage/sample_coverage.hpp>
#include <sightline/geom/kernel/concept.hpp>
#include <sightline/predicates/error.hpp>
#include <sightline/predicates/sign.hpp>

namespace sightline {

struct AlphaMask {
  std::vector<bool> mask;  // one bit per sample
  std::size_t covered = 0;
};

// `order`: a permutation of 0..N−1, the samples in the order they are switched on as α
// grows. α outside [0, 1] is Error(bad_argument).
template <Kernel K>
AlphaMask alpha_to_coverage(const K& k, const typename K::FT& alpha, const std::vector<std::size_t>& order) {
  using FT = typename K::FT;
  const std::size_t n = order.size();
  if (n == 0) throw Error(ErrorCode::bad_argument, "alpha_to_coverage: no samples");
  if (k.sign(alpha) == Sign::negative || k.compare(alpha, k.one()) == Sign::positive)
    throw Error(ErrorCode::bad_argument, "alpha_to_coverage: alpha outside [0, 1]");
  const FT two_n = detail::small_integer(k, static_cast<long>(2 * n));
  std::size_t count = 0;
  // Switch on sample j + 1 when α >= (2j + 1) / 2N.
  while (count < n && k.compare(alpha, FT(detail::small_integer(k, static_cast<long>(2 * count + 1)) / two_n)) != Sign::negative) ++count;
  AlphaMask r{std::vector<bool>(n, false), count};
  for (std::size_t j = 0; j < count; ++j) {
    if (order[j] >= n || r.mask[order[j]]) throw Error(ErrorCode::bad_argument, "alpha_to_coverage: order is not a permutation");
    r.mask[order[j]] = true;
  }
  return r;
}

}  // namespace sightline
