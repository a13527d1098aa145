// geom/depth/raster.hpp: coverage with the top-left rule and the depth test, judged by an
// independent reference: a rational ray from the eye through each pixel centre, intersected
// with each triangle by Cramer's rule (written here, sharing no code with the rasterizer).
#include <gtest/gtest.h>

#include <array>
#include <cstddef>
#include <optional>
#include <random>
#include <vector>

#include <gmpxx.h>

#include <sightline/geom/depth/raster.hpp>
#include <sightline/geom/kernel/exact_kernel.hpp>
#include <sightline/geom/kernel/filtered_kernel.hpp>

namespace sightline {
namespace {

using Q = mpq_class;

// The camera of every test: the eye at the origin looking down -z with the exact frame and
// tan_x = tan_y = 1, so that the sample at column i of a w-pixel row is (2i + 1 - w) / w.
template <Kernel K>
RasterCamera<typename K::FT> axis_camera(const K& k, int w, int h) {
  const auto z = k.zero(), o = k.one();
  return {{z, z, z}, {o, z, z}, {z, o, z}, {z, z, -o}, o, o, w, h};
}

template <Kernel K>
Scene<typename K::FT> to_scene(const K& k, const std::vector<std::array<std::array<double, 3>, 3>>& tris) {
  Scene<typename K::FT> s;
  for (const auto& t : tris) {
    Polygon3<typename K::FT> p;
    for (const auto& v : t) p.push_back({k.number(v[0]), k.number(v[1]), k.number(v[2])});
    s.polygons.push_back(p);
  }
  return s;
}

// Rasterizes with coverage in k and exact depth, unrounded storage.
template <Kernel K>
RasterResult run(const K& k, const std::vector<std::array<std::array<double, 3>, 3>>& tris, int w, int h, double near_ = 0.5,
                 double far_ = 1000) {
  const ExactKernel e;
  const RasterDepth<Q> range{DepthEncoding::hyperbolic, Q(near_), Q(far_)};
  return raster(k, e, to_scene(k, tris), to_scene(e, tris), axis_camera(k, w, h), axis_camera(e, w, h), range, k.number(near_),
                UnroundedDepthStorage<ExactKernel>{e});
}

// The reference: the ray (sx t, sy t, -t), t > 0, meets triangle (a, b, c) where
// t (sx, sy, -1) = a + u (b - a) + v (c - a); Cramer's rule on the 3 x 3 system. Returns the
// distance t when the hit is strictly inside (u, v > 0, u + v < 1), and flags a hit on the
// boundary (a centre on an edge: the fill rule decides, so the reference does not).
struct RefHit {
  std::optional<Q> t;
  bool on_boundary = false;
};
RefHit ray_hit(const Q& sx, const Q& sy, const std::array<std::array<double, 3>, 3>& tri) {
  const Q ax = tri[0][0], ay = tri[0][1], az = tri[0][2];
  const Q e1[3] = {Q(tri[1][0]) - ax, Q(tri[1][1]) - ay, Q(tri[1][2]) - az};
  const Q e2[3] = {Q(tri[2][0]) - ax, Q(tri[2][1]) - ay, Q(tri[2][2]) - az};
  const Q d[3] = {sx, sy, Q(-1)};
  // Columns: d, -e1, -e2; right side: a. Solve [d -e1 -e2] (t u v)^T = a.
  auto det3 = [](const Q m[3][3]) -> Q {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  };
  const Q rhs[3] = {ax, ay, az};
  Q m[3][3];
  auto fill = [&](int replace) -> Q {
    for (int r = 0; r < 3; ++r) {
      m[r][0] = replace == 0 ? rhs[r] : d[r];
      m[r][1] = replace == 1 ? rhs[r] : Q(-e1[r]);
      m[r][2] = replace == 2 ? rhs[r] : Q(-e2[r]);
    }
    return det3(m);
  };
  const Q den = fill(-1);
  RefHit h;
  if (den == 0) return h;  // the ray is parallel to the plane
  const Q t = fill(0) / den, u = fill(1) / den, v = fill(2) / den;
  if (t <= 0 || u < 0 || v < 0 || u + v > 1) return h;
  if (u == 0 || v == 0 || u + v == 1) {
    h.on_boundary = true;
    return h;
  }
  h.t = t;
  return h;
}

Q sample(int i, int n) { return Q(2 * i + 1 - n, n); }

// Random triangles in front of the eye, at random depths, overlapping one another.
std::vector<std::array<std::array<double, 3>, 3>> random_scene(std::mt19937_64& rng, int count) {
  std::uniform_real_distribution<double> xy(-1.5, 1.5), depth(1, 20);
  std::vector<std::array<std::array<double, 3>, 3>> tris;
  for (int i = 0; i < count; ++i) {
    std::array<std::array<double, 3>, 3> t;
    for (auto& v : t) {
      const double d = depth(rng);
      v = {xy(rng) * d, xy(rng) * d, -d};
    }
    tris.push_back(t);
  }
  return tris;
}

TEST(Raster, ExactAnswerIsTheFirstHitOfTheExactRayThroughEachPixelCentre) {
  std::mt19937_64 rng(5);
  const ExactKernel k;
  std::size_t compared = 0, filled = 0;
  for (int scene = 0; scene < 12; ++scene) {
    const auto tris = random_scene(rng, 6);
    const int w = 12, h = 9;
    const RasterResult r = run(k, tris, w, h);
    ASSERT_EQ(r.ids.size(), std::size_t(w * h));
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i) {
        const Q sx = sample(i, w), sy = sample(h - 1 - j, h);  // row 0 is the top: y = (h - 2j - 1) / h
        long best = -1;
        std::optional<Q> best_t;
        bool ambiguous = false;
        for (std::size_t t = 0; t < tris.size(); ++t) {
          const RefHit hit = ray_hit(sx, sy, tris[t]);
          ambiguous = ambiguous || hit.on_boundary;
          if (!hit.t || *hit.t < Q(1, 2)) continue;  // in front of the near plane only
          if (best_t && *hit.t == *best_t) ambiguous = true;
          if (!best_t || *hit.t < *best_t) best_t = hit.t, best = static_cast<long>(t);
        }
        if (ambiguous) continue;
        ++compared;
        filled += best >= 0;
        EXPECT_EQ(r.ids[static_cast<std::size_t>(j * w + i)], best) << "scene " << scene << " pixel " << i << "," << j;
      }
  }
  EXPECT_GT(compared, 1000u);
  EXPECT_GT(filled, 400u);  // the scenes cover much of the picture: the comparison is not of empty pixels
}

// A fan of eight triangles around the centre sample, its ring on samples four columns or
// rows away: the horizontal, vertical and diagonal shared edges run through samples.
std::vector<std::array<std::array<double, 3>, 3>> fan_on_samples(int n, double depth) {
  auto at = [&](int i, int j) { return std::array<double, 3>{double(2 * i + 1 - n) / n * depth, double(2 * j + 1 - n) / n * depth, -depth}; };
  const int c = n / 2;
  const int ring[8][2] = {{4, 0}, {4, 4}, {0, 4}, {-4, 4}, {-4, 0}, {-4, -4}, {0, -4}, {4, -4}};
  std::vector<std::array<std::array<double, 3>, 3>> tris;
  for (int f = 0; f < 8; ++f) {
    const auto& p = ring[f];
    const auto& q = ring[(f + 1) % 8];
    // Alternate the winding: the rule must not depend on the input's orientation.
    if (f % 2) tris.push_back({at(c, c), at(c + p[0], c + p[1]), at(c + q[0], c + q[1])});
    else tris.push_back({at(c, c), at(c + q[0], c + q[1]), at(c + p[0], c + p[1])});
  }
  return tris;
}

template <Kernel K>
void expect_each_inner_sample_covered_once(const K& k, double depth) {
  const int n = 16, c = n / 2;
  const RasterResult r = run(k, fan_on_samples(n, depth), n, n);
  std::size_t inside = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int row = n - 1 - j;  // the sample index counted from the bottom, as fan_on_samples counts it
      const int cov = r.coverage[static_cast<std::size_t>(j * n + i)];
      const bool strictly_inside = std::abs(i - c) < 4 && std::abs(row - c) < 4;
      const bool outside = std::abs(i - c) > 4 || std::abs(row - c) > 4;
      if (strictly_inside) {
        ++inside;
        EXPECT_EQ(cov, 1) << "sample " << i << "," << row;
      } else if (outside) {
        EXPECT_EQ(cov, 0) << "sample " << i << "," << row;
      }
    }
  EXPECT_EQ(inside, 49u);
}

