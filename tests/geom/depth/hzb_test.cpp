// geom/depth/hzb.hpp (and the peer method of geom/depth/raycast_buffer.hpp) judged by the
// exact oracle of fuzz/occlusion_oracle.hpp: a rational ray through every pixel centre,
// sharing no code with the rasterizer or the pyramid.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <optional>
#include <random>
#include <utility>
#include <vector>

#include <gmpxx.h>

#include <sightline/fuzz/occlusion_oracle.hpp>
#include <sightline/geom/depth/hzb.hpp>
#include <sightline/geom/depth/raycast_buffer.hpp>
#include <sightline/geom/kernel/exact_kernel.hpp>

namespace sightline {
namespace {

using Q = mpq_class;
using Tri = std::array<std::array<double, 3>, 3>;
using Poly = std::vector<std::array<double, 3>>;

// The eye at the origin looking down -z, tan_x = tan_y = 1: the sample of column i in a
// w-pixel row is at x = (2i + 1 - w) / w on the plane at distance 1.
raster_camera::Frame axis_frame(int w, int h) { return {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, -1}, 1, 1, w, h}; }
double sample(int i, int w) { return double(2 * i + 1 - w) / w; }

io::SceneInput scene_input(const std::vector<Poly>& polys) {
  io::SceneInput s;
  for (const auto& p : polys) {
    std::vector<std::vector<mpq_class>> q;
    for (const auto& v : p) q.push_back({Q(v[0]), Q(v[1]), Q(v[2])});
    s.polygons.push_back(q);
  }
  return s;
}

template <Kernel K>
Scene<typename K::FT> to_scene(const K& k, const std::vector<Poly>& polys) {
  Scene<typename K::FT> s;
  for (const auto& p : polys) {
    Polygon3<typename K::FT> q;
    for (const auto& v : p) q.push_back({k.number(v[0]), k.number(v[1]), k.number(v[2])});
    s.polygons.push_back(q);
  }
  return s;
}

template <Kernel K>
RasterCamera<typename K::FT> camera(const K& k, const raster_camera::Frame& f) {
  auto v = [&](const std::array<double, 3>& a) { return Vector3<typename K::FT>{k.number(a[0]), k.number(a[1]), k.number(a[2])}; };
  return {{k.number(f.eye[0]), k.number(f.eye[1]), k.number(f.eye[2])}, v(f.right), v(f.up), v(f.forward), k.number(f.tan_x), k.number(f.tan_y),
          f.width, f.height};
}

// An occluder quad on the plane at distance d over the screen rectangle [x0, x1] x [y0, y1].
std::vector<Poly> screen_quad(double x0, double x1, double y0, double y1, double d) {
  return {{{x0 * d, y0 * d, -d}, {x1 * d, y0 * d, -d}, {x1 * d, y1 * d, -d}}, {{x0 * d, y0 * d, -d}, {x1 * d, y1 * d, -d}, {x0 * d, y1 * d, -d}}};
}
// A box as six quads (corner m: the high x for bit 0, the high y for bit 1, the high z for bit 2).
std::vector<Poly> box(const std::array<double, 3>& lo, const std::array<double, 3>& hi) {
  static constexpr int faces[6][4] = {{0, 2, 6, 4}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 5, 7, 6}};
  std::vector<Poly> out;
  for (const auto& f : faces) {
    Poly p;
    for (int m : f) p.push_back({(m & 1 ? hi : lo)[0], (m & 2 ? hi : lo)[1], (m & 4 ? hi : lo)[2]});
    out.push_back(p);
  }
  return out;
}
// The box whose front face, at distance d, spans the screen rectangle given.
std::vector<Poly> box_behind(double x0, double x1, double y0, double y1, double d, double depth) {
  return box({x0 * d, y0 * d, -(d + depth)}, {x1 * d, y1 * d, -d});
}

struct Query {
  std::vector<Poly> occluders, object;
  int w = 16, h = 16;
  double near_ = 0.5, far_ = 1000;
};

template <Kernel K>
OcclusionAnswer hzb(const K& k, const Query& q) {
  const auto f = axis_frame(q.w, q.h);
  const auto cam = camera(k, f);
  const auto occ = to_scene(k, q.occluders), obj = to_scene(k, q.object);
  const auto n = k.number(q.near_), fa = k.number(q.far_);
  const auto pyramid = build_hzb(k, k, occ, occ, cam, cam, n, n, fa);
  return hzb_query(k, k, pyramid, obj, obj, cam, cam, n, n, fa);
}

template <Kernel K>
OcclusionAnswer raycast(const K& k, const Query& q, int resolution) {
  const auto f = axis_frame(q.w, q.h);
  const auto cam = camera(k, f);
  const auto occ = to_scene(k, q.occluders), obj = to_scene(k, q.object);
  const auto n = k.number(q.near_), fa = k.number(q.far_);
  return raycast_buffer_query(k, k, occ, occ, obj, obj, cam, cam, n, n, fa, resolution);
}

