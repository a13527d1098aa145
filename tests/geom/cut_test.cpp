// geom/cut.hpp: canonical cuts are exact in the exact kernel and bitwise independent
// of the edge's direction in every kernel.
#include <gtest/gtest.h>

#include <sightline/fuzz/rng.hpp>
#include <sightline/geom/cut.hpp>
#include <sightline/geom/kernel/kernels.hpp>

namespace {

using namespace sightline;

template <class K>
Point3<typename K::FT> cut_of(const K& k, const Plane3<typename K::FT>& h, const Point3<typename K::FT>& a,
                              const Point3<typename K::FT>& b) {
  const auto c = canonical_cut(k, a, b, detail::plane_value(h, a), detail::plane_value(h, b));
  return c.apply(a, b);
}

TEST(CanonicalCut, ExactCutLiesOnThePlane) {
  ExactKernel k;
  const Plane3<mpq_class> h{{mpq_class(1), mpq_class(2, 3), mpq_class(-1)}, mpq_class(1, 7)};
  Rng rng(7);
  for (int i = 0; i < 200; ++i) {
    Point3<mpq_class> a{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    Point3<mpq_class> b{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    if (k.side_of_plane(h, a) == k.side_of_plane(h, b)) continue;
    const auto p = cut_of(k, h, a, b);
    EXPECT_EQ(k.side_of_plane(h, p), Sign::zero);
  }
}

TEST(CanonicalCut, DirectionIndependentBitsInDouble) {
  DoubleKernel k;
  const Plane3<double> h{{0.3, -0.7, 0.11}, 0.05};
  Rng rng(11);
  int cuts = 0;
  for (int i = 0; i < 2000; ++i) {
    Point3<double> a{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    Point3<double> b{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    if (k.sign(detail::plane_value(h, a)) == k.sign(detail::plane_value(h, b))) continue;
    const auto p = cut_of(k, h, a, b), q = cut_of(k, h, b, a);
    EXPECT_EQ(p.x, q.x);
    EXPECT_EQ(p.y, q.y);
    EXPECT_EQ(p.z, q.z);
    ++cuts;
  }
  EXPECT_GT(cuts, 500);
}

TEST(CanonicalCut, NoCrossingIsAnError) {
  ExactKernel k;
  const Point2<mpq_class> a{0, 0}, b{1, 0};
  EXPECT_THROW(canonical_cut(k, a, b, mpq_class(1), mpq_class(1)), Error);
}

}  // namespace
