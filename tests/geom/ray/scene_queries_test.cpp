// Scene queries: the BVH answers what the array scan answers (first hit, any hit, counts),
// depth complexity and quantitative invisibility with both backface policies, V(P, Q) on the
// open segment, and typed errors; the implicit kernel's first hit equals the exact kernel's.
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

// --- the implicit kernel's first hit ---------------------------------------------------------
// Judged by a reference of this test: every triangle tested by the exact kernel's watertight
// ray/triangle test (not the scene's body), the nearest by t with ties to the lower index,
// t recomputed here from the plane (n . (a - o) / n . d, rationals) and the point o + t d.
struct ReferenceHit {
  bool hit = false;
  std::size_t triangle = 0;
  mpq_class t;
};
ReferenceHit reference_first_hit(const std::vector<SceneTriangle<double>>& tris, const MeshRay& r) {
  const ExactKernel e;
  const Ray3<mpq_class> ray{P(e, r.origin[0], r.origin[1], r.origin[2]), V(e, r.direction[0], r.direction[1], r.direction[2]), {}};
  ReferenceHit best;
  for (std::size_t i = 0; i < tris.size(); ++i) {
    const auto& t = tris[i].triangle;
    const Triangle3<mpq_class> q{P(e, t.a.x, t.a.y, t.a.z), P(e, t.b.x, t.b.y, t.b.z), P(e, t.c.x, t.c.y, t.c.z)};
    if (!ray_triangle(e, ray, q, {RayMethod::watertight}).hit) continue;
    const Vector3<mpq_class> n = cross(q.b - q.a, q.c - q.a);
    const mpq_class tt = dot(q.a - ray.origin, n) / dot(ray.direction, n);
    if (!best.hit || tt < best.t) best = {true, i, tt};
  }
  return best;
}

RayScene<ImplicitKernel> scan_of(const ImplicitKernel& k, const std::vector<SceneTriangle<double>>& tris) {
  return RayScene<ImplicitKernel>(k, tris, {RayMethod::watertight, Traversal::scan});
}

// Whether x is the double nearest to q (no neighbour nearer).
bool nearest_double(double x, const mpq_class& q) {
  const mpq_class d = abs(mpq_class(x) - q);
  return d <= abs(mpq_class(std::nextafter(x, INFINITY)) - q) && d <= abs(mpq_class(std::nextafter(x, -INFINITY)) - q);
}

// One ray: the implicit kernel's scan and BVH against the reference and the exact kernel's
// scene (t, point and normal equal as rationals, the same triangle and facing).
void expect_implicit_first_hit(const std::vector<SceneTriangle<double>>& tris, const RayScene<ImplicitKernel>& scan,
                               const RayScene<ImplicitKernel>& bvh, const RayScene<ExactKernel>& exact, const MeshRay& r) {
  const ImplicitKernel k;
  const ExactKernel e;
  const Ray3<double> ray{P(k, r.origin[0], r.origin[1], r.origin[2]), V(k, r.direction[0], r.direction[1], r.direction[2]), {}};
  const Ray3<mpq_class> eray{P(e, r.origin[0], r.origin[1], r.origin[2]), V(e, r.direction[0], r.direction[1], r.direction[2]), {}};
  const ReferenceHit ref = reference_first_hit(tris, r);
  const auto x = exact.first_hit(eray);
  for (const auto* s : {&scan, &bvh}) {
    const auto h = s->first_hit(ray);
    ASSERT_EQ(h.hit, ref.hit);
    ASSERT_EQ(h.hit, x.hit);
    if (!h.hit) continue;
    EXPECT_EQ(h.triangle, ref.triangle);
    EXPECT_EQ(h.triangle, x.triangle);
    EXPECT_EQ(k.to_rational(h.t), ref.t);
    EXPECT_EQ(k.to_rational(h.t), x.t);
    EXPECT_EQ(k.to_rational(h.point.x), ref.t * r.direction[0] + r.origin[0]);
    EXPECT_EQ(k.to_rational(h.point.y), ref.t * r.direction[1] + r.origin[1]);
    EXPECT_EQ(k.to_rational(h.point.z), ref.t * r.direction[2] + r.origin[2]);
    EXPECT_EQ(k.to_rational(h.normal.x), x.normal.x);
    EXPECT_EQ(k.to_rational(h.normal.y), x.normal.y);
    EXPECT_EQ(k.to_rational(h.normal.z), x.normal.z);
    EXPECT_EQ(k.to_rational(h.error.x), 0);
    EXPECT_EQ(h.facing, x.facing);
    EXPECT_TRUE(nearest_double(k.to_double(h.t), ref.t));
    EXPECT_TRUE(nearest_double(k.to_double(h.point.y), ref.t * r.direction[1] + r.origin[1]));
  }
}

