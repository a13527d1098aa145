// Surprising orientation: one triangle, three answers.
//
// In the spirit of CGAL's examples/Kernel_23/surprising.cpp. The points
//   p = (0.5 + 50 * 2^-53, 0.5 + 41 * 2^-53),  q = (12, 12),  r = (24, 24)
// are exactly representable doubles (cell (50, 41) of Kettner et al.'s orientation map).
// p lies just below the line y = x through q and r, so p, q, r turn clockwise: every
// cyclic rotation of (p, q, r) names the same triangle and must get the same sign.
// Naive double arithmetic answers "left", "collinear" and "right", depending only on which
// point it subtracts from the others first. The filtered kernel, on the very same doubles,
// gives the exact answer every time, at double speed whenever the filter can decide.
#include <cstdio>

#include <gmpxx.h>

#include <sightline/geom/kernel/kernels.hpp>

using namespace sightline;

namespace {

const char* words(Sign s) {
  switch (s) {
    case Sign::positive: return "left (counter-clockwise)";
    case Sign::zero: return "collinear";
    case Sign::negative: return "right (clockwise)";
  }
  return "?";
}

template <class K>
int report(const K& k, const Point2<double>& p, const Point2<double>& q, const Point2<double>& r, Sign truth) {
  const Point2<typename K::FT> a{k.number(p.x), k.number(p.y)}, b{k.number(q.x), k.number(q.y)},
      c{k.number(r.x), k.number(r.y)};
  const Sign s[3] = {k.orient2d(a, b, c), k.orient2d(b, c, a), k.orient2d(c, a, b)};
  const char* rot[3] = {"orient2d(p, q, r)", "orient2d(q, r, p)", "orient2d(r, p, q)"};
  int wrong = 0;
  std::printf("%s kernel:\n", k.name().c_str());
  for (int i = 0; i < 3; ++i) {
    wrong += s[i] != truth;
    std::printf("  %s = %-25s%s\n", rot[i], words(s[i]), s[i] == truth ? "" : "  <-- wrong");
  }
  return wrong;
}

}  // namespace

int main() {
  const Point2<double> p{0.5 + 50 * 0x1p-53, 0.5 + 41 * 0x1p-53}, q{12.0, 12.0}, r{24.0, 24.0};
  std::printf("p = (%a, %a)\n    (%.17g, %.17g)\n", p.x, p.y, p.x, p.y);
  std::printf("q = (%a, %a)\nr = (%a, %a)\n\n", q.x, q.y, r.x, r.y);

  // The determinant det[q - p, r - p], exactly and as double rounds it with each pivot.
  const mpq_class px(p.x), py(p.y), qx(q.x), qy(q.y), rx(r.x), ry(r.y);
  const mpq_class det = (qx - px) * (ry - py) - (qy - py) * (rx - px);
  std::printf("exact det[q - p, r - p] = %s  (= %a)\n", det.get_str().c_str(), det.get_d());
  auto naive = [](const Point2<double>& a, const Point2<double>& b, const Point2<double>& c) {
    return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  };
  std::printf("double, pivot p: %a\ndouble, pivot q: %a\ndouble, pivot r: %a\n\n", naive(p, q, r), naive(q, r, p),
              naive(r, p, q));

  const Sign truth = ExactKernel{}.orient2d({px, py}, {qx, qy}, {rx, ry});
  std::printf("the truth: p, q, r turn %s\n\n", words(truth));
  const int double_wrong = report(DoubleKernel{}, p, q, r, truth);
  const int filtered_wrong = report(FilteredKernel{}, p, q, r, truth);
  std::printf("\ndouble got %d of 3 rotations wrong; filtered got %d wrong (%llu exact fallbacks)\n", double_wrong,
              filtered_wrong, static_cast<unsigned long long>(filtered::stats.expansion_fallbacks +
                                                              filtered::stats.gmp_fallbacks));
  return filtered_wrong == 0 ? 0 : 1;
}
