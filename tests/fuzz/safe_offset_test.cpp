// fuzz/safe_offset.hpp: the exact minimal safe offset (bisection) is at most the
// error-bound offset along the same normal, in double.
#include <sightline/fuzz/safe_offset.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include <sightline/fuzz/ray_cases.hpp>
#include <sightline/fuzz/rng.hpp>
#include <sightline/geom/kernel/kernels.hpp>
#include <sightline/geom/ray/scene_queries.hpp>
#include <sightline/geom/ray/watertight.hpp>

namespace sightline {
namespace {

TEST(SafeOffset, NeverAboveTheErrorBoundOffset) {
  const DoubleKernel k;
  Rng rng(8);
  double c[raycases::spawn_case_size];
  int measured = 0;
  for (int i = 0; i < 300; ++i) {
    raycases::generate_spawn(rng, 1 + i % 2, c);
    const Triangle3<double> tri{{c[0], c[1], c[2]}, {c[3], c[4], c[5]}, {c[6], c[7], c[8]}};
    const RayScene<DoubleKernel> scene(k, std::vector<SceneTriangle<double>>{{tri, 0}}, {RayMethod::watertight, Traversal::scan});
    const auto h = scene.first_hit(Ray3<double>{{c[9], c[10], c[11]}, {c[12], c[13], c[14]}, {}});
    if (!h.hit) continue;
    const Vector3<double> w{c[15], c[16], c[17]};
    const SurfacePoint<double> s{h.point, h.normal, h.error};
    auto self_hit = [&](const Point3<double>& o) { return watertight(k, Ray3<double>{o, w, {}}, tri).hit; };
    const mpq_class lambda = minimal_safe_offset(k, s, w, self_hit);
    ASSERT_GE(lambda, 0);
    const Point3<double> eb = bump_origin(k, s, w, BumpOptions<double>{BumpPolicy::error_bound});
    const mpq_class offset = std::max({abs(mpq_class(eb.x) - h.point.x), abs(mpq_class(eb.y) - h.point.y), abs(mpq_class(eb.z) - h.point.z)});
    // lambda moves along the max-norm unit normal, so its max-norm length is lambda itself.
    EXPECT_LE(lambda, offset * (1 + mpq_class(1, 1 << 20))) << "case " << i;
    ++measured;
  }
  EXPECT_GT(measured, 200);
}

}  // namespace
}  // namespace sightline
