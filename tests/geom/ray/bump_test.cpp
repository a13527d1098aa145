// Bumping policies on pbrt's Reintersect test (random triangles with coordinates from 1e-8
// to 1e8, rays re-shot from the hit point in random directions): the error-bound policy
// never self-hits in float, double or filtered; no policy self-hits under the exact kernel
// (the hit point is exact and the ray is open); the exact minimal safe offset is never above
// the error-bound offset; and a fixed epsilon larger than a gap skips the occluder.
#include <gtest/gtest.h>

#include <sightline/fuzz/ray_cases.hpp>

#include "ray_test_support.hpp"

namespace sltest {
namespace {

template <class K>
class Bump : public ::testing::Test {
 protected:
  K k{};
};
using InexactKernels = ::testing::Types<FloatKernel, DoubleKernel, FilteredKernel>;
TYPED_TEST_SUITE(Bump, InexactKernels);

TYPED_TEST(Bump, ErrorBoundNeverSelfHits) {
  Rng rng(5);
  int spawned = 0, none_self_hits = 0;
  double c[raycases::spawn_case_size];
  for (int i = 0; i < 20000; ++i) {
    raycases::generate_spawn(rng, 1 + i % 2, c);
    const auto r = raycases::run_spawn(this->k, c, BumpPolicy::error_bound, 0.0);
    if (!r.valid) continue;
    ++spawned;
    EXPECT_FALSE(r.self_hit) << "case " << i;
    none_self_hits += raycases::run_spawn(this->k, c, BumpPolicy::none, 0.0).self_hit;
  }
  EXPECT_GT(spawned, 19900);  // the conservative t test must not reject ordinary primary hits
  // Measured, not asserted: without bumping, rounding sends a share of the rays back.
  this->RecordProperty("none_self_hits", none_self_hits);
  this->RecordProperty("spawned", spawned);
}

TEST(BumpExact, NoPolicySelfHitsUnderExactConstructions) {
  Rng rng(6);
  double c[raycases::spawn_case_size];
  int spawned = 0;
  for (int i = 0; i < 300; ++i) {
    raycases::generate_spawn(rng, 1 + i % 2, c);
    for (BumpPolicy p : all_bump_policies) {
      const auto r = raycases::run_spawn(ExactKernel{}, c, p, 1e-4);
      if (!r.valid) continue;
      ++spawned;
      EXPECT_FALSE(r.self_hit) << to_string(p) << " case " << i;
      if (p == BumpPolicy::none || p == BumpPolicy::error_bound) {
        EXPECT_EQ(r.offset, 0);
      }
    }
  }
  EXPECT_GT(spawned, 1000);
}

// The exact minimal safe offset (bisection) is at most the error-bound offset along the
// same normal, in double.
TEST(BumpMinimalOffset, NeverAboveTheErrorBoundOffset) {
  const DoubleKernel k;
  const double u = k.unit_roundoff();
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
    const Point3<double> eb = bump_origin(k, BumpPolicy::error_bound, s, w, 0.0, u);
    const mpq_class offset = std::max({abs(mpq_class(eb.x) - h.point.x), abs(mpq_class(eb.y) - h.point.y), abs(mpq_class(eb.z) - h.point.z)});
    // lambda moves along the max-norm unit normal, so its max-norm length is lambda itself.
    EXPECT_LE(lambda, offset * (1 + mpq_class(1, 1 << 20))) << "case " << i;
    ++measured;
  }
  EXPECT_GT(measured, 200);
}

TEST(BumpOccluder, EpsilonLargerThanTheGapSkipsIt) {
  const ExactKernel k;
  Rng rng(9);
  double c[raycases::spawn_case_size];
  int skipped = 0, kept = 0;
  for (int i = 0; i < 200; ++i) {
    raycases::generate_spawn(rng, 2, c);  // unit-scale triangles far from the origin
    c[18] = 0;                            // a gap of one float ulp (at 2^10: 2^-13)
    const auto ref = raycases::spawn_reference(c);
    if (!ref.valid || !ref.occluder_hit) continue;
    skipped += !raycases::run_spawn(k, c, BumpPolicy::normal, 0.01).occluder_hit;
    kept += raycases::run_spawn(k, c, BumpPolicy::normal, 1e-6).occluder_hit;
  }
  EXPECT_GT(skipped, 50);  // 0.01 >> 2^-13: every such ray starts beyond the occluder
  EXPECT_GT(kept, 50);
}

}  // namespace
}  // namespace sltest
