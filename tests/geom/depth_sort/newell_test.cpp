// Newell's depth sort and the painter's sorts, judged by the exact sample oracle: Newell's
// order is correct on random, cyclic and interpenetrating scenes under the exact kernel
// (splitting where needed); the painter's sorts are not (they are the baseline).
#include <sightline/geom/depth_sort/newell.hpp>
#include <sightline/geom/depth_sort/painter.hpp>

#include <gtest/gtest.h>

#include <sightline/fuzz/bsp_scenes.hpp>
#include <sightline/fuzz/visibility_oracle.hpp>
#include <sightline/geom/kernel/kernels.hpp>

#include "exact_scene.hpp"

namespace sightline {
namespace {

using Q = mpq_class;

using test::to_scene;

std::vector<oracle::Painted> painted(const std::vector<Fragment<Q>>& frags) {
  std::vector<oracle::Painted> out;
  for (const auto& f : frags) out.push_back({f.source, f.polygon});
  return out;
}

gen::ScenePoints family_scene(int family, Rng& rng) {
  return family == 0 ? gen::random_triangles(rng, 8) : family == 1 ? gen::cyclic_sticks(rng) : gen::interpenetrating(rng, 4);
}

TEST(NewellSort, ExactOrdersPassTheOracle) {
  const ExactKernel k;
  std::size_t splits = 0, checked = 0, cyclic_splits = 0;
  for (int family = 0; family < 3; ++family)
    for (std::uint64_t seed = 0; seed < 8; ++seed) {
      Rng rng(seed * 17 + family);
      const auto scene = to_scene(family_scene(family, rng));
      for (int mode = 0; mode < 2; ++mode) {
        const View<Q> view = mode == 0 ? view_from_eye(k, scene, Point3<Q>{Q(3), Q(-2), Q(family == 1 ? 900 : 7)})
                                       : view_from_direction(k, Vector3<Q>{Q(1, 7), Q(-1, 5), Q(-1)});
        const auto r = newell_sort(k, scene, view);
        splits += r.splits;
        if (family == 1) cyclic_splits += r.splits;
        const auto p = painted(r.fragments);
        EXPECT_TRUE(oracle::coverage_failures(scene, p).empty());
        const auto rep = oracle::check_samples(scene, p, view, 12);
        EXPECT_EQ(rep.misordered, 0u) << "family " << family << " seed " << seed << " mode " << mode;
        EXPECT_EQ(rep.uncovered, 0u);
        checked += rep.checked;
      }
    }
  EXPECT_GT(checked, 6000u);  // of 6912 rays, few ambiguous
  EXPECT_GT(cyclic_splits, 0u);  // a cycle cannot be painted without a split
  EXPECT_GT(splits, cyclic_splits);
}

TEST(NewellSort, NoSplitWhenAnOrderExists) {
  const ExactKernel k;
  // Three parallel squares at different heights: an order of whole polygons exists.
  Scene<Q> s;
  for (int z = 0; z < 3; ++z)
    s.polygons.push_back({{Q(0), Q(0), Q(z)}, {Q(4), Q(0), Q(z)}, {Q(4), Q(4), Q(z)}, {Q(0), Q(4), Q(z)}});
  const auto view = view_from_eye(k, s, Point3<Q>{Q(1), Q(2), Q(-9)});
  const auto r = newell_sort(k, s, view);
  EXPECT_EQ(r.splits, 0u);
  ASSERT_EQ(r.fragments.size(), 3u);
  EXPECT_EQ(r.fragments[0].source, 2u);  // the farthest from an eye below
  EXPECT_EQ(r.fragments[2].source, 0u);
}

TEST(Painter, FailsOnCyclesAndInterpenetration) {
  const ExactKernel k;
  std::size_t mis[3] = {0, 0, 0}, checked = 0;
  for (int family = 1; family < 3; ++family)
    for (std::uint64_t seed = 0; seed < 6; ++seed) {
      Rng rng(seed * 17 + family);
      const auto scene = to_scene(family_scene(family, rng));
      const auto view = view_from_eye(k, scene, Point3<Q>{Q(3), Q(-2), Q(family == 1 ? 900 : 7)});
      for (int key = 0; key < 3; ++key) {
        std::vector<oracle::Painted> p;
        for (std::size_t i : painter_order(k, scene, view, {static_cast<PainterKey>(key)})) p.push_back({i, scene.polygons[i]});
        const auto rep = oracle::check_samples(scene, p, view, 12);
        mis[key] += rep.misordered;
        checked += rep.checked;
      }
    }
  // Every key misorders some samples: a cycle has no correct order of whole polygons.
  EXPECT_GT(mis[0], 0u);
  EXPECT_GT(mis[1], 0u);
  EXPECT_GT(mis[2], 0u);
  EXPECT_GT(checked, 0u);
}

TEST(NewellSort, StepLimitIsATypedError) {
  const ExactKernel k;
  Rng rng(1);
  const auto scene = to_scene(gen::cyclic_sticks(rng));
  const auto view = view_from_eye(k, scene, Point3<Q>{Q(0), Q(0), Q(900)});
  DepthSortOptions opt;
  opt.max_steps = 2;
  try {
    newell_sort(k, scene, view, opt);
    FAIL() << "the step limit was not enforced";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::no_convergence) << e.what();  // its own code: no message parsing
  }
}

TEST(NewellSort, FragmentLimitIsLimitExceeded) {
  const ExactKernel k;
  Rng rng(1);
  const auto scene = to_scene(gen::cyclic_sticks(rng));
  const auto view = view_from_eye(k, scene, Point3<Q>{Q(0), Q(0), Q(900)});
  const auto full = newell_sort(k, scene, view);
  ASSERT_GT(full.splits, 0u);  // the sticks need splits, so a limit of n fragments is too low
  DepthSortOptions opt;
  opt.max_fragments = scene.polygons.size();
  try {
    newell_sort(k, scene, view, opt);
    FAIL() << "the fragment limit was not enforced";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::limit_exceeded) << e.what();
  }
  opt.max_fragments = full.fragments.size();  // exactly enough
  EXPECT_EQ(newell_sort(k, scene, view, opt).fragments.size(), full.fragments.size());
}

TEST(View, RejectsAnEyeInsideTheScene) {
  const ExactKernel k;
  Rng rng(2);
  const auto scene = to_scene(gen::random_triangles(rng, 8));
  EXPECT_THROW(view_from_eye(k, scene, Point3<Q>{Q(0), Q(0), Q(0)}), Error);
  EXPECT_THROW(view_from_direction(k, Vector3<Q>{Q(0), Q(0), Q(0)}), Error);
}

}  // namespace
}  // namespace sightline
