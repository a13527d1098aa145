// geom/depth/certified_coverage.hpp: the edge sign at a pixel centre, filtered on K's rounded
// projections and decided in C where the filter cannot, judged by the sign computed here in
// rationals from the input (the exact projections and the exact sample), on edges made to
// pass within rounding of the centre.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <random>

#include <gmpxx.h>

#include <sightline/geom/depth/certified_coverage.hpp>
#include <sightline/geom/kernel/double_kernel.hpp>
#include <sightline/geom/kernel/exact_kernel.hpp>
#include <sightline/geom/kernel/filtered_kernel.hpp>
#include <sightline/geom/kernel/float_kernel.hpp>

namespace sightline {
namespace {

using Q = mpq_class;

// The exact kernel, counting the decisions it is asked for (the filter's fallbacks).
struct CountingExact : ExactKernel {
  mutable std::size_t orient2d_calls = 0;
  Sign orient2d(const Point2<mpq_class>& a, const Point2<mpq_class>& b, const Point2<mpq_class>& s) const {
    ++orient2d_calls;
    return ExactKernel::orient2d(a, b, s);
  }
};

struct Frame {
  // A rotated, nearly orthonormal frame of short binary fractions (as a caller's rounded view
  // matrix): exact in float, so every kernel receives the same numbers.
  double eye[3] = {0.3125, -1.75, 0.25};
  double right[3] = {0.8125, 0.5625, 0}, up[3] = {-0.03125, 0.0625, 1}, forward[3] = {0.5625, -0.8125, 0.0625};
  double tan_x = 0.75, tan_y = 0.5;
  int width = 37, height = 23;
};

template <Kernel K>
RasterCamera<typename K::FT> camera(const K& k, const Frame& f) {
  auto v = [&](const double* a) { return Vector3<typename K::FT>{k.number(a[0]), k.number(a[1]), k.number(a[2])}; };
  return {{k.number(f.eye[0]), k.number(f.eye[1]), k.number(f.eye[2])}, v(f.right), v(f.up), v(f.forward), k.number(f.tan_x), k.number(f.tan_y),
          f.width, f.height};
}

// The reference: orient2d of the exact projections of a and b and the exact sample (i, j),
// in rationals, with the camera convention x = w·right, y = w·up, distance = w·forward.
Sign reference_sign(const Frame& f, const double* a, const double* b, int i, int j) {
  auto project = [&](const double* p, Q& x, Q& y) {
    Q w[3], d = 0;
    x = 0, y = 0;
    for (int m = 0; m < 3; ++m) w[m] = Q(p[m]) - Q(f.eye[m]);
    for (int m = 0; m < 3; ++m) x += w[m] * Q(f.right[m]), y += w[m] * Q(f.up[m]), d += w[m] * Q(f.forward[m]);
    x /= d, y /= d;
  };
  Q ax, ay, bx, by;
  project(a, ax, ay), project(b, bx, by);
  const Q sx = Q(2 * i + 1 - f.width, f.width) * Q(f.tan_x), sy = Q(f.height - 2 * j - 1, f.height) * Q(f.tan_y);
  const int s = sgn(Q((bx - ax) * (sy - ay) - (by - ay) * (sx - ax)));
  return s > 0 ? Sign::positive : s < 0 ? Sign::negative : Sign::zero;
}

// Edges a -> b whose exact projection passes within rounding of centre (i, j): b in front of
// the eye, a on the plane through the eye, b and the centre's ray, rounded to `Round` (double
// or float) and moved by up to two units in the last place. Checks certified_sign against
// the reference; counts how often K's own sign on its rounded points is wrong.
template <class K, class Round>
void check_near_edges(const K& k, int cases, std::size_t& wrong_without_certificate, std::size_t& fallbacks) {
  const Frame f;
  const CountingExact c;
  const auto cam = camera(k, f);
  const auto cam_c = camera(c, f);
  const auto samples = certified_samples(k, c, cam, cam_c);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(-1, 1), depth(1.5, 40), mix(0.2, 1.5);
  std::uniform_int_distribution<int> col(0, f.width - 1), row(0, f.height - 1), ulps(-2, 2);
  const Q near_c = 1;
  double inverse[3][3];  // of M (rows right, up, forward), by cofactors
  {
    const double* r[3] = {f.right, f.up, f.forward};
    const double det = r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1]) - r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0]) +
                       r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]);
    for (int m = 0; m < 3; ++m)
      for (int n = 0; n < 3; ++n) {
        const int m1 = (m + 1) % 3, m2 = (m + 2) % 3, n1 = (n + 1) % 3, n2 = (n + 2) % 3;
        inverse[m][n] = (r[n1][m1] * r[n2][m2] - r[n1][m2] * r[n2][m1]) / det;
      }
  }
  for (int n = 0; n < cases; ++n) {
    const int i = col(rng), j = row(rng);
    const double sx = double(2 * i + 1 - f.width) / f.width * f.tan_x, sy = double(f.height - 2 * j - 1) / f.height * f.tan_y;
    // Camera coordinates (x, y, distance) = M (p - eye), M's rows right, up, forward; a is
    // placed at s (sx, sy, 1) + t M (b - eye), which projects onto the line through b and
    // the centre, then mapped back through M's inverse and rounded.
    double b[3], a[3], cb[3] = {0, 0, 0};
    const double db = depth(rng), bu = unit(rng) * 0.4, bv = unit(rng) * 0.4;
    for (int m = 0; m < 3; ++m) b[m] = static_cast<Round>(f.eye[m] + db * (f.forward[m] + bu * f.right[m] + bv * f.up[m]));
    const double* rows[3] = {f.right, f.up, f.forward};
    for (int r = 0; r < 3; ++r)
      for (int m = 0; m < 3; ++m) cb[r] += rows[r][m] * (b[m] - f.eye[m]);
    const double s = depth(rng) * 0.5, t = mix(rng);
    const double ca[3] = {s * sx + t * cb[0], s * sy + t * cb[1], s + t * cb[2]};
    for (int m = 0; m < 3; ++m) {
      double v = f.eye[m];
      for (int r = 0; r < 3; ++r) v += inverse[m][r] * ca[r];
      Round x = static_cast<Round>(v);
      for (int u = ulps(rng); u != 0; u += u > 0 ? -1 : 1) x = std::nextafter(x, u > 0 ? Round(1e30) : Round(-1e30));
      a[m] = x;
    }
    const Point3<typename K::FT> pa{k.number(a[0]), k.number(a[1]), k.number(a[2])}, pb{k.number(b[0]), k.number(b[1]), k.number(b[2])};
    const Point3<Q> qa{Q(a[0]), Q(a[1]), Q(a[2])}, qb{Q(b[0]), Q(b[1]), Q(b[2])};
    const auto va = certified_vertex(k, c, cam, cam_c, pa, qa, near_c), vb = certified_vertex(k, c, cam, cam_c, pb, qb, near_c);
    if (!va || !vb) continue;
    ASSERT_TRUE(va->bounded && vb->bounded);
    const Sign want = reference_sign(f, a, b, i, j);
    const std::size_t before = c.orient2d_calls;
    const Sign got = certified_sign(k, c, *va, *vb, {samples.xs[i], samples.ys[j]}, k.max(samples.rx[i], samples.ry[j]),
                                    {samples.xs_c[i], samples.ys_c[j]});
    ASSERT_EQ(got, want) << "case " << n << " sample (" << i << ", " << j << ")";
    fallbacks += c.orient2d_calls - before;
    wrong_without_certificate += k.orient2d(va->p, vb->p, {samples.xs[i], samples.ys[j]}) != want;
  }
}

