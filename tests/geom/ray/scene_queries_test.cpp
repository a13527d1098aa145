// Scene queries: the BVH answers what the array scan answers (first hit, any hit, counts),
// depth complexity and quantitative invisibility with both backface policies, V(P, Q) on the
// open segment, and typed errors.
#include <gtest/gtest.h>

#include "ray_test_support.hpp"

namespace sltest {
namespace {

template <class K>
class SceneQueries : public ::testing::Test {
 protected:
  K k{};
};
using Kernels = ::testing::Types<FloatKernel, DoubleKernel, FilteredKernel, ExactKernel>;
TYPED_TEST_SUITE(SceneQueries, Kernels);

meshes::Mesh two_meshes() {
  auto m = meshes::icosphere(2);
  auto t = meshes::torus(12, 8, 2.5, 0.5);
  const std::size_t base = m.points.size();
  for (auto p : t.points) m.points.push_back(p);
  for (auto f : t.faces) {
    for (auto& i : f) i += base;
    m.faces.push_back(f);
  }
  return m;
}

// The box test is conservative: the BVH sees every hit of the array scan. Asserted in
// every kernel for any-hit and counts, and for the first hit (same t and triangle).
TYPED_TEST(SceneQueries, BvhAnswersWhatTheScanAnswers) {
  const auto& k = this->k;
  using FT = typename TypeParam::FT;
  const auto tris = mesh_triangles(k, two_meshes());
  for (RayMethod m : {RayMethod::moller_trumbore, RayMethod::watertight, RayMethod::exact}) {
    const RayScene<TypeParam> scan(k, tris, {m, Traversal::scan}), bvh(k, tris, {m, Traversal::bvh});
    Rng rng(21);
    const int n = std::is_same_v<TypeParam, ExactKernel> ? 25 : 300;
    for (int i = 0; i < n; ++i) {
      auto c = [&] { return sightline::gen::uniform_coordinate(rng) * 4; };
      const Ray3<FT> ray{P(k, c(), c(), c()), V(k, c(), c(), c()), {}};
      const auto a = scan.first_hit(ray), b = bvh.first_hit(ray);
      ASSERT_EQ(a.hit, b.hit) << to_string(m) << " ray " << i;
      if (a.hit) {
        EXPECT_EQ(a.triangle, b.triangle);
        EXPECT_EQ(k.compare(a.t, b.t), Sign::zero);
      }
      EXPECT_EQ(scan.depth_complexity(ray), bvh.depth_complexity(ray));
      EXPECT_EQ(scan.depth_complexity(ray, Backfaces::ignore), bvh.depth_complexity(ray, Backfaces::ignore));
      const auto p = P(k, c(), c(), c()), q = P(k, c(), c(), c());
      EXPECT_EQ(scan.quantitative_invisibility(p, q), bvh.quantitative_invisibility(p, q));
      EXPECT_EQ(scan.visible(p, q, BumpPolicy::none, k.number(0.0)), bvh.visible(p, q, BumpPolicy::none, k.number(0.0)));
    }
  }
}

// A box crossed by a line through its interior: two crossings, one of them a backface.
TYPED_TEST(SceneQueries, DepthComplexityAndBackfaces) {
  const auto& k = this->k;
  using FT = typename TypeParam::FT;
  const RayScene<TypeParam> box(k, mesh_triangles(k, meshes::box({0, 0, 0}, {1, 1, 1})));
  const Ray3<FT> ray{P(k, -1, 0.25, 0.5), V(k, 1, 0.125, 0), {}};
  EXPECT_EQ(box.depth_complexity(ray), 2u);
  EXPECT_EQ(box.depth_complexity(ray, Backfaces::ignore), 1u);
  // From inside, only the exit (a backface).
  const Ray3<FT> inside{P(k, 0.5, 0.5, 0.5), V(k, 0, 0, 1), {}};
  EXPECT_EQ(box.depth_complexity(inside), 1u);
  EXPECT_EQ(box.depth_complexity(inside, Backfaces::ignore), 0u);
  // Through a corner (a vertex shared by three quads, six triangles) and along a face
  // diagonal direction that enters through an edge: still two with watertight.
  EXPECT_EQ(box.depth_complexity(Ray3<FT>{P(k, -1, -1, -1), V(k, 1, 1, 1), {}}), 2u);
  EXPECT_EQ(box.depth_complexity(Ray3<FT>{P(k, -1, 0.5, -1), V(k, 1, 0, 1), {}}), 2u);
  // A ray in the plane of the face z = 0 grazes the box: that face's triangles are not
  // counted (coplanar), and the side faces' bottom edges go to the side faces or not as the
  // tie-break's infinitesimal shift of the ray goes inside or outside: 0 or 2, never odd.
  for (RayMethod m : {RayMethod::watertight, RayMethod::exact}) {
    const RayScene<TypeParam> b(k, mesh_triangles(k, meshes::box({0, 0, 0}, {1, 1, 1})), {m});
    EXPECT_EQ(b.depth_complexity(Ray3<FT>{P(k, -1, 0.5, 0), V(k, 1, 0, 0), {}}) % 2, 0u) << to_string(m);
  }
  const auto first = box.first_hit(ray);
  ASSERT_TRUE(first.hit);
  EXPECT_EQ(k.compare(first.t, k.number(1.0)), Sign::zero);
  EXPECT_EQ(first.facing, Sign::negative);
  EXPECT_EQ(first.primitive, 4u);  // the face x = 0 (quad {0, 4, 6, 2})
}

// Nested boxes: a segment from the centre to far outside crosses both.
TYPED_TEST(SceneQueries, QuantitativeInvisibility) {
  const auto& k = this->k;
  auto outer = meshes::box({-2, -2, -2}, {2, 2, 2});
  const auto inner = meshes::box({-1, -1, -1}, {1, 1, 1});
  const std::size_t base = outer.points.size();
  for (auto p : inner.points) outer.points.push_back(p);
  for (auto f : inner.faces) {
    for (auto& i : f) i += base;
    outer.faces.push_back(f);
  }
  const RayScene<TypeParam> s(k, mesh_triangles(k, outer));
  EXPECT_EQ(s.quantitative_invisibility(P(k, 0.125, 0.25, 0), P(k, 5, 0.5, 0.25)), 2u);
  EXPECT_EQ(s.quantitative_invisibility(P(k, 0.125, 0.25, 0), P(k, 1.5, 0.5, 0.25)), 1u);
  EXPECT_EQ(s.quantitative_invisibility(P(k, 0.125, 0.25, 0), P(k, 0.5, 0.5, 0.25)), 0u);
  EXPECT_EQ(s.quantitative_invisibility(P(k, 0.125, 0.25, 0), P(k, 5, 0.5, 0.25), Backfaces::ignore), 0u);
  EXPECT_EQ(s.quantitative_invisibility(P(k, 5, 0.5, 0.25), P(k, 0.125, 0.25, 0), Backfaces::ignore), 2u);
  // An endpoint exactly on the outer surface does not count it (the segment is open).
  EXPECT_EQ(s.quantitative_invisibility(P(k, 0.125, 0.25, 0), P(k, 2, 0.5, 0.25)), 1u);
}

// V(P, Q) is about the open segment: endpoints on surfaces do not occlude themselves
// under exact constructions even without bumping; an occluder between them does.
TEST(Visibility, OpenSegmentUnderExactKernel) {
  const ExactKernel k;
  Scene<mpq_class> scene;
  scene.polygons.push_back({P(k, -4, -4, 0), P(k, 4, -4, 0), P(k, 4, 4, 0), P(k, -4, 4, 0)});  // floor z = 0
  scene.polygons.push_back({P(k, -1, -1, 2), P(k, 1, -1, 2), P(k, 1, 1, 2), P(k, -1, 1, 2)});  // occluder z = 2
  const RayScene<ExactKernel> s(k, scene);
  const auto eps = k.number(0.0);
  for (BumpPolicy policy : {BumpPolicy::none, BumpPolicy::error_bound}) {
    EXPECT_FALSE(s.visible(P(k, 0, 0, 0), P(k, 0, 0, 4), policy, eps)) << to_string(policy);
    EXPECT_TRUE(s.visible(P(k, 3, 3, 0), P(k, 3, 3, 4), policy, eps)) << to_string(policy);
    EXPECT_TRUE(s.visible(P(k, 0, 0, 0), P(k, 0, 0, 2), policy, eps)) << to_string(policy);  // Q on the occluder
    EXPECT_TRUE(s.occluded(P(k, 0, 0, 1), P(k, 0.5, 0.5, 3), policy, eps)) << to_string(policy);
  }
  // An offset larger than the gap jumps over the occluder: occluder-skipped by design.
  EXPECT_TRUE(s.visible(P(k, 0, 0, 1.75), P(k, 0, 0, 4), BumpPolicy::absolute, k.number(0.5)));
  EXPECT_FALSE(s.visible(P(k, 0, 0, 1.75), P(k, 0, 0, 4), BumpPolicy::absolute, k.number(0.125)));
}

TEST(Visibility, TypedErrors) {
  const DoubleKernel k;
  const RayScene<DoubleKernel> s(k, mesh_triangles(k, meshes::box({0, 0, 0}, {1, 1, 1})));
  try {
    s.visible(P(k, 2, 2, 2), P(k, 2, 2, 2), BumpPolicy::none, 0.0);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::degenerate);
  }
  try {
    s.first_hit(Ray3<double>{P(k, 2, 2, 2), V(k, 0, 0, 0), {}});
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::degenerate);
  }
  EXPECT_THROW(parse_ray_method("fast"), Error);
  EXPECT_THROW(parse_bump_policy("huge"), Error);
}

}  // namespace
}  // namespace sltest