occlusion_oracle::Truth truth(const Query& q) {
  return occlusion_oracle::exact_occlusion(scene_input(q.occluders), scene_input(q.object), axis_frame(q.w, q.h), Q(q.near_), Q(q.far_));
}

TEST(Hzb, AnUnbrokenOccluderCullsAndTheTopLevelDecides) {
  // A 2 x 2 grid of quads whose inner edges run through a sample column and a sample row
  // (the top-left rule gives each centre on them to one quad): no crack, so a box anywhere
  // behind is hidden, and the 1 x 1 level (its farthest occluder nearer than the box) decides.
  const double d = 3, s = sample(7, 16);
  Query q;
  for (const auto& [x0, x1] : {std::pair{-2.0, s}, std::pair{s, 2.0}})
    for (const auto& [y0, y1] : {std::pair{-2.0, s}, std::pair{s, 2.0}})
      for (const auto& t : screen_quad(x0, x1, y0, y1, d)) q.occluders.push_back(t);
  q.object = box_behind(-0.5, 0.4, -0.3, 0.6, 3.5, 1);
  ASSERT_FALSE(truth(q).visible);
  const OcclusionAnswer a = hzb(ExactKernel{}, q);
  EXPECT_FALSE(a.visible);
  EXPECT_EQ(a.samples, 1u) << "the top texel's farthest occluder (3) is nearer than the box (3.5)";
  EXPECT_FALSE(raycast(ExactKernel{}, q, 4).visible);
  // In front of the grid, the object is visible.
  q.object = box_behind(-0.5, 0.4, -0.3, 0.6, 2, 0.5);
  EXPECT_TRUE(truth(q).visible);
  EXPECT_TRUE(hzb(ExactKernel{}, q).visible);
}

TEST(Hzb, ASubPixelGapThatHoldsACentreShowsTheObjectTheCoarseBufferCullsIt) {
  // Two occluders with a gap around column 5's centre, 0.2 pixel wide; the box behind is
  // seen through it at full resolution. A buffer 2 times coarser has its centres at
  // x = (2i + 1 - 8) / 8, none in the gap: Godot's method culls the box.
  const double d = 2, c = sample(5, 16), half = 0.1 / 16;
  Query q;
  for (const auto& t : screen_quad(-3, c - half, -3, 3, d)) q.occluders.push_back(t);
  for (const auto& t : screen_quad(c + half, 3, -3, 3, d)) q.occluders.push_back(t);
  q.object = box_behind(c - 0.3, c + 0.3, -0.3, 0.3, 5, 1);
  const auto t = truth(q);
  ASSERT_TRUE(t.visible);
  EXPECT_EQ(t.visible_samples, 4u) << "column 5, the rows whose centres lie within |y| <= 0.3 (y = +-1/16, +-3/16)";
  EXPECT_TRUE(hzb(ExactKernel{}, q).visible);
  EXPECT_TRUE(raycast(ExactKernel{}, q, 1).visible) << "at full resolution the ray-cast buffer is conservative";
  EXPECT_FALSE(raycast(ExactKernel{}, q, 2).visible) << "the false cull Godot's users report";
  // The same gap moved off the centre (between columns 5 and 6): hidden, and hzb culls it.
  const double off = c + 0.5 * 2 / 16.0;
  Query g;
  for (const auto& tt : screen_quad(-3, off - half, -3, 3, d)) g.occluders.push_back(tt);
  for (const auto& tt : screen_quad(off + half, 3, -3, 3, d)) g.occluders.push_back(tt);
  g.object = q.object;
  ASSERT_FALSE(truth(g).visible);
  EXPECT_FALSE(hzb(ExactKernel{}, g).visible);
}

TEST(Hzb, AnObjectsEdgeThroughACentreCountsAndAnOccludersRightEdgeDoesNotOcclude) {
  // The object's right silhouette runs exactly through column 9's centres, which the
  // occluder (ending 0.3 pixel left of them) leaves open: the oracle (closed triangles) sees
  // the box there, and so must hzb (closed coverage for the object; a top-left test would
  // drop those centres and cull).
  const double s9 = sample(9, 16), d = 2;
  Query q;
  for (const auto& t : screen_quad(-3, s9 - 0.3 / 8, -3, 3, d)) q.occluders.push_back(t);
  q.object = box_behind(s9 - 0.5, s9, -0.3, 0.3, 4, 1);
  ASSERT_TRUE(truth(q).visible);
  EXPECT_TRUE(hzb(ExactKernel{}, q).visible);
  // An occluder whose right edge runs through column 9's centres, with the box wholly behind
  // it to the left: the oracle hides the box (the closed occluder meets those rays first),
  // but the rasterized occluder leaves centres on a right edge uncovered, so hzb keeps the
  // box (a missed cull, never a false one).
  Query r;
  for (const auto& t : screen_quad(-3, s9, -3, 3, d)) r.occluders.push_back(t);
  r.object = box_behind(s9 - 0.5, s9, -0.3, 0.3, 4, 1);
  ASSERT_FALSE(truth(r).visible);
  EXPECT_TRUE(hzb(ExactKernel{}, r).visible);
}

