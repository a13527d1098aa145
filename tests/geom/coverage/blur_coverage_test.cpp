// geom/coverage/blur_coverage.hpp under the exact kernel:
//  - the projection from a lens point agrees with an exact ray oracle written here (the ray
//    from the lens point through the in-focus point, solved by Cramer's rule against the
//    triangle's plane, inside by barycentric signs) at random points and times;
//  - a triangle on the plane in focus is not blurred by any aperture;
//  - a pinhole (one lens point at the centre, no motion) gives the independent Green's
//    integral of the test's own projection;
//  - over the whole picture, the blurred coverages sum to the mean projected area
//    (the test's own shoelace), with defocus and motion together;
//  - stochastic sampling (one exact ray per random pixel point, lens point and time) is
//    measured against the reference (printed; asserted only for sanity).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include <sightline/fuzz/rng.hpp>
#include <sightline/geom/coverage/blur_coverage.hpp>
#include <sightline/geom/kernel/kernels.hpp>

#include "coverage_test_support.hpp"

namespace {

using namespace sightline;
using Q = mpq_class;
using P2 = Point2<Q>;
using P3 = Point3<Q>;
using covtest::frac;
using covtest::reference_signed;

Q rnd(Rng& rng, long lo, long hi, long den) { return frac(rng.uniform_int(lo * den, hi * den), den); }

// A triangle in front of the lens (z in [4, 12]) moving by up to 3 pixels.
MovingTriangle<Q> random_triangle(Rng& rng) {
  MovingTriangle<Q> t;
  for (int i = 0; i < 3; ++i) {
    t.at_open[i] = {rnd(rng, 0, 10, 64), rnd(rng, 0, 10, 64), rnd(rng, 4, 12, 16)};
    t.at_close[i] = {t.at_open[i].x + rnd(rng, -3, 3, 16), t.at_open[i].y + rnd(rng, -3, 3, 16), t.at_open[i].z + rnd(rng, -1, 1, 16)};
  }
  return t;
}

P3 at_time(const MovingTriangle<Q>& t, int i, const Q& s) {
  const P3 &a = t.at_open[i], &b = t.at_close[i];
  return {a.x + s * (b.x - a.x), a.y + s * (b.y - a.y), a.z + s * (b.z - a.z)};
}

Q det3(const std::array<Q, 9>& m) {
  return m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) + m[2] * (m[3] * m[7] - m[4] * m[6]);
}

// The oracle: sign of whether the ray L + u (F − L), u > 0, meets the triangle (a, b, c):
// solve L + u D = a + v (b − a) + w (c − a) by Cramer's rule; +1 strictly inside, −1
// strictly outside (or behind), 0 on the boundary.
int ray_hits(const P3& l, const P3& f, const P3& a, const P3& b, const P3& c) {
  const Q dx = f.x - l.x, dy = f.y - l.y, dz = f.z - l.z;
  const Q e1x = b.x - a.x, e1y = b.y - a.y, e1z = b.z - a.z, e2x = c.x - a.x, e2y = c.y - a.y, e2z = c.z - a.z;
  const Q rx = l.x - a.x, ry = l.y - a.y, rz = l.z - a.z;
  // Columns: (−D, e1, e2) [u, v, w]ᵀ = L − a.
  const Q den = det3({-dx, e1x, e2x, -dy, e1y, e2y, -dz, e1z, e2z});
  if (den == 0) return -1;
  const Q u = det3({rx, e1x, e2x, ry, e1y, e2y, rz, e1z, e2z}) / den, v = det3({-dx, rx, e2x, -dy, ry, e2y, -dz, rz, e2z}) / den,
          w = det3({-dx, e1x, rx, -dy, e1y, ry, -dz, e1z, rz}) / den;
  if (u <= 0) return -1;
  if (v > 0 && w > 0 && v + w < 1) return 1;
  if (v < 0 || w < 0 || v + w > 1) return -1;
  return 0;
}

