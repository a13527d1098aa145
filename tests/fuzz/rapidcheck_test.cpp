// fuzz/rapidcheck.hpp: the generators used as RapidCheck generators, as a user would.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <sightline/fuzz/rapidcheck.hpp>
#include <sightline/geom/kernel/kernels.hpp>

namespace sightline {
namespace {

RC_GTEST_PROP(RapidCheckGenerators, FilteredAgreesWithExactOnNearlyCollinear, ()) {
  const auto t = *gen::nearly_collinear_2d();
  const Sign exact = ExactKernel{}.orient2d({mpq_class(t[0].x), mpq_class(t[0].y)}, {mpq_class(t[1].x), mpq_class(t[1].y)},
                                            {mpq_class(t[2].x), mpq_class(t[2].y)});
  RC_ASSERT(FilteredKernel{}.orient2d(t[0], t[1], t[2]) == exact);
}

RC_GTEST_PROP(RapidCheckGenerators, CoplanarIsCoplanar, ()) {
  const auto c = *gen::coplanar_3d();
  RC_ASSERT(FilteredKernel{}.orient3d(c[0], c[1], c[2], c[3]) == Sign::zero);
}

RC_GTEST_PROP(RapidCheckGenerators, RayThroughVertexHitsAVertex, ()) {
  const auto r = *gen::ray_through_vertex();
  bool is_vertex = false;
  for (const auto& v : r.triangle) is_vertex = is_vertex || (v.x == r.target.x && v.y == r.target.y && v.z == r.target.z);
  RC_ASSERT(is_vertex);
  const auto t = *gen::coplanar_triangles(gen::Family::degenerate);
  RC_ASSERT(FilteredKernel{}.orient3d(t.a[0], t.a[1], t.a[2], t.b[1]) == Sign::zero);
}

TEST(RapidCheckGenerators, PlainRcCheckPasses) {
  // The way a user calls it from their own test program.
  EXPECT_TRUE(rc::check("dot_sign of a vector with itself is positive unless it is zero", [] {
    const auto t = *gen::points2(gen::Family::random);
    const Vector2<double> v{t[0].x, t[0].y};
    const Sign s = FilteredKernel{}.dot_sign(v, v);
    RC_ASSERT(s == ((v.x == 0 && v.y == 0) ? Sign::zero : Sign::positive));
  }));
}

}  // namespace
}  // namespace sightline
