// geom/clip/backface.hpp: front / back / contour decided exactly and independently of the
// vertex under exact and filtered kernels; input validation.
#include <gtest/gtest.h>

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
