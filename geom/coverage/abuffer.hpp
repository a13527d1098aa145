// Carpenter's A-buffer resolve (SIGGRAPH 1984; CG:PP 36.9.1): every polygon that touches a
// pixel leaves a fragment with a 4 × 8 subpixel coverage mask (sample_patterns::abuffer(),
// bit 8 r + c), and the pixel is resolved from its fragment list front to back: each
// fragment colours the subpixels of its mask that no fragment in front of it has claimed.
// For opaque fragments the pixel's coverage is the number of claimed subpixels / 32 and its
// colour the mask-weighted sum. Masks of fragments that share an edge are disjoint under the
// fill rule of sample_coverage.hpp, so the A-buffer does not conflate: its coverage is the
// union's (to the 1/32 of its mask), not an OVER composite.
//
// Carpenter's fragments also carry an opacity and the exact area, used for transparent
// surfaces and for the area-weighted colour of a lone fragment; this resolve models the
// opaque case the coverage measurements need and takes the masks as given.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <sightline/geom/kernel/concept.hpp>

namespace sightline {

template <class FT>
struct AbufferFragment {
  std::uint32_t mask = 0;  // 4 × 8 subpixels
  FT colour;               // one channel, premultiplied by nothing: the fragment is opaque
};

template <class FT>
struct AbufferPixel {
  FT coverage;          // claimed subpixels / 32
  FT colour;            // Σ colour · (subpixels the fragment claimed) / 32, over the background 0
  std::uint32_t claimed = 0;
};

// `fragments` front to back (nearest first).
template <Kernel K>
AbufferPixel<typename K::FT> abuffer_resolve(const K& k, const std::vector<AbufferFragment<typename K::FT>>& fragments) {
  using FT = typename K::FT;
  FT thirty_two = k.one();
  for (int i = 0; i < 5; ++i) thirty_two = FT(thirty_two + thirty_two);
  AbufferPixel<FT> r{k.zero(), k.zero(), 0};
  for (const auto& f : fragments) {
    const std::uint32_t fresh = f.mask & ~r.claimed;
    if (fresh == 0) continue;
    r.claimed |= fresh;
    FT n = k.zero();
    for (int i = 0; i < std::popcount(fresh); ++i) n = FT(n + k.one());
    r.colour = FT(r.colour + FT(f.colour * FT(n / thirty_two)));
  }
  FT n = k.zero();
  for (int i = 0; i < std::popcount(r.claimed); ++i) n = FT(n + k.one());
  r.coverage = FT(n / thirty_two);
  return r;
}

}  // namespace sightline
