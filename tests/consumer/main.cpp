// Uses the installed headers: the Kettner configuration, double against filtered.
#include <sightline/fuzz/generators.hpp>
#include <sightline/geom/kernel/kernels.hpp>

#include <cstdio>

int main() {
  using namespace sightline;
  const FilteredKernel filtered;
  const Point2<double> p{0.5, 0.5}, q{12, 12}, r{24, 24};
  if (filtered.orient2d(p, q, r) != Sign::zero) return 1;
  Rng rng(42);
  const auto pts = gen::nearly_collinear_2d(rng);
  const Sign s = filtered.orient2d(pts[0], pts[1], pts[2]);
  const Sign e = ExactKernel{}.orient2d({mpq_class(pts[0].x), mpq_class(pts[0].y)}, {mpq_class(pts[1].x), mpq_class(pts[1].y)},
                                        {mpq_class(pts[2].x), mpq_class(pts[2].y)});
  std::printf("consumer: filtered %d, exact %d\n", to_int(s), to_int(e));
  return s == e ? 0 : 1;
}
