// fuzz/generators.hpp: every coordinate is a float, degenerate families are exactly
// degenerate, near-degenerate ones are close to it, and the draws are reproducible.
#include <gtest/gtest.h>

#include <sightline/fuzz/generators.hpp>
#include <sightline/geom/kernel/kernels.hpp>

namespace sightline {
namespace {

Point2<mpq_class> q2(const Point2<double>& p) { return {mpq_class(p.x), mpq_class(p.y)}; }
Point3<mpq_class> q3(const Point3<double>& p) { return {mpq_class(p.x), mpq_class(p.y), mpq_class(p.z)}; }

TEST(Generators, EveryCoordinateIsAFloat) {
  Rng rng(1);
  for (auto family : {gen::Family::random, gen::Family::degenerate, gen::Family::near_degenerate})
    for (int i = 0; i < 20000; ++i) {
      for (const auto& p : gen::points2(rng, family)) ASSERT_TRUE(gen::is_float(p.x) && gen::is_float(p.y));
      for (const auto& p : gen::points3(rng, family)) ASSERT_TRUE(gen::is_float(p.x) && gen::is_float(p.y) && gen::is_float(p.z));
    }
}

TEST(Generators, DegenerateIsExactlyDegenerate) {
  Rng rng(2);
  const ExactKernel exact;
  for (int i = 0; i < 20000; ++i) {
    const auto t = gen::collinear_2d(rng);
    ASSERT_EQ(exact.orient2d(q2(t[0]), q2(t[1]), q2(t[2])), Sign::zero);
    const auto c = gen::coplanar_3d(rng);
    ASSERT_EQ(exact.orient3d(q3(c[0]), q3(c[1]), q3(c[2]), q3(c[3])), Sign::zero);
  }
}

TEST(Generators, NearDegenerateIsMostlyNotDegenerateButClose) {
  Rng rng(3);
  const ExactKernel exact;
  int nonzero = 0;
  for (int i = 0; i < 20000; ++i) {
    const auto t = gen::nearly_collinear_2d(rng);
    nonzero += exact.orient2d(q2(t[0]), q2(t[1]), q2(t[2])) != Sign::zero;
  }
  EXPECT_GT(nonzero, 15000);  // a 1-4 ulp move leaves the line almost always
}

TEST(Generators, ScaledFamiliesSpanTheExponentRange) {
  Rng rng(4);
  int lo = 0, hi = 0;
  for (int i = 0; i < 20000; ++i) {
    const auto t = gen::points2(rng, gen::Family::degenerate);
    for (const auto& p : t)
      for (double c : {p.x, p.y})
        if (c != 0) lo = std::min(lo, std::ilogb(c)), hi = std::max(hi, std::ilogb(c));
  }
  EXPECT_LT(lo, -70);
  EXPECT_GT(hi, 70);
}

TEST(Generators, SameSeedSameCase) {
  Rng a = Rng::for_case(9, 1, 12345), b = Rng::for_case(9, 1, 12345), c = Rng::for_case(9, 1, 12346);
  const auto x = gen::points3(a, gen::Family::near_degenerate), y = gen::points3(b, gen::Family::near_degenerate);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(x[i].x == y[i].x && x[i].y == y[i].y && x[i].z == y[i].z);
  EXPECT_NE(a(), c());
}

TEST(Generators, FloatUlpsMovesByUlps) {
  EXPECT_EQ(gen::float_ulps(1.0, 1), static_cast<double>(std::nextafter(1.0f, 2.0f)));
  EXPECT_EQ(gen::float_ulps(1.0, -2), static_cast<double>(std::nextafter(std::nextafter(1.0f, 0.0f), 0.0f)));
  EXPECT_EQ(gen::float_ulps(0.5, 0), 0.5);
}

}  // namespace
}  // namespace sightline

namespace sightline {
namespace {

Point3<mpq_class> q3x(const Point3<double>& p) { return {mpq_class(p.x), mpq_class(p.y), mpq_class(p.z)}; }

TEST(Generators, CoplanarTrianglesAndSharedEdges) {
  Rng rng(5);
  const ExactKernel exact;
  int near_off_plane = 0;
  for (int i = 0; i < 5000; ++i) {
    const auto t = gen::coplanar_triangles(rng, gen::Family::degenerate);
    for (const auto& p : t.b) ASSERT_EQ(exact.orient3d(q3x(t.a[0]), q3x(t.a[1]), q3x(t.a[2]), q3x(p)), Sign::zero);
    const auto e = gen::triangles_sharing_edge(rng, gen::Family::near_degenerate);
    ASSERT_TRUE(e.a[0].x == e.b[1].x && e.a[0].y == e.b[1].y && e.a[0].z == e.b[1].z);  // b = (q, p, s)
    ASSERT_TRUE(e.a[1].x == e.b[0].x && e.a[1].y == e.b[0].y && e.a[1].z == e.b[0].z);
    near_off_plane += exact.orient3d(q3x(e.a[0]), q3x(e.a[1]), q3x(e.a[2]), q3x(e.b[2])) != Sign::zero;
    for (const auto& p : {e.a[0], e.a[1], e.a[2], e.b[2]}) ASSERT_TRUE(gen::is_float(p.x) && gen::is_float(p.y) && gen::is_float(p.z));
  }
  EXPECT_GT(near_off_plane, 0);
}

// The exact ray passes through its target: target - origin is a positive multiple of the
// direction, and the target is a vertex or lies on an edge of the triangle.
TEST(Generators, RaysPassExactlyThroughVerticesAndEdges) {
  Rng rng(6);
  const ExactKernel exact;
  for (bool edge : {false, true})
    for (int i = 0; i < 5000; ++i) {
      const auto r = gen::ray_through_feature(rng, edge);
      const Point3<mpq_class> o = q3x(r.origin), x = q3x(r.target);
      const Vector3<mpq_class> d{mpq_class(r.direction.x), mpq_class(r.direction.y), mpq_class(r.direction.z)};
      const Vector3<mpq_class> ox{x.x - o.x, x.y - o.y, x.z - o.z};
      // Parallel: every 2x2 minor of (ox, d) vanishes; same direction: positive dot product.
      ASSERT_EQ(ox.x * d.y - ox.y * d.x, 0);
      ASSERT_EQ(ox.y * d.z - ox.z * d.y, 0);
      ASSERT_EQ(ox.x * d.z - ox.z * d.x, 0);
      ASSERT_EQ(exact.dot_sign(ox, d), Sign::positive);
      for (const auto& p : {r.origin, r.target}) ASSERT_TRUE(gen::is_float(p.x) && gen::is_float(p.y) && gen::is_float(p.z));
      bool on_feature = false;
      for (int k = 0; k < 3; ++k) {
        const auto a = q3x(r.triangle[k]), b = q3x(r.triangle[(k + 1) % 3]);
        if (!edge) on_feature = on_feature || (a.x == x.x && a.y == x.y && a.z == x.z);
        else on_feature = on_feature || (2 * x.x == a.x + b.x && 2 * x.y == a.y + b.y && 2 * x.z == a.z + b.z);
      }
      ASSERT_TRUE(on_feature);
    }
}

}  // namespace
}  // namespace sightline