// Rays exactly through the vertices and edge midpoints of closed meshes (zero edge signs,
// the top-left rule), random rays, and rays a few ulps off an edge.
TEST(ImplicitFirstHit, EqualsExactOnMeshes) {
  const ImplicitKernel k;
  const ExactKernel e;
  // Each mesh with a point inside it to aim at (the tube's middle for the torus).
  const std::vector<std::pair<meshes::Mesh, std::array<double, 3>>> cases = {
      {two_meshes(), {0.0625, 0.125, 0.03125}}, {meshes::box({0, 0, 0}, {1, 1, 1}), {0.5, 0.375, 0.625}}, {meshes::torus(8, 6, 1.0, 0.375), {1, 0, 0}}};
  for (const auto& [m, centre] : cases) {
    const auto tris = mesh_triangles(k, m);
    const RayScene<ImplicitKernel> scan(k, tris, {RayMethod::watertight, Traversal::scan}), bvh(k, tris, {RayMethod::watertight, Traversal::bvh});
    const RayScene<ExactKernel> exact(e, mesh_triangles(e, m), {RayMethod::watertight, Traversal::scan});
    Rng rng(31);
    int hits = 0, aimed = 0;
    for (std::size_t f = 0; f < m.faces.size(); f += std::max<std::size_t>(1, m.faces.size() / 60)) {
      const auto& face = m.faces[f];
      for (std::size_t j = 0; j < face.size(); ++j) {
        const auto& a = m.points[face[j]];
        const auto& b = m.points[face[(j + 1) % face.size()]];
        const std::array<double, 3> mid{(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2};
        for (const auto& x : {a, mid, std::array<double, 3>{std::nextafter(mid[0], INFINITY), mid[1], mid[2]}}) {
          MeshRay r;
          if (!aim_through(x, centre, rng, r)) continue;
          expect_implicit_first_hit(tris, scan, bvh, exact, r);
          hits += reference_first_hit(tris, r).hit;
          ++aimed;
        }
      }
    }
    for (int i = 0; i < 40; ++i) {
      auto c = [&] { return sightline::gen::uniform_coordinate(rng) * 4; };
      expect_implicit_first_hit(tris, scan, bvh, exact, MeshRay{{c(), c(), c()}, {c(), c(), c()}});
    }
    EXPECT_GT(2 * hits, aimed) << m.faces.size() << " faces";
    EXPECT_GT(aimed, 15);
  }
}

// Hand-made ties: coplanar overlapping triangles (equal t, the lower index whichever comes
// first), two planes crossing on the ray (equal t at a point of both), the second of two
// parallel planes 2^-52 nearer, a ray along a plane, a ray through a vertex shared by a fan.
TEST(ImplicitFirstHit, TiesAndNearTies) {
  const ImplicitKernel k;
  const ExactKernel e;
  auto tri = [](std::array<double, 9> v, std::size_t poly) {
    return SceneTriangle<double>{{{v[0], v[1], v[2]}, {v[3], v[4], v[5]}, {v[6], v[7], v[8]}}, poly};
  };
  const double below = std::nextafter(1.0, 0.0);
  const std::vector<std::vector<SceneTriangle<double>>> scenes = {
      {tri({-1, -1, 0, 3, -1, 0, -1, 3, 0}, 0), tri({0, 0, 0, 4, 0, 0, 0, 4, 0}, 1)},
      {tri({0, 0, 0, 4, 0, 0, 0, 4, 0}, 0), tri({-1, -1, 0, 3, -1, 0, -1, 3, 0}, 1)},
      {tri({-2, -2, -1, 2, -2, -1, 0, 2, 3}, 0), tri({-2, -2, 1, 2, -2, 1, 0, 2, 1}, 1)},
      {tri({-2, -2, 1, 2, -2, 1, 0, 2, 1}, 0), tri({-2, -2, below, 2, -2, below, 0, 2, below}, 1)},
      {tri({0, 0, 1, 1, 0, 1, 0, 1, 1}, 0), tri({0, 0, 1, 0, 1, 1, -1, 0, 1}, 1), tri({0, 0, 1, -1, 0, 1, 0, -1, 1}, 2),
       tri({0, 0, 1, 0, -1, 1, 1, 0, 1}, 3)},
  };
  const std::vector<MeshRay> rays = {{{0.5, 0.5, 2}, {0, 0, -1}},     {{0, 0, 0}, {0, 0, 1}},       {{0, 0x1p-60, 0}, {0, 0, 1}},
                                     {{0, -0x1p-60, 0}, {0, 0, 1}},   {{0, 0, -3}, {0, 0, 3}},      {{0, 0, 2}, {0x1p-40, 0x1p-41, -1}},
                                     {{0, 0.25, 1}, {1, 0, 0}},       {{-3, -3, -3}, {1, 1, 1}}};
  std::array<int, 2> seen{0, 0};
  for (const auto& tris : scenes) {
    std::vector<SceneTriangle<mpq_class>> etris;
    for (const auto& t : tris)
      etris.push_back({{P(e, t.triangle.a.x, t.triangle.a.y, t.triangle.a.z), P(e, t.triangle.b.x, t.triangle.b.y, t.triangle.b.z),
                        P(e, t.triangle.c.x, t.triangle.c.y, t.triangle.c.z)},
                       t.polygon});
    const RayScene<ImplicitKernel> scan(k, tris, {RayMethod::watertight, Traversal::scan}), bvh(k, tris, {RayMethod::watertight, Traversal::bvh});
    const RayScene<ExactKernel> exact(e, etris, {RayMethod::watertight, Traversal::scan});
    for (const auto& r : rays) {
      expect_implicit_first_hit(tris, scan, bvh, exact, r);
      const ReferenceHit ref = reference_first_hit(tris, r);
      if (ref.hit) ++seen[ref.triangle == 0 ? 0 : 1];
    }
  }
  EXPECT_GT(seen[0], 3);
  EXPECT_GT(seen[1], 3);
  // Ties resolved as the test expects, not only as exact does.
  EXPECT_EQ(scan_of(k, scenes[0]).first_hit(Ray3<double>{{0.5, 0.5, 2}, {0, 0, -1}, {}}).triangle, 0u);
  EXPECT_EQ(scan_of(k, scenes[2]).first_hit(Ray3<double>{{0, 0, 0}, {0, 0, 1}, {}}).triangle, 0u);
  EXPECT_EQ(scan_of(k, scenes[2]).first_hit(Ray3<double>{{0, -0x1p-60, 0}, {0, 0, 1}, {}}).triangle, 0u);
  EXPECT_EQ(scan_of(k, scenes[2]).first_hit(Ray3<double>{{0, 0x1p-60, 0}, {0, 0, 1}, {}}).triangle, 1u);
  EXPECT_EQ(scan_of(k, scenes[3]).first_hit(Ray3<double>{{0, 0, 0}, {0, 0, 1}, {}}).triangle, 1u);
}

// Under implicit: the watertight method and rays only (bad_argument otherwise).
TEST(ImplicitFirstHit, RefusesOtherMethodsAndSegments) {
  const ImplicitKernel k;
  const auto tris = mesh_triangles(k, meshes::box({0, 0, 0}, {1, 1, 1}));
  for (RayMethod m : {RayMethod::exact, RayMethod::moller_trumbore}) {
    const RayScene<ImplicitKernel> s(k, tris, {m, Traversal::bvh});
    try {
      s.first_hit(Ray3<double>{{2, 2, 2}, {-1, -1, -1}, {}});
      ADD_FAILURE();
    } catch (const Error& err) {
      EXPECT_EQ(err.code(), ErrorCode::bad_argument);
    }
  }
  const RayScene<ImplicitKernel> s(k, tris);
  EXPECT_THROW(s.first_hit(segment_ray(Point3<double>{2, 2, 2}, Point3<double>{0.5, 0.5, 0.5})), Error);
}

}  // namespace
}  // namespace sltest
