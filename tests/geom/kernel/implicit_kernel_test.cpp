// The implicit kernel (geom/kernel/implicit_kernel.hpp) against the exact kernel, the
// independent reference (GMP rationals constructed coordinate by coordinate by
// geom/cut.hpp, decided by rational predicates): the same BSP tree (node planes, children,
// the fragments at each node) with equal rational vertices, the same back-to-front and
// front-to-back orders, on every generated family, every split heuristic, and on a
// degenerate family (a pencil of planes through one line, where constructed vertices lie
// exactly on later splitting planes, so the indirect predicates must decide zeros).
// to_double is the correctly rounded exact point. V(P, Q) and the first hit through the
// tree, decided from the fragments' edge labels, equal the exact tree's and the brute-force
// exact V of geom/ray (an independent algorithm: segment against every source triangle).
#include <sightline/geom/kernel/implicit_kernel.hpp>

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include <sightline/fuzz/bsp_scenes.hpp>
#include <sightline/fuzz/meshes.hpp>
#include <sightline/fuzz/visibility_oracle.hpp>
#include <sightline/geom/bsp/bsp_tree.hpp>
#include <sightline/geom/kernel/kernels.hpp>
#include <sightline/geom/ray/scene_queries.hpp>
#include <sightline/predicates/indirect.hpp>
#include <sightline/predicates/rounding.hpp>

#include "../../sanitizers.hpp"

