// geom/clip/frustum_cull.hpp: conservative culling of polygons, boxes and spheres, exact
// under the exact kernel (tangent objects are kept), and under implicit.
#include <gtest/gtest.h>

#include <cmath>

#include <sightline/fuzz/generators.hpp>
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

// Under implicit the sphere test (n·c + d)² − r² n·n > 0 is evaluated in rationals
// (DecisionOf), so it culls exactly what exact culls. A sphere a hair (2^-60) beyond the
// plane x = 2^-60 with radius 1: n·c + d = −1 − 2^-60 rounds to −1 in double, so the rounded
// test of `filtered` sees a tangent sphere and keeps it; exact and implicit cull it.
TEST(FrustumCull, ImplicitSphereEqualsExact) {
  auto frustum = [](double d0) {
    return Frustum<double>{{{{{1, 0, 0}, d0}, {{-1, 0, 0}, 100}, {{0, 1, 0}, 100}, {{0, -1, 0}, 100}, {{0, 0, 1}, 100}, {{0, 0, -1}, 100}}}};
  };
  auto exact = [](const Frustum<double>& f) {
    Frustum<Q> r;
    for (int i = 0; i < 6; ++i) r.planes[i] = {{Q(f.planes[i].normal.x), Q(f.planes[i].normal.y), Q(f.planes[i].normal.z)}, Q(f.planes[i].offset)};
    return r;
  };
  const ImplicitKernel k;
  const Sphere3<double> s{{-1, 0, 0}, 1};
  const Sphere3<Q> sq{{Q(-1), Q(0), Q(0)}, Q(1)};
  EXPECT_TRUE(cull_sphere(ExactKernel{}, exact(frustum(-0x1p-60)), sq));
  EXPECT_TRUE(cull_sphere(k, frustum(-0x1p-60), s));
  EXPECT_FALSE(cull_sphere(FilteredKernel{}, frustum(-0x1p-60), s));
  EXPECT_FALSE(cull_sphere(k, frustum(0), s));  // tangent: kept
  // Near-tangent spheres on Pythagorean normals, scaled, radii a few ulps from tangent.
  Rng rng(9);
  int culled = 0, kept = 0;
  for (int iter = 0; iter < 3000; ++iter) {
    static const double normals[][3] = {{3, 4, 0}, {0, 5, 12}, {12, 0, -5}, {-4, 3, 0}};
    const auto& n = normals[rng.uniform_int(0, 3)];
    const double scale = std::ldexp(1.0, static_cast<int>(rng.uniform_int(-30, 30)));
    auto f = frustum(0);
    f.planes[0] = {{n[0], n[1], n[2]}, double(rng.uniform_int(-40, 40)) * scale};
    const double len = std::fabs(n[0]) + std::fabs(n[1]) + std::fabs(n[2]) == 7 ? 5 : 13;
    Sphere3<double> b{{double(rng.uniform_int(-60, 60)) * scale, double(rng.uniform_int(-60, 60)) * scale, double(rng.uniform_int(-60, 60)) * scale}, 0};
    const double v = n[0] * b.center.x + n[1] * b.center.y + n[2] * b.center.z + f.planes[0].offset;
    b.radius = std::fabs(gen::float_ulps(static_cast<double>(static_cast<float>(std::fabs(v) / len)), static_cast<int>(rng.uniform_int(-2, 2))));
    for (auto& p : f.planes) p.offset = gen::float_ulps(p.offset, static_cast<int>(rng.uniform_int(-1, 1)));
    const bool want = cull_sphere(ExactKernel{}, exact(f), {{Q(b.center.x), Q(b.center.y), Q(b.center.z)}, Q(b.radius)});
    EXPECT_EQ(cull_sphere(k, f, b), want) << iter;
    (want ? culled : kept) += 1;
  }
  EXPECT_GT(culled, 300);
  EXPECT_GT(kept, 300);
}

}  // namespace