int inside_2d(const std::vector<P2>& t, const P2& p) {
  int pos = 0, neg = 0;
  for (int i = 0; i < 3; ++i) {
    const P2 &a = t[i], &b = t[(i + 1) % 3];
    const int s = sgn((b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x));
    pos += s > 0, neg += s < 0;
  }
  if (pos == 3 || neg == 3) return 1;
  if (pos > 0 && neg > 0) return -1;
  return 0;
}

TEST(BlurCoverage, ProjectionFromALensPointIsTheExactRayOracle) {
  Rng rng(362);
  const ExactKernel k;
  const Q d = frac(15, 2);
  std::size_t hits = 0, checked = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const auto tri = random_triangle(rng);
    const P2 lens{rnd(rng, -2, 2, 32), rnd(rng, -2, 2, 32)};
    const Q t = rnd(rng, 0, 1, 16);
    const auto projected = project_from_lens(k, tri, lens, t, d);
    for (int s = 0; s < 50; ++s) {
      // Half the points anywhere, half near the projected triangle (its vertices' random
      // affine combinations, some outside), so that both answers are tested often.
      P2 f{rnd(rng, -2, 14, 128), rnd(rng, -2, 14, 128)};
      if (s % 2) {
        const Q u = rnd(rng, -1, 2, 64) / 2, v = rnd(rng, -1, 2, 64) / 2;
        f = {projected[0].x + u * (projected[1].x - projected[0].x) + v * (projected[2].x - projected[0].x),
             projected[0].y + u * (projected[1].y - projected[0].y) + v * (projected[2].y - projected[0].y)};
      }
      const int oracle = ray_hits({lens.x, lens.y, 0}, {f.x, f.y, d}, at_time(tri, 0, t), at_time(tri, 1, t), at_time(tri, 2, t));
      ASSERT_EQ(inside_2d(projected, f), oracle) << "trial " << trial;
      hits += oracle > 0, ++checked;
    }
  }
  EXPECT_GT(hits, checked / 10);
  EXPECT_LT(hits, checked * 4 / 5);
}

TEST(BlurCoverage, ATriangleOnThePlaneInFocusIsSharp) {
  const ExactKernel k;
  const Q d = 6;
  const MovingTriangle<Q> tri{{P3{frac(1, 3), frac(1, 2), d}, P3{frac(17, 4), frac(2, 7), d}, P3{frac(3, 2), frac(9, 2), d}},
                              {P3{frac(1, 3), frac(1, 2), d}, P3{frac(17, 4), frac(2, 7), d}, P3{frac(3, 2), frac(9, 2), d}}};
  const std::vector<P2> flat{{frac(1, 3), frac(1, 2)}, {frac(17, 4), frac(2, 7)}, {frac(3, 2), frac(9, 2)}};
  const auto lens = lens_grid(k, Q(3), 4);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 5; ++x)
      EXPECT_EQ(blur_coverage(k, tri, P2{Q(x), Q(y)}, d, lens, shutter_midpoints(k, 3)), abs(reference_signed(flat, Q(x), Q(y))));
}

TEST(BlurCoverage, APinholeIsTheProjectedTrianglesCoverage) {
  Rng rng(9);
  const ExactKernel k;
  const Q d = 8;
  const auto tri = random_triangle(rng);
  std::vector<P2> mine;
  for (const auto& p : tri.at_open) mine.push_back({p.x * d / p.z, p.y * d / p.z});
  for (int y = -1; y < 14; ++y)
    for (int x = -1; x < 14; ++x)
      ASSERT_EQ(blur_coverage(k, tri, P2{Q(x), Q(y)}, d, {P2{0, 0}}, {Q(0)}), abs(reference_signed(mine, Q(x), Q(y))));
}

