// render --visible-only's regions (cli/visible_regions.hpp), judged exactly by a reference
// of this test's own that uses no CGAL: the plane is cut into vertical slabs at every
// vertex and at every crossing of two edges (of regions or inputs), so that inside a slab
// no two edges cross and the picture along the slab's middle line is the picture of the
// whole open slab; on that line, in rationals, every point must be covered by exactly one
// region where some input polygon covers it and by none elsewhere. That is: the regions'
// union is the union of the inputs (the silhouette) and no two regions overlap (up to sets
// of no area). A second check: no region vertex lies inside another region's edge (the
// neighbours share their boundary vertices).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <sightline/fuzz/meshes.hpp>
#include <sightline/geom/depth_sort/paint_order.hpp>
#include <sightline/geom/kernel/exact_kernel.hpp>
#include <sightline/geom/kernel/filtered_kernel.hpp>

#include "visible_regions.hpp"

namespace sightline {
namespace {

using Q = mpq_class;
using Pt = ScreenPoint;
struct Seg {
  Pt a, b;
};

// The edges of closed rings.
void add_edges(const ScreenRing& r, std::vector<Seg>& out) {
  for (std::size_t i = 0; i < r.size(); ++i) out.push_back({r[i], r[(i + 1) % r.size()]});
}

Q cross(const Pt& o, const Pt& a, const Pt& b) { return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]); }

// The y of segment s at x (s not vertical, x strictly inside its x range).
Q y_at(const Seg& s, const Q& x) { return s.a[1] + (s.b[1] - s.a[1]) * (x - s.a[0]) / (s.b[0] - s.a[0]); }

bool strictly_between(const Q& x, const Q& a, const Q& b) { return (a < x && x < b) || (b < x && x < a); }

// The y's where the rings' edges cross the vertical line x (x no vertex's x).
std::vector<Q> crossings(const std::vector<ScreenRing>& rings, const Q& x) {
  std::vector<Q> ys;
  for (const auto& r : rings)
    for (std::size_t i = 0; i < r.size(); ++i) {
      const Seg s{r[i], r[(i + 1) % r.size()]};
      if (strictly_between(x, s.a[0], s.b[0])) ys.push_back(y_at(s, x));
    }
  std::sort(ys.begin(), ys.end());
  return ys;
}

// Even-odd: whether y (no crossing) is inside the rings whose crossings are ys.
bool inside(const std::vector<Q>& ys, const Q& y) {
  return (std::upper_bound(ys.begin(), ys.end(), y) - ys.begin()) % 2 == 1;
}

struct Verdict {
  long overlaps = 0, gaps = 0, excess = 0, slabs = 0;
};

Verdict judge(const VisibleRegionsResult& result, const std::vector<ScreenPolygon>& inputs) {
  std::vector<Seg> segs;
  std::vector<std::vector<ScreenRing>> regions, polys;
  for (const auto& r : result.regions) {
    regions.push_back(r.rings);
    for (const auto& ring : r.rings) add_edges(ring, segs);
  }
  for (const auto& p : inputs) {
    polys.push_back({p.ring});
    add_edges(p.ring, segs);
  }
  std::set<Q> xs;
  for (const auto& s : segs) xs.insert(s.a[0]), xs.insert(s.b[0]);
  for (std::size_t i = 0; i < segs.size(); ++i)
    for (std::size_t j = i + 1; j < segs.size(); ++j) {
      const Seg &s = segs[i], &t = segs[j];
      const Q d = (s.b[0] - s.a[0]) * (t.b[1] - t.a[1]) - (s.b[1] - s.a[1]) * (t.b[0] - t.a[0]);
      if (sgn(d) == 0) continue;  // parallel: no crossing inside a slab
      const Q u = ((t.a[0] - s.a[0]) * (t.b[1] - t.a[1]) - (t.a[1] - s.a[1]) * (t.b[0] - t.a[0])) / d;
      const Q v = ((t.a[0] - s.a[0]) * (s.b[1] - s.a[1]) - (t.a[1] - s.a[1]) * (s.b[0] - s.a[0])) / d;
      if (sgn(u) > 0 && u < 1 && sgn(v) > 0 && v < 1) xs.insert(s.a[0] + u * (s.b[0] - s.a[0]));
    }
  Verdict v;
  for (auto it = xs.begin(); it != xs.end() && std::next(it) != xs.end(); ++it) {
    const Q x = (*it + *std::next(it)) / 2;
    ++v.slabs;
    std::vector<std::vector<Q>> rys, pys;
    std::vector<Q> all;
    for (const auto& r : regions) rys.push_back(crossings(r, x)), all.insert(all.end(), rys.back().begin(), rys.back().end());
    for (const auto& p : polys) pys.push_back(crossings(p, x)), all.insert(all.end(), pys.back().begin(), pys.back().end());
    std::sort(all.begin(), all.end());
    all.erase(std::unique(all.begin(), all.end()), all.end());
    for (std::size_t k = 0; k + 1 < all.size(); ++k) {
      const Q y = (all[k] + all[k + 1]) / 2;
      int covered = 0;
      for (const auto& ys : rys) covered += inside(ys, y);
      bool silhouette = false;
      for (const auto& ys : pys) silhouette = silhouette || inside(ys, y);
      if (covered > 1) ++v.overlaps;
      if (silhouette && covered == 0) ++v.gaps;
      if (!silhouette && covered > 0) ++v.excess;
    }
  }
  return v;
}

