// The three ray/triangle methods on every kernel: hits, misses, the open ray, coplanar rays,
// exact t under exact kernels, and the tie-break on closed meshes (a ray through a shared
// edge or vertex hits exactly one triangle with `watertight` in every kernel and with
// `exact` under exact predicates; Möller–Trumbore double-hits even in exact arithmetic).
#include <gtest/gtest.h>

#include <sightline/fuzz/generators.hpp>
#include <sightline/geom/ray/ray_triangle.hpp>

#include "../../support/test_support.hpp"
#include "ray_test_support.hpp"

namespace sltest {
namespace {

constexpr RayMethod kMethods[] = {RayMethod::moller_trumbore, RayMethod::watertight, RayMethod::exact};

template <class K>
class RayTriangle : public ::testing::Test {
 protected:
  K k{};
};
using AllKernels = ::testing::Types<FloatKernel, DoubleKernel, FilteredKernel, ExactKernel, MpfrKernel>;
TYPED_TEST_SUITE(RayTriangle, AllKernels);

TYPED_TEST(RayTriangle, HitsMissesAndTheOpenRay) {
  const auto& k = this->k;
  using FT = typename TypeParam::FT;
  const Triangle3<FT> tri{P(k, 0, 0, 0), P(k, 1, 0, 0), P(k, 0, 1, 0)};
  for (RayMethod m : kMethods) {
    SCOPED_TRACE(std::string(to_string(m)));
    const auto down = V(k, 0, 0, -1);
    const auto h = ray_triangle(k, Ray3<FT>{P(k, 0.25, 0.25, 2), down, {}}, tri, {m});
    ASSERT_TRUE(h.hit);
    EXPECT_EQ(k.compare(h.t, k.number(2.0)), Sign::zero);  // every kernel holds these exactly
    EXPECT_EQ(h.facing, Sign::negative);                    // n = +z faces the ray: a front face
    EXPECT_EQ(ray_triangle(k, Ray3<FT>{P(k, 0.25, 0.25, -2), V(k, 0, 0, 1), {}}, tri, {m}).facing, Sign::positive);
    EXPECT_FALSE(ray_triangle(k, Ray3<FT>{P(k, 2, 2, 2), down, {}}, tri, {m}).hit);             // beside
    EXPECT_FALSE(ray_triangle(k, Ray3<FT>{P(k, 0.25, 0.25, -1), down, {}}, tri, {m}).hit);      // behind
    EXPECT_FALSE(ray_triangle(k, Ray3<FT>{P(k, 0.25, 0.25, 0), down, {}}, tri, {m}).hit);       // origin on it: t = 0
    EXPECT_FALSE(ray_triangle(k, Ray3<FT>{P(k, -1, 0.25, 0), V(k, 1, 0, 0), {}}, tri, {m}).hit);  // in its plane
    // Segments: open at both ends.
    EXPECT_TRUE(ray_triangle(k, segment_ray(P(k, 0.25, 0.25, 1), P(k, 0.25, 0.25, -1)), tri, {m}).hit);
    EXPECT_FALSE(ray_triangle(k, segment_ray(P(k, 0.25, 0.25, 1), P(k, 0.25, 0.25, 0)), tri, {m}).hit);
    EXPECT_FALSE(ray_triangle(k, segment_ray(P(k, 0.25, 0.25, 2), P(k, 0.25, 0.25, 1)), tri, {m}).hit);
  }
}

TYPED_TEST(RayTriangle, ZeroDirectionIsAnError) {
  const auto& k = this->k;
  using FT = typename TypeParam::FT;
  const Triangle3<FT> tri{P(k, 0, 0, 0), P(k, 1, 0, 0), P(k, 0, 1, 0)};
  for (RayMethod m : kMethods) {
    try {
      ray_triangle(k, Ray3<FT>{P(k, 0, 0, 1), V(k, 0, 0, 0), {}}, tri, {m});
      ADD_FAILURE() << "no error for a zero direction";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::degenerate);
    }
  }
}

// Under the exact kernel, watertight and exact agree with an independent Cramer's-rule
// reference on random rays: same hit, and t exactly equal.
TEST(RayTriangleExact, MethodsAgreeWithCramerReference) {
  const ExactKernel k;
  Rng rng(4);
  int hits = 0;
  for (int i = 0; i < 2000; ++i) {
    auto c = [&] { return static_cast<double>(rng.uniform_int(-64, 64)) / 16; };
    const Triangle3<mpq_class> tri{P(k, c(), c(), c()), P(k, c(), c(), c()), P(k, c(), c(), c())};
    const Ray3<mpq_class> ray{P(k, c(), c(), c()), V(k, c(), c(), c()), {}};
    if (sgn(ray.direction.x) == 0 && sgn(ray.direction.y) == 0 && sgn(ray.direction.z) == 0) continue;
    // o + t d = a + u (b - a) + v (c - a), solved by Cramer's rule.
    const auto e1 = tri.b - tri.a, e2 = tri.c - tri.a, s = ray.origin - tri.a;
    const Vector3<mpq_class> nd{-ray.direction.x, -ray.direction.y, -ray.direction.z};
    auto det3 = [](const Vector3<mpq_class>& a, const Vector3<mpq_class>& b, const Vector3<mpq_class>& cc) {
      return mpq_class(dot(a, cross(b, cc)));
    };
    const mpq_class D = det3(e1, e2, nd);
    if (sgn(D) == 0) continue;
    const mpq_class u = det3(s, e2, nd) / D, v = det3(e1, s, nd) / D, t = det3(e1, e2, s) / D;
    const bool strict = u > 0 && v > 0 && u + v < 1 && t > 0;
    const bool outside = u < 0 || v < 0 || u + v > 1 || t <= 0;
    for (RayMethod m : {RayMethod::watertight, RayMethod::exact}) {
      const auto h = ray_triangle(k, ray, tri, {m});
      if (strict) {
        ASSERT_TRUE(h.hit) << to_string(m) << " at case " << i;
        EXPECT_EQ(h.t, t) << to_string(m);
        EXPECT_EQ(h.b1, u) << to_string(m);
        EXPECT_EQ(h.b2, v) << to_string(m);
      }
      if (outside) {
        EXPECT_FALSE(h.hit) << to_string(m) << " at case " << i;
      }
    }
    hits += strict;
  }
  EXPECT_GT(hits, 50);
}

// Rays through every vertex and every edge midpoint of closed convex meshes, toward the
// interior, cross the surface exactly twice (in and out).
template <class K>
std::array<int, 3> closed_mesh_counts(const K& k, const meshes::Mesh& mesh, RayMethod m, int* rays) {
  using FT = typename K::FT;
  const RayScene<K> scene(k, mesh_triangles(k, mesh), {m, Traversal::bvh});
  std::array<double, 3> c{0, 0, 0};
  for (const auto& p : mesh.points)
    for (int i = 0; i < 3; ++i) c[i] += p[i] / static_cast<double>(mesh.points.size());
  std::vector<std::array<double, 3>> targets = mesh.points;
  for (const auto& f : mesh.faces)
    for (std::size_t i = 0; i < f.size(); ++i) {
      const auto& a = mesh.points[f[i]];
      const auto& b = mesh.points[f[(i + 1) % f.size()]];
      targets.push_back({(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2});  // exact in double
    }
  std::array<int, 3> counts{0, 0, 0};  // fewer than 2 (leak), exactly 2, more (double hit)
  Rng rng(7);
  for (const auto& x : targets)
    for (int j = 0; j < 2; ++j) {
      MeshRay r;
      if (!aim_through(x, c, rng, r)) continue;
      bool inexact = false;
      Ray3<FT> ray{{k.number(r.origin[0], &inexact), k.number(r.origin[1]), k.number(r.origin[2])},
                   {k.number(r.direction[0]), k.number(r.direction[1]), k.number(r.direction[2])},
                   {}};
      const std::size_t n = scene.depth_complexity(ray);
      ++counts[n < 2 ? 0 : (n == 2 ? 1 : 2)];
      ++*rays;
    }
  return counts;
}

std::vector<meshes::Mesh> convex_meshes() {
  std::vector<meshes::Mesh> v;
  for (int s : {-26, 0, 26}) {
    auto ico = meshes::icosphere(1);
    meshes::scale(ico, std::ldexp(1.0, s));
    v.push_back(ico);
    auto grid = meshes::icosphere(1);
    meshes::quantize(grid, 64);
    meshes::scale(grid, std::ldexp(1.0, s));
    v.push_back(grid);
    auto box = meshes::box({-1, -2, -3}, {3, 2, 1});
    meshes::scale(box, std::ldexp(1.0, s));
    v.push_back(box);
  }
  return v;
}

// watertight: exactly two crossings in every kernel (its edge signs are exact everywhere).
TYPED_TEST(RayTriangle, WatertightNeverLeaksOrDoubleHits) {
  int rays = 0;
  for (const auto& mesh : convex_meshes()) {
    const auto counts = closed_mesh_counts(this->k, mesh, RayMethod::watertight, &rays);
    EXPECT_EQ(counts[0], 0) << "edge leaks";
    EXPECT_EQ(counts[2], 0) << "double hits";
  }
  EXPECT_GT(rays, 700);
}

// exact: exactly two crossings under exact predicates.
TEST(RayTriangleExact, ExactMethodNeverLeaksOrDoubleHits) {
  int rays = 0;
  for (const auto& mesh : convex_meshes()) {
    const auto a = closed_mesh_counts(ExactKernel{}, mesh, RayMethod::exact, &rays);
    const auto b = closed_mesh_counts(FilteredKernel{}, mesh, RayMethod::exact, &rays);
    EXPECT_EQ(a[0] + a[2], 0);
    EXPECT_EQ(b[0] + b[2], 0);
  }
  EXPECT_GT(rays, 700);
}

// Möller–Trumbore's closed bounds count a shared vertex or edge more than once even in
// exact arithmetic (the erratum the tie-break fixes).
TEST(RayTriangleExact, MollerTrumboreDoubleHitsSharedFeaturesExactly) {
  int rays = 0;
  const auto counts = closed_mesh_counts(ExactKernel{}, convex_meshes()[0], RayMethod::moller_trumbore, &rays);
  EXPECT_EQ(counts[0], 0);
  EXPECT_GT(counts[2], 0);
}

// Finite input whose computation overflows (coordinates near 1e308 in double) has no answer:
// Error(non_finite_result) from every method, never non_finite (which names bad input).
TEST(RayTriangleOverflow, FiniteInputThatOverflowsIsANonFiniteResult) {
  const DoubleKernel k;
  const double M = 1.5e308;
  const Triangle3<double> tri{P(k, -M, -M, -M), P(k, M, -M, M), P(k, -M, M, M)};
  const Ray3<double> ray{P(k, M, M, -M), V(k, -M, -M, M), {}};
  for (RayMethod m : kMethods) {
    SCOPED_TRACE(std::string(to_string(m)));
    try {
      ray_triangle(k, ray, tri, {m});  // an answer is allowed; a wrong code is not
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::non_finite_result) << e.what();
    }
  }
  // The watertight method translates the vertices by the origin: M - (-M) overflows.
  SL_EXPECT_ERROR(ErrorCode::non_finite_result, ray_triangle(k, ray, tri, {RayMethod::watertight}));
}

// The filtered kernel's det2_sign is exact: it agrees with GMP on products that cancel.
TEST(Det2Sign, ExactInEveryKernel) {
  Rng rng(11);
  for (int i = 0; i < 20000; ++i) {
    const double a = sightline::gen::uniform_coordinate(rng), b = sightline::gen::uniform_coordinate(rng);
    const double c = sightline::gen::uniform_coordinate(rng);
    // ax by - ay bx with by = ay bx / ax rounded: nearly zero, often exactly zero in floats.
    const double ax = a, ay = b, bx = c;
    const double by = static_cast<double>(static_cast<float>(ay * bx / (ax == 0 ? 1 : ax)));
    const mpq_class exact = mpq_class(ax) * mpq_class(by) - mpq_class(ay) * mpq_class(bx);
    const Sign want = sgn(exact) > 0 ? Sign::positive : (sgn(exact) < 0 ? Sign::negative : Sign::zero);
    EXPECT_EQ(FloatKernel{}.det2_sign(float(ax), float(ay), float(bx), float(by)), want);
    EXPECT_EQ(DoubleKernel{}.det2_sign(ax, ay, bx, by), want);
    EXPECT_EQ(FilteredKernel{}.det2_sign(ax, ay, bx, by), want);
    EXPECT_EQ(ExactKernel{}.det2_sign(mpq_class(ax), mpq_class(ay), mpq_class(bx), mpq_class(by)), want);
    const MpfrKernel m(24);
    EXPECT_EQ(m.det2_sign(m.number(ax), m.number(ay), m.number(bx), m.number(by)), want);
  }
}

// orient3d_exact (the exact method's predicate) is exact in every kernel, the naive ones
// included, on coplanar and nearly coplanar float points where their orient3d is not.
TEST(Orient3dExact, ExactInEveryKernel) {
  Rng rng(12);
  int naive_double_wrong = 0;
  for (int i = 0; i < 6000; ++i) {
    const auto family = i % 2 ? sightline::gen::Family::degenerate : sightline::gen::Family::near_degenerate;
    const auto p = sightline::gen::points3(rng, family);
    const ExactKernel e;
    auto E = [&](int j) { return Point3<mpq_class>{mpq_class(p[j].x), mpq_class(p[j].y), mpq_class(p[j].z)}; };
    const Sign want = e.orient3d(E(0), E(1), E(2), E(3));
    auto F = [&](int j) { return Point3<float>{float(p[j].x), float(p[j].y), float(p[j].z)}; };
    auto D = [&](int j) { return Point3<double>{p[j].x, p[j].y, p[j].z}; };
    const MpfrKernel m(24);
    auto M = [&](int j) { return Point3<MpfrNumber>{m.number(p[j].x), m.number(p[j].y), m.number(p[j].z)}; };
    EXPECT_EQ(FloatKernel{}.orient3d_exact(F(0), F(1), F(2), F(3)), want);
    EXPECT_EQ(DoubleKernel{}.orient3d_exact(D(0), D(1), D(2), D(3)), want);
    EXPECT_EQ(FilteredKernel{}.orient3d_exact(D(0), D(1), D(2), D(3)), want);
    EXPECT_EQ(e.orient3d_exact(E(0), E(1), E(2), E(3)), want);
    EXPECT_EQ(m.orient3d_exact(M(0), M(1), M(2), M(3)), want);
    naive_double_wrong += DoubleKernel{}.orient3d(D(0), D(1), D(2), D(3)) != want;
  }
  EXPECT_GT(naive_double_wrong, 0);  // the inputs are hard: the naive predicate does fail
}

}  // namespace
}  // namespace sltest