TEST(BlurCoverage, BlurredCoveragesSumToTheMeanProjectedArea) {
  Rng rng(27);
  const ExactKernel k;
  const Q d = frac(13, 2);
  for (int trial = 0; trial < 2; ++trial) {
    const auto tri = random_triangle(rng);
    const auto lens = lens_grid(k, Q(2), 3);
    const auto times = shutter_midpoints(k, 3);
    Q want = 0;
    for (const auto& l : lens)
      for (const auto& t : times) {
        std::vector<P2> q;
        for (int i = 0; i < 3; ++i) {
          const P3 p = at_time(tri, i, t);
          q.push_back({l.x + (p.x - l.x) * d / p.z, l.y + (p.y - l.y) * d / p.z});
        }
        want += abs((q[1].x - q[0].x) * (q[2].y - q[0].y) - (q[2].x - q[0].x) * (q[1].y - q[0].y)) / 2;
      }
    want /= Q(long(lens.size() * times.size()));
    Q total = 0;
    // Projected x, y lie in [−13, 26]: vertices in [−3, 13], lens in ±2, d / z at most 13/6.
    for (int y = -14; y < 27; ++y)
      for (int x = -14; x < 27; ++x) total += blur_coverage(k, tri, P2{Q(x), Q(y)}, d, lens, times);
    EXPECT_EQ(total, want) << "trial " << trial;
  }
}

TEST(BlurCoverage, StochasticSamplingMeasuredAgainstTheReference) {
  Rng rng(4);
  const ExactKernel k;
  const Q d = 8;
  const auto tri = random_triangle(rng);
  // The pixel at a vertex's pinhole projection: on the blurred outline, partly covered.
  const P3& c = tri.at_open[0];
  const long px = std::lround(std::floor(Q(c.x * d / c.z).get_d())), py = std::lround(std::floor(Q(c.y * d / c.z).get_d()));
  const Q r = frac(3, 2);
  const double reference = blur_coverage(k, tri, P2{Q(px), Q(py)}, d, lens_grid(k, r, 16), shutter_midpoints(k, 16)).get_d();
  std::printf("reference (16 x 16 lens grid, 16 times, exact terms): %.5f\n", reference);
  for (int n : {16, 256, 4096}) {
    double hits = 0;
    for (int i = 0; i < n; ++i) {
      const P3 f{Q(px) + rnd(rng, 0, 1, 1 << 12), Q(py) + rnd(rng, 0, 1, 1 << 12), d};
      const P3 l{r * rnd(rng, -1, 1, 1 << 12), r * rnd(rng, -1, 1, 1 << 12), 0};
      const Q t = rnd(rng, 0, 1, 1 << 12);
      hits += ray_hits(l, f, at_time(tri, 0, t), at_time(tri, 1, t), at_time(tri, 2, t)) > 0;
    }
    std::printf("  stochastic, %5d rays: %.5f (error %+.5f)\n", n, hits / n, hits / n - reference);
    if (n == 4096) {
      EXPECT_LT(std::fabs(hits / n - reference), 0.05);
    }
  }
  EXPECT_GT(reference, 0.02);
  EXPECT_LT(reference, 0.98);
}

TEST(BlurCoverage, Errors) {
  const ExactKernel k;
  MovingTriangle<Q> behind{{P3{0, 0, 1}, P3{1, 0, 1}, P3{0, 1, 1}}, {P3{0, 0, -1}, P3{1, 0, 1}, P3{0, 1, 1}}};
  EXPECT_EQ(covtest::error_code([&] { blur_coverage(k, behind, P2{0, 0}, Q(2), {P2{0, 0}}, {Q(1)}); }), ErrorCode::degenerate);
  EXPECT_EQ(covtest::error_code([&] { blur_coverage(k, behind, P2{0, 0}, Q(2), {}, {Q(0)}); }), ErrorCode::wrong_arity);
  EXPECT_EQ(covtest::error_code([&] { blur_coverage(k, behind, P2{0, 0}, Q(0), {P2{0, 0}}, {Q(0)}); }), ErrorCode::bad_argument);
  EXPECT_EQ(covtest::error_code([&] { lens_grid(k, Q(1), 0); }), ErrorCode::bad_argument);
}

}  // namespace