// Region vertices strictly inside an edge of another ring (T-junctions).
long t_junctions(const VisibleRegionsResult& result) {
  long n = 0;
  std::vector<Seg> segs;
  std::vector<Pt> vs;
  for (const auto& r : result.regions)
    for (const auto& ring : r.rings) add_edges(ring, segs), vs.insert(vs.end(), ring.begin(), ring.end());
  for (const auto& s : segs)
    for (const auto& p : vs)
      if (sgn(cross(s.a, s.b, p)) == 0 && p != s.a && p != s.b &&
          (strictly_between(p[0], s.a[0], s.b[0]) || (s.a[0] == s.b[0] && strictly_between(p[1], s.a[1], s.b[1]))))
        ++n;
  return n;
}

ScreenRing ring(std::initializer_list<std::pair<Q, Q>> pts) {
  ScreenRing r;
  for (const auto& [x, y] : pts) r.push_back({x, y});
  return r;
}

// Random scenes: a triangulated grid (neighbours sharing edges) under random triangles and
// quadrilaterals (some clockwise, some with a repeated point, one concave), in a random
// front-to-back order, with coordinates on a grid of 1/3 so that edges overlap and
// vertices fall on other edges.
std::vector<ScreenPolygon> random_scene(std::mt19937& rng) {
  std::vector<ScreenPolygon> out;
  std::uniform_int_distribution<int> c(0, 24);
  auto q = [&] { return Q(c(rng), 3); };
  std::size_t face = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const Q x0(i * 2), y0(j * 2), x1(i * 2 + 2), y1(j * 2 + 2);
      out.push_back({face++, ring({{x0, y0}, {x1, y0}, {x1, y1}})});
      out.push_back({face++, ring({{x0, y0}, {x1, y1}, {x0, y1}})});  // clockwise
    }
  for (int k = 0; k < 6; ++k) {
    ScreenRing r = ring({{q(), q()}, {q(), q()}, {q(), q()}});
    if (k % 3 == 0) r.push_back(r.back());  // a repeated point
    out.push_back({face++, r});
  }
  out.push_back({face++, ring({{Q(1), Q(1)}, {Q(7), Q(1)}, {Q(4), Q(3)}, {Q(7), Q(7)}, {Q(1), Q(7)}})});  // concave
  std::shuffle(out.begin(), out.end(), rng);
  return out;
}

TEST(VisibleRegions, RandomScenesTileTheSilhouetteExactly) {
  std::mt19937 rng(14);
  for (int trial = 0; trial < 12; ++trial) {
    const auto scene = random_scene(rng);
    const VisibleRegionsResult r = visible_regions(scene, {}, {});
    const Verdict v = judge(r, scene);
    EXPECT_GT(v.slabs, 10) << trial;
    EXPECT_EQ(v.overlaps, 0) << trial;
    EXPECT_EQ(v.gaps, 0) << trial;
    EXPECT_EQ(v.excess, 0) << trial;
    EXPECT_EQ(t_junctions(r), 0) << trial;
  }
}

// The frontmost polygon is drawn whole; one behind it keeps only what it does not cover.
TEST(VisibleRegions, FrontIsWholeAndBehindIsClipped) {
  const std::vector<ScreenPolygon> scene{{0, ring({{Q(0), Q(0)}, {Q(4), Q(0)}, {Q(4), Q(4)}, {Q(0), Q(4)}})},
                                         {1, ring({{Q(2), Q(2)}, {Q(6), Q(2)}, {Q(6), Q(6)}, {Q(2), Q(6)}})},
                                         {2, ring({{Q(1), Q(1)}, {Q(3), Q(1)}, {Q(3), Q(3)}, {Q(1), Q(3)}})}};  // hidden by 0
  const VisibleRegionsResult r = visible_regions(scene, {}, {});
  ASSERT_EQ(r.regions.size(), 2u);
  EXPECT_EQ(r.regions[0].face, 0u);
  EXPECT_EQ(r.regions[1].face, 1u);
  ASSERT_EQ(r.regions[1].rings.size(), 1u);
  Q area = 0;  // the L-shaped rest of square 1: 16 - 4
  const auto& l = r.regions[1].rings[0];
  for (std::size_t i = 0; i < l.size(); ++i) area += l[i][0] * l[(i + 1) % l.size()][1] - l[(i + 1) % l.size()][0] * l[i][1];
  EXPECT_EQ(area / 2, Q(12));
  // Square 0's edge from (4,0) to (4,4) meets square 1's corner region at (4,2): a vertex
  // of both.
  EXPECT_EQ(t_junctions(r), 0);
  bool has = false;
  for (const auto& p : r.regions[0].rings[0]) has = has || (p[0] == 4 && p[1] == 2);
  EXPECT_TRUE(has);
}