TEST(Raster, SharedEdgesThroughSamplesCoverEachSampleOnceUnderExact) { expect_each_inner_sample_covered_once(ExactKernel{}, 1); }
TEST(Raster, SharedEdgesThroughSamplesCoverEachSampleOnceUnderFiltered) {
  expect_each_inner_sample_covered_once(FilteredKernel{}, 1);
  expect_each_inner_sample_covered_once(FilteredKernel{}, 3);  // x 3: still exact doubles, the projection divides
}

// A square [-1/2, 1/2]^2 split along its diagonal, exactly on the samples of an 8 x 8
// picture's boundary rows and columns: the top-left rule takes the left column and the top
// row and leaves the right and bottom ones, each sample once.
TEST(Raster, TheTopLeftRuleTakesTopAndLeftEdgesOnly) {
  const int n = 8;
  const double lo = double(2 * 2 + 1 - n) / n, hi = double(2 * 5 + 1 - n) / n;  // samples 2 and 5
  const std::vector<std::array<std::array<double, 3>, 3>> tris = {{{{lo, lo, -1}, {hi, lo, -1}, {hi, hi, -1}}},
                                                                   {{{lo, lo, -1}, {hi, hi, -1}, {lo, hi, -1}}}};
  const RasterResult r = run(ExactKernel{}, tris, n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int row = n - 1 - j;
      const bool expected = i >= 2 && i < 5 && row > 2 && row <= 5;  // left column in, right out; top row in, bottom out
      EXPECT_EQ(r.coverage[static_cast<std::size_t>(j * n + i)], expected ? 1 : 0) << "sample " << i << "," << row;
    }
}