namespace sightline {
namespace {

using Q = mpq_class;

// A pencil: `pages` triangles whose planes all contain the line through (0,0,0) and
// (1, 0.5, 0.25), and `crossers` triangles crossing that line. A crosser split by two pages
// gets a vertex on the line (a three-plane point), which lies exactly on every other page.
gen::ScenePoints pencil(Rng& rng, std::size_t pages, std::size_t crossers) {
  gen::ScenePoints s;
  for (std::size_t i = 0; i < pages; ++i) {
    const double a = float(rng.uniform(-1, 1)), b = float(rng.uniform(-1, 1)), c = float(rng.uniform(-1, 1));
    s.push_back({{0.0, 0.0, 0.0}, {1.0, 0.5, 0.25}, {a, b, c}});
  }
  for (std::size_t i = 0; i < crossers; ++i) {
    const double t = float(rng.uniform(0.2, 0.8));
    gen::ScenePoints::value_type tri;
    for (int v = 0; v < 3; ++v)
      tri.push_back({float(t + rng.uniform(-0.6, 0.6)), float(t / 2 + rng.uniform(-0.6, 0.6)), float(t / 4 + rng.uniform(-0.6, 0.6))});
    s.push_back(tri);
  }
  return s;
}

struct Counts {
  std::size_t scenes = 0, splits = 0, constructed = 0, tpi = 0;
  std::size_t segments = 0, blocked = 0, in_plane_blocked = 0, hits = 0, hits_on_split_fragments = 0;
};

// The two trees are equal: same nodes, and each fragment has the same source and the
// same exact vertices, in order.
void expect_same_tree(const ImplicitKernel& ik, const BspTree<ImplicitKernel>& it, const BspTree<ExactKernel>& et,
                      const std::string& where, Counts& counts) {
  ASSERT_EQ(it.nodes().size(), et.nodes().size()) << where;
  for (std::size_t n = 0; n < it.nodes().size(); ++n) {
    const auto& a = it.nodes()[n];
    const auto& b = et.nodes()[n];
    EXPECT_EQ(a.plane, b.plane) << where;
    EXPECT_EQ(a.front, b.front) << where;
    EXPECT_EQ(a.back, b.back) << where;
    EXPECT_EQ(a.fragments, b.fragments) << where;
  }
  ASSERT_EQ(it.fragments().size(), et.fragments().size()) << where;
  for (std::size_t f = 0; f < it.fragments().size(); ++f) {
    const auto& a = it.fragments()[f];
    const auto& b = et.fragments()[f];
    EXPECT_EQ(a.source, b.source) << where;
    ASSERT_EQ(a.polygon.size(), b.polygon.size()) << where << " fragment " << f;
    for (std::size_t v = 0; v < a.polygon.size(); ++v) {
      const Point3<Q> p = ik.to_rational(a.polygon[v]);
      const Point3<Q>& q = b.polygon[v];
      EXPECT_TRUE(p.x == q.x && p.y == q.y && p.z == q.z) << where << " fragment " << f << " vertex " << v;
      if (a.polygon[v].kind != ImplicitPoint3::Kind::input) {
        ++counts.constructed;
        counts.tpi += a.polygon[v].kind == ImplicitPoint3::Kind::tpi;
        // to_double: each coordinate of the exact point rounded once to nearest.
        const Point3<double> d = ik.to_double(a.polygon[v]);
        EXPECT_EQ(d.x, round_to_double(q.x));
        EXPECT_EQ(d.y, round_to_double(q.y));
        EXPECT_EQ(d.z, round_to_double(q.z));
      }
    }
  }
  counts.splits += et.stats().splits;
}

// Segments (p, q) for V(P, Q): random ones, ones through the scene's vertices and edge
// midpoints (exact: the scenes' coordinates are floats, so v ± d is exact for d = 2^-4..2^-6),
// and ones lying in a polygon's plane: between points of that plane made exactly from its
// vertices (vertices, edge midpoints, reflections of a vertex in another), so along edges,
// through the inside, touching at one point, ending on the boundary, or missing it; and the
// line through a vertex parallel to the opposite edge (touching the triangle at the vertex
// only, when its ends are exact).
std::vector<std::pair<Point3<double>, Point3<double>>> segments_for(const gen::ScenePoints& pts, Rng& rng, std::size_t spread) {
  std::vector<std::pair<Point3<double>, Point3<double>>> out;
  const Point3<double> d{0.0625, -0.03125, 0.015625};
  auto plus = [](const Point3<double>& a, const Point3<double>& b) { return Point3<double>{a.x + b.x, a.y + b.y, a.z + b.z}; };
  auto minus = [](const Point3<double>& a, const Point3<double>& b) { return Point3<double>{a.x - b.x, a.y - b.y, a.z - b.z}; };
  auto mid = [](const Point3<double>& a, const Point3<double>& b) { return Point3<double>{(a.x + b.x) / 2, (a.y + b.y) / 2, (a.z + b.z) / 2}; };
  auto reflect = [&](const Point3<double>& a, const Point3<double>& b) { return minus(plus(a, a), b); };  // 2a − b
  // `spread` polygons spread over the scene, and its last eight (a box after a mesh: faces
  // in the planes x, y and z = constant, so every projection axis of the coplanar case).
  std::vector<std::size_t> chosen;
  for (std::size_t i = 0; i < pts.size(); i += pts.size() / spread + 1) chosen.push_back(i);
  for (std::size_t i = pts.size() > 8 ? pts.size() - 8 : 0; i < pts.size(); ++i)
    if (chosen.back() < i) chosen.push_back(i);
  for (std::size_t i : chosen) {
    const auto point = [](const std::array<double, 3>& v) { return Point3<double>{v[0], v[1], v[2]}; };
    const Point3<double> a = point(pts[i][0]), b = point(pts[i][1]), c = point(pts[i][2]);
    const Point3<double> e = mid(a, b), m = mid(b, c);
    out.push_back({plus(a, d), minus(a, d)});
    out.push_back({plus(e, d), minus(e, d)});
    const Point3<double> half_bc = mid(minus(b, c), Point3<double>{0, 0, 0});
    out.push_back({plus(a, half_bc), minus(a, half_bc)});
    const std::vector<Point3<double>> in_plane{a, b, c, e, m, mid(a, c), reflect(a, b), reflect(b, c), reflect(c, a), reflect(a, m), reflect(m, a)};
    for (int r = 0; r < 12; ++r) {
      const auto u = std::size_t(rng.uniform_int(0, 10)), v = std::size_t(rng.uniform_int(0, 10));
      if (u != v) out.push_back({in_plane[u], in_plane[v]});
    }
  }
  for (int r = 0; r < 24; ++r) {
    Point3<double> p{float(rng.uniform(-2, 2)), float(rng.uniform(-2, 2)), float(rng.uniform(-2, 2))};
    Point3<double> q{float(rng.uniform(-2, 2)), float(rng.uniform(-2, 2)), float(rng.uniform(-2, 2))};
    out.push_back({p, q});
  }
  return out;
}

// V(P, Q) and first hits through the implicit tree against the exact tree and the
// brute-force exact V.
void compare_queries(const BspTree<ImplicitKernel>& it, const BspTree<ExactKernel>& et, const RayScene<ExactKernel>& brute,
                     const gen::ScenePoints& pts, const std::string& where, Counts& counts, std::size_t spread = 8) {
  Rng rng(pts.size() * 7 + 1);
  const auto rational = [](const Point3<double>& p) { return Point3<Q>{p.x, p.y, p.z}; };
  for (const auto& [p, q] : segments_for(pts, rng, spread)) {
    if (p.x == q.x && p.y == q.y && p.z == q.z) continue;
    const bool exact = brute.visible(rational(p), rational(q), BumpPolicy::none, Q(0));
    EXPECT_EQ(it.visible(p, q), exact) << where << " segment (" << p.x << " " << p.y << " " << p.z << ") (" << q.x << " " << q.y << " "
                                       << q.z << ")";
    EXPECT_EQ(et.visible(rational(p), rational(q)), exact) << where;
    ++counts.segments;
    counts.blocked += !exact;
    const ImplicitKernel ik;
    bool in_plane = false;
    for (const auto& poly : pts) {
      const Point3<double> a{poly[0][0], poly[0][1], poly[0][2]}, b{poly[1][0], poly[1][1], poly[1][2]}, c{poly[2][0], poly[2][1], poly[2][2]};
      in_plane = in_plane || (ik.orient3d(a, b, c, p) == Sign::zero && ik.orient3d(a, b, c, q) == Sign::zero);
    }
    counts.in_plane_blocked += in_plane && !exact;
    // The ray from p through q.
    const auto hit = it.first_hit(p, q);
    EXPECT_EQ(hit, et.first_hit(rational(p), rational(q))) << where;
    if (hit) {
      ++counts.hits;
      for (const auto& e : it.fragments()[*hit].edges) {
        if (e.plane != nullptr) {
          ++counts.hits_on_split_fragments;
          break;
        }
      }
    }
  }
}

void compare_on(const gen::ScenePoints& pts, const std::string& name, Counts& counts) {
  const ImplicitKernel ik;
  const ExactKernel ek;
  const auto iscene = gen::to_scene(ik, pts);
  const auto escene = gen::to_scene(ek, pts);
  const RayScene<ExactKernel> brute(ek, escene, {RayMethod::exact});
  for (SplitHeuristic h : {SplitHeuristic::input, SplitHeuristic::random, SplitHeuristic::least_splits, SplitHeuristic::balanced,
                           SplitHeuristic::sampled}) {
    BspOptions opt;
    opt.heuristic = h, opt.seed = 3;
    const std::string where = name + " heuristic " + std::to_string(int(h));
    const BspTree<ImplicitKernel> it(ik, iscene, opt);
    const BspTree<ExactKernel> et(ek, escene, opt);
    expect_same_tree(ik, it, et, where, counts);
    EXPECT_EQ(oracle::wrong_side_fragments(ik, it), 0u) << where;
    for (const auto& eye : {Point3<double>{0.25, -3.5, 7.0}, Point3<double>{0.5, 0.25, 0.125}, Point3<double>{-9, 2, -1}}) {
      const Point3<Q> qeye{eye.x, eye.y, eye.z};
      EXPECT_EQ(it.back_to_front(eye), et.back_to_front(qeye)) << where;
      EXPECT_EQ(it.front_to_back(eye), et.front_to_back(qeye)) << where;
      const Vector3<double> d{eye.x, eye.y, eye.z};
      EXPECT_EQ(it.back_to_front_direction(d), et.back_to_front_direction(Vector3<Q>{qeye.x, qeye.y, qeye.z})) << where;
    }
    // (The queries on two of the heuristics' trees: the others make trees of the same kinds.)
    if (h == SplitHeuristic::input || h == SplitHeuristic::least_splits) compare_queries(it, et, brute, pts, where, counts);
    ++counts.scenes;
  }
}

TEST(ImplicitKernel, BspEqualsExactOnEveryFamily) {
  Counts counts;
  for (int family = 0; family < 3; ++family)
    for (std::uint64_t seed = 0; seed < test::sanitized_share<std::uint64_t>(12, 2); ++seed) {
      Rng rng(seed * 131 + family);
      const gen::ScenePoints pts = family == 0   ? gen::random_triangles(rng, 2 + seed % 7)
                                   : family == 1 ? gen::cyclic_sticks(rng)
                                                 : gen::interpenetrating(rng, 2 + seed % 3);
      compare_on(pts, "family " + std::to_string(family) + " seed " + std::to_string(seed), counts);
    }
  // The comparison saw splits, cut points and cuts of cuts.
  EXPECT_GT(counts.splits, 100u);
  EXPECT_GT(counts.constructed, 200u);
  EXPECT_GT(counts.tpi, 10u);
  // The queries saw both answers, segments in a polygon's plane, and hits on split fragments.
  EXPECT_GT(counts.blocked, counts.segments / 10);
  EXPECT_LT(counts.blocked, counts.segments - counts.segments / 10);
  EXPECT_GT(counts.in_plane_blocked, 100u);
  EXPECT_GT(counts.hits_on_split_fragments, 100u);
}

// Vertices exactly on later planes: the indirect predicates' exact stages must decide.
TEST(ImplicitKernel, BspEqualsExactOnAPencilOfPlanes) {
  Counts counts;
  indirect::stats = {};
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    Rng rng(seed + 500);
    compare_on(pencil(rng, 3 + seed % 3, 1 + seed % 2), "pencil seed " + std::to_string(seed), counts);
  }
  EXPECT_GT(counts.tpi, 10u);
  EXPECT_GT(indirect::stats.expansion_fallbacks + indirect::stats.gmp_fallbacks, 0u);  // exact zeros were decided
}

// The sampled split choice appends axis planes during the build; implicit vertices refer
// to planes by address, so the tree moves their references when the planes move to a
// larger vector. Scenes large enough for many axis planes (several such moves), a closed
// torus (render's default heuristic on a mesh) and a random soup with many splits.
TEST(ImplicitKernel, SampledAxisPlanesEqualExact) {
  const ImplicitKernel ik;
  const ExactKernel ek;
  std::vector<std::pair<std::string, gen::ScenePoints>> scenes;
  Rng rng(77);
  scenes.push_back({"random 40", gen::random_triangles(rng, 40)});
  for (const meshes::Mesh& m : {meshes::torus(24, 12), meshes::joined(meshes::torus(16, 8), meshes::box({-0.5, -0.5, -2}, {0.5, 0.5, -1}))}) {
    gen::ScenePoints mesh;
    for (const auto& f : m.faces) mesh.push_back({m.points[f[0]], m.points[f[1]], m.points[f[2]]});
    scenes.push_back({"mesh of " + std::to_string(mesh.size()), mesh});
  }
  std::size_t axis_planes = 0;
  Counts counts;
  for (const auto& [name, pts] : scenes) {
    BspOptions opt;
    opt.heuristic = SplitHeuristic::sampled;
    const BspTree<ImplicitKernel> it(ik, gen::to_scene(ik, pts), opt);
    const BspTree<ExactKernel> et(ek, gen::to_scene(ek, pts), opt);
    expect_same_tree(ik, it, et, name, counts);
    EXPECT_EQ(oracle::wrong_side_fragments(ik, it), 0u) << name;
    const Point3<double> eye{3.25, -2.5, 4.0};
    EXPECT_EQ(it.back_to_front(eye), et.back_to_front(Point3<Q>{eye.x, eye.y, eye.z})) << name;
    // V(P, Q) on the torus beside the box (its faces and two others: the exact tree's queries
    // are slow on these trees).
    if (&pts == &scenes.back().second)
      compare_queries(it, et, RayScene<ExactKernel>(ek, gen::to_scene(ek, pts), {RayMethod::exact}), pts, name, counts, 2);
    axis_planes += it.planes().size() - pts.size();
  }
  EXPECT_GT(axis_planes, 40u);  // past the first capacity (sources + 16), so the planes moved at least twice
  EXPECT_GT(counts.tpi, 10u);
}

TEST(ImplicitKernel, IsRegisteredAsAKernel) {
  static_assert(Kernel<ImplicitKernel> && ImplicitPoints<ImplicitKernel>);
  static_assert(!ImplicitPoints<DoubleKernel> && !ImplicitPoints<FilteredKernel>);
  static_assert(std::is_same_v<PointOf3<DoubleKernel>, Point3<double>>);
  EXPECT_EQ(ImplicitKernel{}.name(), "implicit");
  // Inputs that are not doubles round to nearest and say so, as in filtered.
  bool inexact = false;
  EXPECT_EQ(ImplicitKernel{}.number(Q(1, 3), &inexact), 1.0 / 3.0);
  EXPECT_TRUE(inexact);
}

}  // namespace
}  // namespace sightline