// Fragments whose cut points were rounded (an inexact kernel): a face split by a line whose
// cut points are off by 1/1000, leaving a sliver gap or overlap and sticking out of the
// face. With clip_to_faces the regions still tile the faces' union exactly.
TEST(VisibleRegions, RoundedCutsAreClippedAndFilled) {
  const Q e(1, 1000);
  const ScreenRing a = ring({{Q(0), Q(0)}, {Q(6), Q(0)}, {Q(6), Q(6)}}), b = ring({{Q(0), Q(0)}, {Q(6), Q(6)}, {Q(0), Q(6)}}),
                   c = ring({{Q(2), Q(-1)}, {Q(9), Q(-1)}, {Q(9), Q(5)}});
  const std::vector<ScreenPolygon> faces{{0, a}, {1, b}, {2, c}};
  // Face 0 cut at x = 3 (a gap of e at the bottom, an overlap of e at the diagonal, and a
  // point e outside the face); face 1 whole, behind; face 2 behind them all.
  const std::vector<ScreenPolygon> fragments{
      {0, ring({{Q(0), Q(0)}, {Q(3) - e, Q(0)}, {Q(3), Q(3) + e}})},
      {0, ring({{Q(3) + e, Q(0)}, {Q(6), Q(0)}, {Q(6) + e, Q(6)}, {Q(3), Q(3) - e}})},
      {1, b},
      {2, c}};
  const VisibleRegionsResult without = visible_regions(fragments, faces, {});
  const Verdict bad = judge(without, faces);
  EXPECT_GT(bad.gaps + bad.excess, 0);  // the check sees the rounding
  const VisibleRegionsResult r = visible_regions(fragments, faces, {true});
  const Verdict v = judge(r, faces);
  EXPECT_EQ(v.overlaps, 0);
  EXPECT_EQ(v.gaps, 0);
  EXPECT_EQ(v.excess, 0);
  EXPECT_GT(r.filled_pieces, 0u);
  EXPECT_EQ(t_junctions(r), 0);
}

// A real paint order: a torus beside a box seen from an eye at (0.3, -0.2, 4) down -z, the
// BSP's fragments front to back, projected exactly (x, y divided by the depth 4 - z, in
// rationals). The regions tile the union of the projected faces exactly: with the exact
// kernel's exact cut points as they are, with the filtered kernel's rounded ones after
// clipping and filling.
template <class K>
void check_bsp_scene(const K& k, bool rounded) {
  const meshes::Mesh m = meshes::joined(meshes::torus(8, 4), meshes::box({-0.5, -0.5, -2}, {0.5, 0.5, -1}));
  using FT = typename K::FT;
  Scene<FT> scene;
  for (const auto& f : m.faces) {
    Polygon3<FT> p;
    for (std::size_t i : f) p.push_back({k.number(m.points[i][0]), k.number(m.points[i][1]), k.number(m.points[i][2])});
    scene.polygons.push_back(p);
  }
  const Q ex(0.3), ey(-0.2), ez(4);
  auto project = [&](const Q& x, const Q& y, const Q& z) { return Pt{(x - ex) / (ez - z), (y - ey) / (ez - z)}; };
  const PaintOrder<FT> order =
      paint_order(k, scene, Viewpoint<FT>::from_eye({k.number(0.3), k.number(-0.2), k.number(4.0)}), PaintOrderOptions{});
  EXPECT_GT(order.splits, 0u);
  std::vector<ScreenPolygon> fragments, faces;
  for (auto f = order.fragments.rbegin(); f != order.fragments.rend(); ++f) {
    ScreenPolygon s{f->source, {}};
    for (const auto& p : f->polygon) s.ring.push_back(project(k.to_rational(p.x), k.to_rational(p.y), k.to_rational(p.z)));
    fragments.push_back(std::move(s));
  }
  for (std::size_t i = 0; i < m.faces.size(); ++i) {
    faces.push_back({i, {}});
    for (std::size_t v : m.faces[i]) faces.back().ring.push_back(project(Q(m.points[v][0]), Q(m.points[v][1]), Q(m.points[v][2])));
  }
  const VisibleRegionsResult r = visible_regions(fragments, faces, {rounded});
  const Verdict v = judge(r, faces);
  EXPECT_EQ(v.overlaps, 0);
  EXPECT_EQ(v.gaps, 0);
  EXPECT_EQ(v.excess, 0);
  EXPECT_EQ(t_junctions(r), 0);
  if (!rounded) EXPECT_EQ(r.filled_pieces, 0u);
}

TEST(VisibleRegions, BspFragmentsOfATorusBesideABoxTileItsPicture) {
  check_bsp_scene(ExactKernel{}, false);
  check_bsp_scene(FilteredKernel{}, true);
}

}  // namespace
}  // namespace sightline
