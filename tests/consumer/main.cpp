// Uses the installed headers: the README's Kettner configuration, double against filtered.
#include <sightline/fuzz/generators.hpp>
#include <sightline/geom/kernel/kernels.hpp>

#include <cstdio>

int main() {
  using namespace sightline;
  const FilteredKernel filtered;
  // Cell (50, 41) of Kettner et al.'s orientation map: p, q, r turn clockwise, and naive
  // double arithmetic says counter-clockwise (the README's example).
  const Point2<double> p{0.5 + 50 * 0x1p-53, 0.5 + 41 * 0x1p-53}, q{12, 12}, r{24, 24};
  const Sign naive = DoubleKernel{}.orient2d(p, q, r);
  std::printf("consumer: Kettner cell (50, 41): double %d, filtered %d (exactly -1)\n", to_int(naive), to_int(filtered.orient2d(p, q, r)));
  if (filtered.orient2d(p, q, r) != Sign::negative) return 1;
  Rng rng(42);
  const auto pts = gen::nearly_collinear_2d(rng);
  const Sign s = filtered.orient2d(pts[0], pts[1], pts[2]);
  const Sign e = ExactKernel{}.orient2d({mpq_class(pts[0].x), mpq_class(pts[0].y)}, {mpq_class(pts[1].x), mpq_class(pts[1].y)},
                                        {mpq_class(pts[2].x), mpq_class(pts[2].y)});
  std::printf("consumer: filtered %d, exact %d\n", to_int(s), to_int(e));
  return s == e ? 0 : 1;
}
