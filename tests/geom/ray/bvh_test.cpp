// geom/ray/bvh.hpp: the BVH's first hit equals a brute-force exact scan's, on every
// generated leak family (rays through random face points, vertices and edge midpoints of
// closed meshes at scales 2^-26..2^26, fuzz/ray_cases.hpp), in the filtered and the exact
// kernels: the same hit or miss, and the chosen triangle's plane meets the exact line at the
// exact first hit's t (triangles around a shared vertex or edge meet it at the same t). The
// reference is the exact method over every triangle (Traversal::scan), independent of the
// BVH. The BVH is also checked against its own kernel's scan (same triangle, same t), and
// on scenes whose boxes the rays graze: rays exactly along box faces and edges of an
// axis-aligned mesh, which a box test without its error bound skips, and on rays from far
// away exactly through vertices and edge midpoints, where the leaf filter's bound is what
// keeps the hit triangles (its eps part divided by 2^30, or its kernel term dropped, makes
// LeafFilterKeepsTheHitsOfFarRays fail: checked by mutation).
#include <gtest/gtest.h>

#include "ray_test_support.hpp"

#include <sightline/fuzz/ray_cases.hpp>

namespace sltest {
namespace {

// The exact parameter at which triangle t's plane meets the case's exact line.
template <class FT>
mpq_class exact_t(const Triangle3<FT>& t, const double* c) {
  const auto q = [](const Point3<FT>& p) { return Point3<mpq_class>{mpq_class(p.x), mpq_class(p.y), mpq_class(p.z)}; };
  const Point3<mpq_class> a = q(t.a), b = q(t.b), cc = q(t.c), o{c[2], c[3], c[4]};
  const Vector3<mpq_class> d{c[5], c[6], c[7]};
  const auto n = cross(b - a, cc - a);
  const mpq_class dn = dot(d, n);
  if (sgn(dn) == 0) return -1;
  return mpq_class(dot(a - o, n) / dn);
}

template <class K>
Ray3<typename K::FT> case_ray(const K& k, const double* c) {
  return {{k.number(c[2]), k.number(c[3]), k.number(c[4])}, {k.number(c[5]), k.number(c[6]), k.number(c[7])}, {}};
}

// Counts of wrong first hits of k's BVH against the exact scan, and of disagreements with
// k's own scan, over n cases of each family.
template <class K>
std::array<int, 2> differential(const K& k, int n) {
  std::array<int, 2> wrong{0, 0};
  const ExactKernel e;
  for (int family = 0; family < 3; ++family) {
    Rng rng(1600 + static_cast<std::uint64_t>(family));
    double c[raycases::leak_case_size];
    for (int i = 0; i < n; ++i) {
      raycases::generate_leak(rng, family, c);
      const auto& bvh = raycases::leak_scene(k, c, RayMethod::watertight, Traversal::bvh);
      const auto& scan = raycases::leak_scene(k, c, RayMethod::watertight, Traversal::scan);
      const auto& ref = raycases::leak_scene(e, c, RayMethod::exact, Traversal::scan);
      const auto h = bvh.first_hit(case_ray(k, c)), s = scan.first_hit(case_ray(k, c));
      const auto r = ref.first_hit(case_ray(e, c));  // exact numbers: a different type from h's
      if (h.hit != s.hit || (h.hit && (h.triangle != s.triangle || k.compare(h.t, s.t) != Sign::zero))) ++wrong[1];
      if (h.hit != r.hit || (h.hit && exact_t(bvh.triangles()[h.triangle], c) != exact_t(ref.triangles()[r.triangle], c))) ++wrong[0];
    }
  }
  return wrong;
}

TEST(Bvh, FirstHitEqualsTheExactScanInFiltered) {
  const auto w = differential(FilteredKernel{}, 400);
  EXPECT_EQ(w[0], 0) << "wrong-first-hit against the exact scan";
  EXPECT_EQ(w[1], 0) << "BVH and scan differ";
}

TEST(Bvh, FirstHitEqualsTheExactScanInExact) {
  const auto w = differential(ExactKernel{}, 40);
  EXPECT_EQ(w[0], 0) << "wrong-first-hit against the exact scan";
  EXPECT_EQ(w[1], 0) << "BVH and scan differ";
}

// An axis-aligned grid of unit squares (two triangles each) in the plane z = 0 and a wall
// x = 0: rays from above, along the wall's plane and through grid lines and corners, graze
// the triangles' boxes (flat boxes, entered and left at the same t). Every kernel's BVH must
// find what its scan finds.
template <class K>
void grazing_rays(const K& k, int rays) {
  using FT = typename K::FT;
  std::vector<SceneTriangle<FT>> tris;
  for (int i = -4; i < 4; ++i)
    for (int j = -4; j < 4; ++j) {
      const auto a = P(k, i, j, 0), b = P(k, i + 1, j, 0), c = P(k, i + 1, j + 1, 0), d = P(k, i, j + 1, 0);
      tris.push_back({{a, b, c}, tris.size()});
      tris.push_back({{a, c, d}, tris.size()});
      tris.push_back({{P(k, 0, i, j + 5), P(k, 0, i + 1, j + 5), P(k, 0, i + 1, j + 6)}, tris.size()});
    }
  const RayScene<K> bvh(k, tris, {RayMethod::watertight, Traversal::bvh}), scan(k, tris, {RayMethod::watertight, Traversal::scan});
  Rng rng(3);
  int hits = 0;
  for (int n = 0; n < rays; ++n) {
    // A target on a grid line or corner, an origin above it at a small-integer offset.
    const double x = static_cast<double>(rng.uniform_int(-4, 4)), y = static_cast<double>(rng.uniform_int(-8, 8)) / 2;
    const double dx = static_cast<double>(rng.uniform_int(-5, 5)), dy = static_cast<double>(rng.uniform_int(-5, 5)),
                 dz = static_cast<double>(rng.uniform_int(1, 7));
    const double s = std::ldexp(1.0, static_cast<int>(rng.uniform_int(-3, 3)));
    const Ray3<FT> ray{P(k, x + dx * s, y + dy * s, dz * s), V(k, -dx, -dy, -dz), {}};
    const Ray3<FT> along{P(k, 0, y, 12), V(k, 0, dy, -dz), {}};  // in the wall's plane
    for (const auto& r : {ray, along}) {
      const auto a = scan.first_hit(r), b = bvh.first_hit(r);
      ASSERT_EQ(a.hit, b.hit) << "ray " << n;
      if (a.hit) {
        ++hits;
        EXPECT_EQ(a.triangle, b.triangle);
        EXPECT_EQ(k.compare(a.t, b.t), Sign::zero);
      }
      EXPECT_EQ(scan.depth_complexity(r), bvh.depth_complexity(r));
    }
  }
  EXPECT_GT(hits, rays * 2 / 3);
}

TEST(Bvh, GrazingRaysFindWhatTheScanFinds) {
  grazing_rays(FloatKernel{}, 3000);
  grazing_rays(DoubleKernel{}, 3000);
  grazing_rays(FilteredKernel{}, 3000);
  grazing_rays(ExactKernel{}, 300);
}

// Rays from far away (origins about 2^10 from a sphere of 1280 triangles about 2^-4 wide)
// exactly through its vertices and edge midpoints, the origins off the double grid where
// the kernel can hold them (exact: 1/3 added to each coordinate). The leaf filter's
// sheared coordinates then differ from the kernel's by about u times the origin's distance,
// far more than the rounding of its edge products (the g m^2 term): only the eps part of
// its bound keeps the triangles whose edge the ray passes through. The BVH must give its
// own kernel's scan's first hit (the filter may drop only what the kernel's test misses).
template <class K>
int far_ray_differences(const K& k, int rays) {
  using FT = typename K::FT;
  const auto m = meshes::icosphere(3);
  const auto tris = mesh_triangles(k, m);
  const RayScene<K> bvh(k, tris, {RayMethod::watertight, Traversal::bvh}), scan(k, tris, {RayMethod::watertight, Traversal::scan});
  Rng rng(17);
  const FT third = FT(k.one() / k.number(3.0));
  int differ = 0, hits = 0;
  for (int n = 0; n < rays; ++n) {
    const auto& f = m.faces[static_cast<std::size_t>(rng.uniform_int(0, static_cast<std::int64_t>(m.faces.size()) - 1))];
    const std::size_t j = static_cast<std::size_t>(rng.uniform_int(0, static_cast<std::int64_t>(f.size()) - 1));
    const auto& a = m.points[f[j]];
    const auto& b = m.points[f[(j + 1) % f.size()]];
    const Point3<FT> pa = P(k, a[0], a[1], a[2]), pb = P(k, b[0], b[1], b[2]);
    const Point3<FT> x = n % 2 ? pa : Point3<FT>{FT((pa.x + pb.x) / k.number(2.0)), FT((pa.y + pb.y) / k.number(2.0)),
                                                 FT((pa.z + pb.z) / k.number(2.0))};
    auto far = [&] { return FT(k.number(static_cast<double>(rng.uniform_int(-1024, 1024))) + third); };
    const Point3<FT> o{far(), far(), FT(far() + k.number(2048.0))};
    const Ray3<FT> ray{o, x - o, {}};
    const auto s = scan.first_hit(ray), h = bvh.first_hit(ray);
    hits += s.hit;
    if (h.hit != s.hit || (h.hit && (h.triangle != s.triangle || k.compare(h.t, s.t) != Sign::zero))) ++differ;
  }
  EXPECT_GT(hits, rays * 9 / 10);
  return differ;
}

TEST(Bvh, LeafFilterKeepsTheHitsOfFarRays) {
  EXPECT_EQ(far_ray_differences(FloatKernel{}, 3000), 0) << "float";
  EXPECT_EQ(far_ray_differences(FilteredKernel{}, 3000), 0) << "filtered";
  EXPECT_EQ(far_ray_differences(ExactKernel{}, 200), 0) << "exact";
}

}  // namespace
}  // namespace sltest