TEST(Hzb, NearCoplanarPairsAreDecidedExactlyAndATieHides) {
  const double d = 4;
  for (const int k : {20, 40, 50}) {
    const double eps = std::ldexp(1.0, -k);
    for (const double front : {d - eps, d, d + eps}) {
      Query q;
      q.occluders = screen_quad(-3, 3, -3, 3, d);
      q.object = box_behind(-0.2, 0.3, -0.1, 0.25, front, 1);
      const bool seen = truth(q).visible;
      EXPECT_EQ(seen, front < d) << "the oracle: strictly nearer, k = " << k;
      EXPECT_EQ(hzb(ExactKernel{}, q).visible, seen) << "k = " << k << " front - d = " << front - d;
    }
  }
}

TEST(Hzb, NearAndFarPlanes) {
  Query q;
  q.occluders = screen_quad(-3, 3, -3, 3, 3);
  // In front of the near plane: nothing of it is drawn.
  q.object = box({-0.1, -0.1, -0.4}, {0.1, 0.1, -0.2});
  EXPECT_FALSE(truth(q).visible);
  EXPECT_FALSE(hzb(ExactKernel{}, q).visible);
  // Straddling the near plane in front of the occluder: visible (the clipped part).
  q.object = box({-0.1, -0.1, -1}, {0.1, 0.1, -0.2});
  EXPECT_TRUE(truth(q).visible);
  EXPECT_TRUE(hzb(ExactKernel{}, q).visible);
  // Beyond the far plane, with nothing in front: not drawn.
  q.occluders.clear();
  q.far_ = 10;
  q.object = box({-1, -1, -30}, {1, 1, -20});
  EXPECT_FALSE(truth(q).visible);
  EXPECT_FALSE(hzb(ExactKernel{}, q).visible);
}

TEST(Hzb, RandomScenesAreExactAgainstTheOracleAndNeverFalseCull) {
  // Generic scenes (random doubles: no centre lies on an edge, no tie), in exact arithmetic
  // hzb answers exactly the oracle: never a false cull, and no missed cull either.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  int hidden = 0, seen = 0;
  for (int n = 0; n < 120; ++n) {
    Query q;
    q.w = 12, q.h = 10;
    const int occluders = 1 + static_cast<int>(rng() % 5);
    for (int i = 0; i < occluders; ++i) {
      const double d = 2 + u(rng);
      Poly t;
      for (int v = 0; v < 3; ++v) t.push_back({1.6 * u(rng) * d, 1.6 * u(rng) * d, -d * (1 + 0.2 * u(rng))});
      q.occluders.push_back(t);
    }
    const double d = 2.5 + u(rng), x = 0.7 * u(rng), y = 0.7 * u(rng), r = 0.05 + 0.3 * (1 + u(rng)) / 2;
    q.object = box_behind(x - r, x + r, y - r, y + r, d, 0.5);
    const bool want = truth(q).visible;
    (want ? seen : hidden) += 1;
    EXPECT_EQ(hzb(ExactKernel{}, q).visible, want) << "case " << n;
  }
  EXPECT_GT(hidden, 20);
  EXPECT_GT(seen, 20);
}

TEST(Hzb, PyramidLevelsHoldTheNearestAndFarthestBelow) {
  // A 3 x 2 buffer: the odd column makes a level-1 texel of one column.
  const ExactKernel e;
  std::vector<std::optional<Q>> d = {Q(5), Q(2), Q(7), std::nullopt, Q(3), Q(1)};
  const auto p = build_depth_pyramid(e, 3, 2, d);
  ASSERT_EQ(p.levels.size(), 3u);
  EXPECT_EQ(p.levels[1].width, 2);
  EXPECT_EQ(p.levels[1].height, 1);
  EXPECT_EQ(*p.levels[1].nearest[0], Q(2));
  EXPECT_FALSE(p.levels[1].farthest[0]) << "an empty pixel below: infinitely far";
  EXPECT_EQ(*p.levels[1].nearest[1], Q(1));
  EXPECT_EQ(*p.levels[1].farthest[1], Q(7));
  EXPECT_EQ(*p.levels[2].nearest[0], Q(1));
  EXPECT_FALSE(p.levels[2].farthest[0]);
  EXPECT_THROW(build_depth_pyramid(e, 2, 2, d), Error);
}

}  // namespace
}  // namespace sightline