TEST(Raster, TheNearPlaneClipsAndTheDepthTestKeepsTheEarlierOfEqualDepths) {
  // A triangle crossing the near plane (one vertex behind the eye) is clipped, not dropped.
  const std::vector<std::array<std::array<double, 3>, 3>> crossing = {{{{-4, -4, -4}, {4, -4, -4}, {0, 4, 2}}}};
  const RasterResult clipped = run(ExactKernel{}, crossing, 8, 8);
  std::size_t covered = 0;
  for (const long id : clipped.ids) covered += id == 0;
  EXPECT_GT(covered, 10u);
  // Two copies of one triangle: the first drawn keeps every pixel (less, not less-or-equal).
  const std::array<std::array<double, 3>, 3> t = {{{-2, -2, -2}, {2, -2, -2}, {0, 2, -2}}};
  const RasterResult twins = run(ExactKernel{}, {t, t}, 8, 8);
  for (std::size_t p = 0; p < twins.ids.size(); ++p)
    if (twins.coverage[p] > 0) {
      EXPECT_EQ(twins.coverage[p], 2);
      EXPECT_EQ(twins.ids[p], 0);
    }
}

TEST(Raster, WorkBeyondTheLimitIsRefused) {
  const std::vector<std::array<std::array<double, 3>, 3>> big = {{{{-40, -40, -2}, {40, -40, -2}, {0, 40, -2}}}};
  const ExactKernel e;
  const RasterDepth<Q> range{DepthEncoding::hyperbolic, Q(1, 2), Q(100)};
  RasterOptions o;
  o.max_work = 10;
  try {
    raster(e, e, to_scene(e, big), to_scene(e, big), axis_camera(e, 8, 8), axis_camera(e, 8, 8), range, Q(1, 2),
           UnroundedDepthStorage<ExactKernel>{e}, o);
    FAIL() << "expected limit_exceeded";
  } catch (const Error& err) {
    EXPECT_EQ(err.code(), ErrorCode::limit_exceeded);
  }
}

}  // namespace
}  // namespace sightline