TEST(CertifiedCoverage, EdgesThroughCentresGetTheExactSignUnderFiltered) {
  std::size_t wrong = 0, fallbacks = 0;
  check_near_edges<FilteredKernel, double>(FilteredKernel{}, 3000, wrong, fallbacks);
  // Not vacuous: K's exact sign of its rounded points is wrong on some of these edges.
  EXPECT_GT(wrong, 30u);
  EXPECT_GT(fallbacks, wrong);
}

TEST(CertifiedCoverage, EdgesThroughCentresGetTheExactSignUnderFloatAndDouble) {
  std::size_t wrong = 0, fallbacks = 0;
  check_near_edges<FloatKernel, float>(FloatKernel{}, 3000, wrong, fallbacks);
  EXPECT_GT(wrong, 30u);
  wrong = 0;
  check_near_edges<DoubleKernel, double>(DoubleKernel{}, 3000, wrong, fallbacks);
  EXPECT_GT(wrong, 30u);
}

TEST(CertifiedCoverage, TheFilterDecidesAwayFromEdges) {
  // Random edges and centres: C is asked on almost none of them.
  const Frame f;
  const FilteredKernel k;
  const CountingExact c;
  const auto cam = camera(k, f);
  const auto cam_c = camera(c, f);
  const auto samples = certified_samples(k, c, cam, cam_c);
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> unit(-1, 1), depth(1.5, 40);
  std::size_t decided = 0;
  for (int n = 0; n < 2000; ++n) {
    double p[2][3];
    for (auto& v : p) {
      const double d = depth(rng), x = unit(rng), y = unit(rng);
      for (int m = 0; m < 3; ++m) v[m] = f.eye[m] + d * (f.forward[m] + x * f.right[m] + y * f.up[m]);
    }
    const Point3<double> pa{p[0][0], p[0][1], p[0][2]}, pb{p[1][0], p[1][1], p[1][2]};
    const Point3<Q> qa{Q(p[0][0]), Q(p[0][1]), Q(p[0][2])}, qb{Q(p[1][0]), Q(p[1][1]), Q(p[1][2])};
    const auto va = certified_vertex(k, c, cam, cam_c, pa, qa, Q(1)), vb = certified_vertex(k, c, cam, cam_c, pb, qb, Q(1));
    ASSERT_TRUE(va && vb);
    const int i = static_cast<int>(rng() % 37), j = static_cast<int>(rng() % 23);
    const Sign got = certified_sign(k, c, *va, *vb, {samples.xs[i], samples.ys[j]}, k.max(samples.rx[i], samples.ry[j]),
                                    {samples.xs_c[i], samples.ys_c[j]});
    EXPECT_EQ(got, reference_sign(f, p[0], p[1], i, j));
    ++decided;
  }
  EXPECT_EQ(decided, 2000u);
  EXPECT_LT(c.orient2d_calls, 10u);
}

