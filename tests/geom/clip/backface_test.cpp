// geom/clip/backface.hpp: front / back / contour decided exactly and independently of the
// vertex under exact and filtered kernels; input validation; implicit equals exact.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include <sightline/fuzz/generators.hpp>
#include <sightline/geom/clip/backface.hpp>
#include <sightline/geom/kernel/kernels.hpp>

namespace {

using namespace sightline;
using Q = mpq_class;
using P3 = Point3<Q>;

TEST(Backface, Basic) {
  ExactKernel k;
  const std::vector<P3> tri{{Q(0), Q(0), Q(0)}, {Q(1), Q(0), Q(0)}, {Q(0), Q(1), Q(0)}};
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(backface(k, tri, {Q(0), Q(0), Q(5)}, i), Facing::front);
    EXPECT_EQ(backface(k, tri, {Q(7), Q(-3), Q(-5)}, i), Facing::back);
    EXPECT_EQ(backface(k, tri, {Q(7), Q(-3), Q(0)}, i), Facing::contour);
  }
  EXPECT_THROW(backface(k, tri, {Q(0), Q(0), Q(1)}, 3), Error);
}

// A non-convex (L-shaped) polygon seen from an eye that makes the fan about the reflex
// vertex mix signs: the constructed sum still gives the same answer for every vertex.
TEST(Backface, NonConvexEveryVertex) {
  ExactKernel k;
  const std::vector<P3> l{{Q(0), Q(0), Q(0)}, {Q(4), Q(0), Q(0)}, {Q(4), Q(1), Q(0)}, {Q(1), Q(1), Q(0)}, {Q(1), Q(4), Q(0)}, {Q(0), Q(4), Q(0)}};
  for (const P3& eye : {P3{Q(3), Q(3), Q(1)}, P3{Q(3), Q(3), Q(-1, 9)}, P3{Q(-2), Q(9), Q(0)}})
    for (std::size_t i = 1; i < l.size(); ++i) EXPECT_EQ(backface(k, l, eye, i), backface(k, l, eye, 0));
  EXPECT_EQ(backface(k, l, {Q(3), Q(3), Q(1)}, 3), Facing::front);
}

TEST(Backface, Validation) {
  ExactKernel k;
  EXPECT_THROW(check_planar_polygon(k, {{Q(0), Q(0), Q(0)}, {Q(1), Q(0), Q(0)}}), Error);
  EXPECT_THROW(check_planar_polygon(k, {{Q(0), Q(0), Q(0)}, {Q(1), Q(1), Q(1)}, {Q(2), Q(2), Q(2)}}), Error);
  EXPECT_THROW(check_planar_polygon(k, {{Q(0), Q(0), Q(0)}, {Q(1), Q(0), Q(0)}, {Q(1), Q(1), Q(0)}, {Q(0), Q(1), Q(1)}}), Error);
  EXPECT_NO_THROW(check_planar_polygon(k, {{Q(0), Q(0), Q(0)}, {Q(1), Q(0), Q(0)}, {Q(1), Q(1), Q(0)}, {Q(0), Q(1), Q(0)}}));
}

// Coplanar quads on float grids at many scales, eyes on and near the plane: exact and
// filtered answer the same for every vertex.
TEST(Backface, FilteredIsVertexIndependent) {
  ExactKernel e;
  FilteredKernel f;
  Rng rng(33);
  int contours = 0;
  for (int iter = 0; iter < 400; ++iter) {
    const auto pts = gen::coplanar_triangles(rng, gen::Family::degenerate);  // six coplanar points
    // A convex quad: a triangle and a fourth point, in the order that keeps it planar.
    std::vector<Point3<double>> quad{pts.a[0], pts.a[1], pts.a[2]};
    const Point3<double> eye = iter % 2 ? pts.b[0] : Point3<double>{pts.b[0].x, pts.b[0].y, gen::float_ulps(pts.b[0].z, 1)};
    std::vector<P3> qe;
    std::vector<Point3<double>> qf;
    for (const auto& p : quad) qe.push_back({Q(p.x), Q(p.y), Q(p.z)}), qf.push_back(p);
    try {
      check_planar_polygon(e, qe);
    } catch (const Error&) {
      continue;  // collinear draw
    }
    const P3 ee{Q(eye.x), Q(eye.y), Q(eye.z)};
    const Facing ref = backface(e, qe, ee, 0);
    contours += ref == Facing::contour;
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_EQ(backface(e, qe, ee, i), ref);
      EXPECT_EQ(backface(f, qf, eye, i), ref);
    }
  }
  EXPECT_GT(contours, 50);
}

}  // namespace

