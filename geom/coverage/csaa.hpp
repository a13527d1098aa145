// Coverage-sampled antialiasing (NVIDIA CSAA, Young 2006; CG:PP 36.9.1), modelled: a pixel
// has 16 coverage samples but only 4 colour/depth slots; each coverage sample stores which
// slot (if any) it shows. A fragment covering some coverage samples (its mask, here from
// sample_patterns::standard(16)) needs a slot: a free one (no sample points to it) if there
// is one; otherwise the replacement heuristic evicts the slot that the fewest samples point
// to, provided the new fragment covers more samples than that, and the evicted slot's
// remaining samples lose their colour (they show the background); else the new fragment is
// dropped at every sample it would have claimed. NVIDIA did not publish the hardware rule;
// this is the least-coverage-loses reading of Young's description ("coverage samples whose
// colour cannot be stored are lost"), stated here so that the measurements say what they
// measure. With at most 4 fragments in a pixel it is MSAA with 16 samples; where more than
// 4 polygons meet in one pixel (a vertex shared by a fan of 6 triangles) coverage is lost:
// CSAA conflates there, even in exact arithmetic.
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace sightline {

struct CsaaPixel {
  std::array<int, 16> slot_of_sample{};  // −1: background
  std::array<int, 4> fragment_of_slot{};  // −1: free
  std::size_t evictions = 0, dropped = 0;
  std::uint16_t covered() const {
    std::uint16_t m = 0;
    for (int s = 0; s < 16; ++s)
      if (slot_of_sample[s] >= 0) m |= static_cast<std::uint16_t>(1u << s);
    return m;
  }
};

// `masks[i]`: the coverage samples fragment i covers, fragments in submission order (opaque,
// each in front of the ones before it where they overlap).
inline CsaaPixel csaa_resolve(const std::vector<std::uint16_t>& masks) {
  CsaaPixel p;
  p.slot_of_sample.fill(-1);
  p.fragment_of_slot.fill(-1);
  for (std::size_t f = 0; f < masks.size(); ++f) {
    const std::uint16_t m = masks[f];
    if (m == 0) continue;
    std::array<int, 4> refs{};
    for (int s = 0; s < 16; ++s)
      if (p.slot_of_sample[s] >= 0 && !(m & (1u << s))) ++refs[p.slot_of_sample[s]];
    int slot = -1;
    for (int j = 0; j < 4 && slot < 0; ++j)
      if (refs[j] == 0) slot = j;  // free, or only referenced by samples this fragment takes over
    if (slot < 0) {
      int victim = 0;
      for (int j = 1; j < 4; ++j)
        if (refs[j] < refs[victim]) victim = j;
      if (refs[victim] >= std::popcount(m)) {
        ++p.dropped;
        continue;
      }
      ++p.evictions;
      slot = victim;
      for (int s = 0; s < 16; ++s)
        if (p.slot_of_sample[s] == victim) p.slot_of_sample[s] = -1;
    }
    p.fragment_of_slot[slot] = static_cast<int>(f);
    for (int s = 0; s < 16; ++s)
      if (m & (1u << s)) p.slot_of_sample[s] = slot;
  }
  return p;
}

}  // namespace sightline