TEST(CertifiedCoverage, TheSampleRadiusCoversTheRoundedCentres) {
  // Vertical edges at K's rounded centre, one and two units in the last place off it, with
  // exact vertices (radius 0): the sign is decided by where the exact centre lies, which two
  // roundings (n / w, then times tan) can move by more than a unit in the last place.
  const DoubleKernel k;
  const CountingExact c;
  std::size_t compared = 0, beyond_one_ulp = 0;
  for (int width : {37, 999, 1023, 1920}) {
    Frame f;
    f.width = width;
    const auto samples = certified_samples(k, c, camera(k, f), camera(c, f));
    for (int i = 0; i < width; ++i) {
      const Q exact = Q(2 * i + 1 - width, width) * Q(f.tan_x);
      double x = samples.xs[static_cast<std::size_t>(i)];
      beyond_one_ulp += abs(Q(x) - exact) > abs(Q(std::nextafter(x, 1e9)) - Q(x));
      for (int step = 0; step < 5; ++step, x = std::nextafter(x, 1e9)) {
        for (double edge : {x, -x}) {
          const CertifiedVertex<DoubleKernel, CountingExact> a{{edge, -1.0}, 0.0, true, {Q(edge), Q(-1)}}, b{{edge, 1.0}, 0.0, true, {Q(edge), Q(1)}};
          const auto idx = static_cast<std::size_t>(i);
          const Sign got = certified_sign(k, c, a, b, {samples.xs[idx], 0.0}, samples.rx[idx], {samples.xs_c[idx], Q(0)});
          const int want = sgn(Q(Q(edge) - exact));  // orient2d((e, -1), (e, 1), (sx, 0)) = 2 (e - sx)
          ASSERT_EQ(got, want > 0 ? Sign::positive : want < 0 ? Sign::negative : Sign::zero) << width << " " << i << " " << step;
          ++compared;
        }
      }
    }
  }
  EXPECT_GT(beyond_one_ulp, 0u);  // not vacuous: some rounded centres are off by more than a unit
  EXPECT_GT(compared, 30000u);
}

TEST(CertifiedCoverage, AVertexNearerThanNearIsNotCertified) {
  const Frame f;
  const FilteredKernel k;
  const ExactKernel c;
  const auto cam = camera(k, f);
  const auto cam_c = camera(c, f);
  // 0.5 along the view direction: in front of the eye, nearer than near = 1.
  const double p[3] = {f.eye[0] + 0.5 * f.forward[0], f.eye[1] + 0.5 * f.forward[1], f.eye[2] + 0.5 * f.forward[2]};
  EXPECT_FALSE(certified_vertex(k, c, cam, cam_c, Point3<double>{p[0], p[1], p[2]}, Point3<Q>{Q(p[0]), Q(p[1]), Q(p[2])}, Q(1)));
  EXPECT_TRUE(certified_vertex(k, c, cam, cam_c, Point3<double>{p[0], p[1], p[2]}, Point3<Q>{Q(p[0]), Q(p[1]), Q(p[2])}, Q(1, 4)));
}

}  // namespace
}  // namespace sightline
