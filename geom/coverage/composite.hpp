// Porter–Duff OVER of fragments whose coverage is used as alpha (CG:PP 36.9, Exercise 36.7):
// what analytic-coverage rasterizers (cairo, librsvg, the vector back ends of plotting
// libraries) do when they draw one polygon after another. OVER assumes that a fragment's
// coverage is uncorrelated with what is already in the pixel (Porter and Duff 1984): a
// fragment of coverage a over a pixel of coverage d leaves d + a (1 − d). At a shared edge
// the coverages are perfectly anti-correlated (the two polygons cover complementary parts of
// the pixel), so the composite is below their sum and the background leaks through: two
// half-pixel fragments of one colour give 1/2 + 1/2 · 1/2 = 3/4 instead of 1 — the
// "conflation" seam.
//
// Constructions only (additions and products of the kernel's numbers); exact in the exact
// kernels.
#pragma once

#include <vector>

#include <sightline/geom/kernel/concept.hpp>

namespace sightline {

template <class FT>
struct OverComposite {
  FT alpha;  // the pixel's accumulated coverage after every fragment, from 0 (background)
  FT sum;    // the sum of the fragments' coverages (the union's coverage when they tile it)
};

// Composites the fragments' coverages with OVER, in the given order (the result does not
// depend on the order: 1 − Π(1 − a_i)).
template <Kernel K>
OverComposite<typename K::FT> composite_over(const K& k, const std::vector<typename K::FT>& coverages) {
  using FT = typename K::FT;
  OverComposite<FT> r{k.zero(), k.zero()};
  for (const FT& a : coverages) {
    r.alpha = FT(r.alpha + FT(a * FT(k.one() - r.alpha)));
    r.sum = FT(r.sum + a);
  }
  return r;
}

}  // namespace sightline
