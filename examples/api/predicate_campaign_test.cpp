// docs/api.md, "Run a predicate campaign in a unit test": sightline's generators and its
// exact kernel as the oracle for your own predicate, in GoogleTest. The naive predicate is
// the negative control: the campaign must catch it on degenerate input.
#include <gtest/gtest.h>

#include <sightline/fuzz/generators.hpp>
#include <sightline/geom/kernel/kernels.hpp>

namespace {

using sightline::Point2;

// Your code under test: here the textbook determinant in double ...
int naive_orient2d(const Point2<double>& p, const Point2<double>& q, const Point2<double>& r) {
  const double det = (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x);
  return (det > 0) - (det < 0);
}
// ... and a robust one built on sightline's filtered kernel.
int robust_orient2d(const Point2<double>& p, const Point2<double>& q, const Point2<double>& r) {
  return sightline::to_int(sightline::FilteredKernel{}.orient2d(p, q, r));
}

// Disagreements with the exact kernel over `cases` seeded cases of one input family.
template <class F>
int disagreements(F orient, sightline::gen::Family family, int cases) {
  const sightline::ExactKernel exact;
  sightline::Rng rng(2024);
  int wrong = 0;
  for (int i = 0; i < cases; ++i) {
    const auto t = sightline::gen::points2(rng, family);
    const auto q = [](const Point2<double>& p) { return Point2<mpq_class>{mpq_class(p.x), mpq_class(p.y)}; };
    wrong += orient(t[0], t[1], t[2]) != sightline::to_int(exact.orient2d(q(t[0]), q(t[1]), q(t[2])));
  }
  return wrong;
}

TEST(MyOrient2d, AgreesWithTheExactKernelOnDegenerateInput) {
  EXPECT_EQ(disagreements(robust_orient2d, sightline::gen::Family::degenerate, 20000), 0);
  EXPECT_EQ(disagreements(robust_orient2d, sightline::gen::Family::near_degenerate, 20000), 0);
}

TEST(MyOrient2d, TheCampaignCatchesTheNaivePredicate) {
  EXPECT_GT(disagreements(naive_orient2d, sightline::gen::Family::degenerate, 20000), 0);
}

}  // namespace
