// geom/clip/frustum_cull.hpp: conservative culling of polygons, boxes and spheres, exact
// under the exact kernel (tangent objects are kept).
#include <gtest/gtest.h>

#include <sightline/geom/clip/frustum_cull.hpp>
#include <sightline/geom/kernel/kernels.hpp>

namespace {

using namespace sightline;
using Q = mpq_class;
using P3 = Point3<Q>;

// The box |x|, |y| <= 1, -10 <= z <= -1 as six inward planes, with unnormalised normals.
Frustum<Q> box_frustum() {
  return {{{{{Q(2), Q(0), Q(0)}, Q(2)},
            {{Q(-3), Q(0), Q(0)}, Q(3)},
            {{Q(0), Q(1), Q(0)}, Q(1)},
            {{Q(0), Q(-1), Q(0)}, Q(1)},
            {{Q(0), Q(0), Q(-1)}, Q(-1)},
            {{Q(0), Q(0), Q(5)}, Q(50)}}}};
}

TEST(FrustumCull, Polygon) {
  ExactKernel k;
  const auto f = box_frustum();
  EXPECT_FALSE(cull_polygon(k, f, {{Q(0), Q(0), Q(-2)}, {Q(3), Q(0), Q(-2)}, {Q(3), Q(1), Q(-2)}}));
  EXPECT_TRUE(cull_polygon(k, f, {{Q(2), Q(0), Q(-2)}, {Q(3), Q(0), Q(-2)}, {Q(3), Q(1), Q(-2)}}));
  // Touching the plane x = 1 at one vertex: kept.
  EXPECT_FALSE(cull_polygon(k, f, {{Q(1), Q(0), Q(-2)}, {Q(3), Q(0), Q(-2)}, {Q(3), Q(1), Q(-2)}}));
  // Outside two planes at a corner but in no single negative half-space: kept (conservative).
  EXPECT_FALSE(cull_polygon(k, f, {{Q(3), Q(-1, 2), Q(-2)}, {Q(-1, 2), Q(3), Q(-2)}, {Q(3), Q(3), Q(-2)}}));
  EXPECT_THROW(cull_polygon(k, f, {}), Error);
}

TEST(FrustumCull, Box) {
  ExactKernel k;
  const auto f = box_frustum();
  EXPECT_FALSE(cull_box(k, f, {{Q(-5), Q(-5), Q(-20)}, {Q(5), Q(5), Q(0)}}));  // contains the frustum
  EXPECT_TRUE(cull_box(k, f, {{Q(2), Q(-5), Q(-20)}, {Q(5), Q(5), Q(0)}}));
  EXPECT_FALSE(cull_box(k, f, {{Q(1), Q(-5), Q(-20)}, {Q(5), Q(5), Q(0)}}));   // touching
  EXPECT_TRUE(cull_box(k, f, {{Q(-5), Q(-5), Q(-1, 2)}, {Q(5), Q(5), Q(0)}}));  // in front of the near plane
  EXPECT_THROW(cull_box(k, f, {{Q(1), Q(0), Q(0)}, {Q(0), Q(1), Q(1)}}), Error);
}

TEST(FrustumCull, Sphere) {
  ExactKernel k;
  const auto f = box_frustum();
  EXPECT_FALSE(cull_sphere(k, f, {{Q(0), Q(0), Q(-5)}, Q(1, 2)}));
  EXPECT_FALSE(cull_sphere(k, f, {{Q(3), Q(0), Q(-5)}, Q(2)}));     // tangent to x = 1: kept
  EXPECT_TRUE(cull_sphere(k, f, {{Q(3), Q(0), Q(-5)}, Q(199, 100)}));
  EXPECT_FALSE(cull_sphere(k, f, {{Q(3), Q(0), Q(-5)}, Q(201, 100)}));
  EXPECT_TRUE(cull_sphere(k, f, {{Q(0), Q(0), Q(-13)}, Q(2)}));     // beyond the far plane
  EXPECT_THROW(cull_sphere(k, f, {{Q(0), Q(0), Q(-5)}, Q(-1)}), Error);
  auto zero = f;
  zero.planes[3].normal = {Q(0), Q(0), Q(0)};
  EXPECT_THROW(check_frustum(k, zero), Error);
}

}  // namespace
