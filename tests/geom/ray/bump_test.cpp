// Bumping policies on pbrt's Reintersect test (random triangles with coordinates from 1e-8
// to 1e8, rays re-shot from the hit point in random directions): the error-bound policy
// never self-hits in float, double or filtered; no policy self-hits under the exact kernel
// (the hit point is exact and the ray is open); and a fixed epsilon larger than a gap skips
// the occluder. (The exact minimal safe offset is tested in tests/fuzz/safe_offset_test.cpp.)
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