// Under implicit every decision equals the exact kernel's, the mixed fan's Newell sum
// included (evaluated in rationals, DecisionOf). The first polygon is a case where the
// rounded sum of `filtered` gives the wrong side (docs/failure-modes.md); the random
// non-convex quads are seen from eyes a few ulps off their plane.
TEST(Backface, ImplicitEqualsExact) {
  const ExactKernel e;
  const ImplicitKernel k;
  auto check = [&](const std::vector<Point3<double>>& p, const Point3<double>& eye) {
    std::vector<P3> q;
    for (const auto& v : p) q.push_back({Q(v.x), Q(v.y), Q(v.z)});
    int differs = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      EXPECT_EQ(backface(k, p, eye, i), backface(e, q, {Q(eye.x), Q(eye.y), Q(eye.z)}, i));
      differs += backface(FilteredKernel{}, p, eye, i) != backface(e, q, {Q(eye.x), Q(eye.y), Q(eye.z)}, i);
    }
    return differs;
  };
  const std::vector<Point3<double>> wrong_in_filtered{
      {-0x1.dp+50, -0x1.ep+50, 0x1.d5p+50}, {0x1.dp+5, -0x1.ep+5, -0x1.52p+4}, {0x1.1p-9, 0x1.4p-9, -0x1.1fp-9}, {-0x1.2p-2, -0x1.5p-2, 0x1.2fp-2}};
  EXPECT_GT(check(wrong_in_filtered, {0, 0, -1}), 0);
  EXPECT_EQ(backface(ImplicitKernel{}, wrong_in_filtered, {0, 0, -1}, 0), Facing::back);
  Rng rng(5);
  int mixed = 0;
  for (int iter = 0; iter < 400; ++iter) {
    // z = ax + by + c through an L-ish quad: (0,0), (4,0), (1,1), (0,4) is non-convex at (1,1).
    const double a = double(rng.uniform_int(-9, 9)) / 8, b = double(rng.uniform_int(-9, 9)) / 8, c = double(rng.uniform_int(-9, 9));
    const double s = std::ldexp(1.0, static_cast<int>(rng.uniform_int(-20, 20)));
    std::vector<Point3<double>> p;
    for (const auto& xy : std::vector<std::pair<double, double>>{{0, 0}, {4, 0}, {1, 1}, {0, 4}})
      p.push_back({xy.first * s, xy.second * s, (a * xy.first + b * xy.second + c) * s});
    const double ex = double(rng.uniform_int(-8, 8)) * s, ey = double(rng.uniform_int(-8, 8)) * s;
    Point3<double> eye{ex, ey, (a * ex / s + b * ey / s + c) * s};
    eye.z = gen::float_ulps(eye.z, static_cast<int>(rng.uniform_int(-3, 3)));
    check(p, eye);
    // The fan about vertex 1 mixes signs (the reflex vertex 2 is in it) when the eye is off the plane.
    const FilteredKernel f;
    mixed += to_int(f.orient3d(p[1], p[2], p[3], eye)) * to_int(f.orient3d(p[1], p[3], p[0], eye)) < 0;
  }
  EXPECT_GT(mixed, 100);
}
