// BSP trees: exact orders pass the sample oracle, fragments cover their sources exactly,
// visible(P, Q) is exact also on splitting planes (the textbook listing's bug), the
// fragment limit is a typed error.
#include <sightline/geom/bsp/bsp_tree.hpp>

#include <gtest/gtest.h>

#include <cstdio>

#include <sightline/fuzz/bsp_scenes.hpp>
#include <sightline/fuzz/visibility_oracle.hpp>
#include <sightline/geom/kernel/kernels.hpp>

namespace sightline {
namespace {

using Q = mpq_class;

using gen::to_scene;

template <class K>
std::vector<oracle::Painted> painted(const K& k, const BspTree<K>& tree, const std::vector<std::size_t>& order) {
  std::vector<oracle::Painted> out;
  for (std::size_t f : order) out.push_back({tree.fragments()[f].source, oracle::rational(k, tree.fragments()[f].polygon)});
  return out;
}

Point3<Q> qpoint(double x, double y, double z) { return {Q(x), Q(y), Q(z)}; }

// Every heuristic, every family, eye points and directions: zero misordered samples, zero
// cracks, zero wrong-side fragments under the exact kernel.
TEST(BspTree, ExactOrdersPassTheOracle) {
  const ExactKernel k;
  std::size_t checked = 0, splits = 0;
  for (int family = 0; family < 3; ++family)
    for (std::uint64_t seed = 0; seed < 6; ++seed) {
      Rng rng(seed * 31 + family);
      const gen::ScenePoints pts = family == 0 ? gen::random_triangles(rng, 8) : family == 1 ? gen::cyclic_sticks(rng) : gen::interpenetrating(rng, 4);
      const auto scene = to_scene(k, pts);
      for (SplitHeuristic h : {SplitHeuristic::input, SplitHeuristic::random, SplitHeuristic::least_splits, SplitHeuristic::balanced,
                                SplitHeuristic::sampled}) {
        BspOptions opt;
        opt.heuristic = h, opt.seed = seed;
        const BspTree<ExactKernel> tree(k, scene, opt);
        splits += tree.stats().splits;
        EXPECT_EQ(oracle::wrong_side_fragments(k, tree), 0u);
        const auto all = painted(k, tree, tree.back_to_front(qpoint(0, 0, 1000)));
        EXPECT_TRUE(oracle::coverage_failures(scene, all).empty());
        const Point3<Q> eye = family == 1 ? qpoint(3, 5, 900) : qpoint(7, -5, 9);
        const auto view = view_from_eye(k, scene, eye);
        const auto rep = oracle::check_samples(scene, painted(k, tree, tree.back_to_front(eye)), view, 12);
        EXPECT_EQ(rep.misordered, 0u) << "family " << family << " seed " << seed;
        EXPECT_EQ(rep.uncovered, 0u);
        checked += rep.checked;
        const Vector3<Q> d{Q(-1, 3), Q(1, 5), Q(-1)};
        const auto dview = view_from_direction(k, d);
        const auto drep = oracle::check_samples(scene, painted(k, tree, tree.back_to_front_direction(d)), dview, 12);
        EXPECT_EQ(drep.misordered, 0u);
        EXPECT_EQ(drep.uncovered, 0u);
        // Front to back is the reverse.
        auto f2b = tree.front_to_back(eye), b2f = tree.back_to_front(eye);
        std::reverse(f2b.begin(), f2b.end());
        EXPECT_EQ(f2b, b2f);
      }
    }
  EXPECT_GT(checked, 10000u);
  EXPECT_GT(splits, 0u);  // the scenes do make the trees split
}

// The painter's sort by depth fails on the cyclic sticks under the exact kernel too: the
// oracle can fail (no test that cannot fail).
TEST(BspTree, OracleCatchesAWrongOrder) {
  const ExactKernel k;
  Rng rng(5);
  const auto scene = to_scene(k, gen::cyclic_sticks(rng));
  const BspTree<ExactKernel> tree(k, scene, {});
  const Point3<Q> eye = qpoint(0, 0, 900);
  auto order = tree.back_to_front(eye);
  std::reverse(order.begin(), order.end());
  const auto rep = oracle::check_samples(scene, painted(k, tree, order), view_from_eye(k, scene, eye), 16);
  EXPECT_GT(rep.misordered, 0u);
}

// Two squares one above the other; the segment from a point on the lower square's plane
// (a splitting plane) to a point above the upper one is blocked. The textbook listing
// sends the search only to P's "side" and misses it when P is on the plane.
TEST(BspTree, VisibleIsExactOnSplittingPlanes) {
  const ExactKernel k;
  Scene<Q> s;
  s.polygons.push_back({qpoint(0, 0, 0), qpoint(4, 0, 0), qpoint(4, 4, 0), qpoint(0, 4, 0)});   // z = 0
  s.polygons.push_back({qpoint(0, 0, 2), qpoint(4, 0, 2), qpoint(4, 4, 2), qpoint(0, 4, 2)});   // z = 2
  s.polygons.push_back({qpoint(9, 0, -3), qpoint(10, 0, -3), qpoint(9, 1, -3)});                  // far away, below
  BspOptions opt;
  opt.heuristic = SplitHeuristic::input;
  const BspTree<ExactKernel> tree(k, s, opt);
  // P on the root's plane (z = 0) outside the square, Q above the upper square.
  EXPECT_FALSE(tree.visible(qpoint(5, 2, 0), qpoint(1, 2, 4)));
  EXPECT_FALSE(tree.visible(qpoint(1, 2, 4), qpoint(5, 2, 0)));
  EXPECT_TRUE(tree.visible(qpoint(6, 2, 0), qpoint(2, 2, 5)));  // passes beside the upper square
  // Both endpoints on the plane z = 0: the open segment crosses the lower square.
  EXPECT_FALSE(tree.visible(qpoint(-1, 2, 0), qpoint(6, 2, 0)));
  // In the plane, beside the square; touching only at an endpoint (the open segment).
  EXPECT_TRUE(tree.visible(qpoint(-1, 5, 0), qpoint(6, 5, 0)));
  EXPECT_TRUE(tree.visible(qpoint(4, 4, 0), qpoint(6, 6, 0)));
  EXPECT_TRUE(tree.visible(qpoint(2, 2, 0), qpoint(2, 2, 1)));  // from the lower square up to below the upper one
  EXPECT_FALSE(tree.visible(qpoint(2, 2, 1), qpoint(2, 2, 3)));
  EXPECT_TRUE(tree.visible(qpoint(6, 2, 1), qpoint(6, 2, 3)));
  // Cells and first hits.
  EXPECT_EQ(tree.locate(qpoint(1, 1, 0)).side, Sign::zero);
  const auto hit = tree.first_hit(qpoint(1, 1, 9), qpoint(1, 1, 8));
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(tree.fragments()[*hit].source, 1u);
  EXPECT_FALSE(tree.first_hit(qpoint(1, 1, 9), qpoint(1, 1, 10)).has_value());
}

// visible() agrees with brute force over the original polygons on random segments, with
// endpoints often on the scene's planes.
TEST(BspTree, VisibleMatchesBruteForce) {
  const ExactKernel k;
  std::size_t blocked = 0, total = 0;
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    Rng rng(seed + 100);
    const auto pts = gen::interpenetrating(rng, 4);
    const auto scene = to_scene(k, pts);
    BspOptions opt;
    opt.heuristic = SplitHeuristic::random, opt.seed = seed;
    const BspTree<ExactKernel> tree(k, scene, opt);
    BspOptions one;
    for (int i = 0; i < 150; ++i) {
      auto pick = [&](bool on_plane) {
        const auto& poly = pts[rng.uniform_int(0, long(pts.size()) - 1)];
        const auto& a = poly[rng.uniform_int(0, 2)];
        const auto& b = poly[rng.uniform_int(0, 2)];
        Q t = on_plane ? Q(rng.uniform_int(0, 4), 4) : Q(rng.uniform_int(-8, 12), 4);
        t.canonicalize();
        return Point3<Q>{Q(a[0]) + t * (Q(b[0]) - a[0]), Q(a[1]) + t * (Q(b[1]) - a[1]) + (on_plane ? 0 : rng.uniform_int(-3, 3)), Q(a[2]) + t * (Q(b[2]) - a[2])};
      };
      const auto p = pick(rng.coin()), q = pick(rng.coin());
      bool brute = true;
      for (std::size_t s = 0; s < scene.polygons.size() && brute; ++s) {
        const BspTree<ExactKernel> single(k, Scene<Q>{{scene.polygons[s]}}, one);
        brute = single.visible(p, q);
      }
      EXPECT_EQ(tree.visible(p, q), brute);
      blocked += brute ? 0 : 1, ++total;
    }
  }
  EXPECT_GT(blocked, 0u);
  EXPECT_LT(blocked, total);
}

TEST(BspTree, FragmentLimitIsATypedError) {
  const ExactKernel k;
  Rng rng(3);
  const auto scene = to_scene(k, gen::random_triangles(rng, 40));
  BspOptions opt;
  opt.heuristic = SplitHeuristic::input, opt.max_fragments = 41;
  try {
    BspTree<ExactKernel> tree(k, scene, opt);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::limit_exceeded);
  }
}

TEST(BspTree, BadPolygonsAreRejected) {
  const ExactKernel k;
  auto code = [&](Scene<Q> s) {
    try {
      BspTree<ExactKernel> t(k, s, {});
    } catch (const Error& e) {
      return e.code();
    }
    return ErrorCode::invalid_json;  // no error
  };
  EXPECT_EQ(code({{{qpoint(0, 0, 0), qpoint(1, 1, 1), qpoint(2, 2, 2)}}}), ErrorCode::degenerate);                     // collinear
  EXPECT_EQ(code({{{qpoint(0, 0, 0), qpoint(1, 0, 0), qpoint(1, 1, 0), qpoint(0, 1, 1)}}}), ErrorCode::bad_argument);  // non-planar
  EXPECT_EQ(code({{{qpoint(0, 0, 0), qpoint(2, 0, 0), qpoint(1, 1, 0), qpoint(2, 2, 0), qpoint(0, 2, 0)}}}), ErrorCode::bad_argument);  // non-convex
  EXPECT_EQ(code({{{qpoint(0, 0, 0), qpoint(1, 0, 0)}}}), ErrorCode::wrong_arity);
}

// Inexact kernels are measured, not asserted: count how their orders fare on the sticks.
// An independent count of wrong-side fragments, written here without the oracle or any
// kernel predicate: every vertex of a fragment against the plane equation n.x + d of each
// ancestor's source, n = (q - p) x (r - p) and d = -n.p in rationals.
template <class K>
std::size_t wrong_side_reference(const K& kernel, const BspTree<K>& tree) {
  std::size_t bad = 0;
  for (std::size_t f = 0; f < tree.fragments().size(); ++f) {
    bool wrong = false;
    for (std::size_t n = tree.fragment_nodes()[f]; tree.nodes()[n].parent != BspTree<K>::none; n = tree.nodes()[n].parent) {
      const auto& node = tree.nodes()[n];
      const auto& h = tree.planes()[tree.nodes()[node.parent].plane].through;
      const auto p = oracle::rational(kernel, h.p), q = oracle::rational(kernel, h.q), r = oracle::rational(kernel, h.r);
      const Q ux = q.x - p.x, uy = q.y - p.y, uz = q.z - p.z, vx = r.x - p.x, vy = r.y - p.y, vz = r.z - p.z;
      const Q nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
      const Q d = -(nx * p.x + ny * p.y + nz * p.z);
      const int want = node.side_in_parent == Sign::positive ? 1 : -1;
      for (const auto& v3 : tree.fragments()[f].polygon) {
        const auto v = oracle::rational(kernel, v3);
        const int s = sgn(Q(nx * v.x + ny * v.y + nz * v.z + d));
        if (s != 0 && s != want) wrong = true;
      }
    }
    bad += wrong;
  }
  return bad;
}

// Inexact kernels are measured, and the measurement is checked: the oracle's wrong-side
// count equals the independent count above, the same measurement of the exact tree finds
// nothing (no false alarms), and on these near-degenerate scenes float's tree does go wrong
// (the measurement is not blind).
TEST(BspTree, InexactKernelsAreMeasured) {
  const FloatKernel fk;
  const ExactKernel k;
  std::size_t mis = 0, wrong = 0, checked = 0;
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    Rng rng(seed);
    const auto pts = gen::interpenetrating(rng, 4);
    const auto fscene = to_scene(fk, pts);
    const BspTree<FloatKernel> tree(fk, fscene, {});
    const std::size_t w = oracle::wrong_side_fragments(fk, tree);
    EXPECT_EQ(w, wrong_side_reference(fk, tree)) << "seed " << seed;
    wrong += w;
    const auto scene = to_scene(k, pts);
    const Point3<float> eye{7, -5, 90};
    const auto view = view_from_eye(k, scene, qpoint(7, -5, 90));
    const auto rep = oracle::check_samples(scene, painted(fk, tree, tree.back_to_front(eye)), view, 8);
    mis += rep.misordered;
    checked += rep.checked;
    // The control: the exact tree of the same scene, measured the same way.
    const BspTree<ExactKernel> exact(k, scene, {});
    EXPECT_EQ(oracle::wrong_side_fragments(k, exact), 0u);
    EXPECT_EQ(wrong_side_reference(k, exact), 0u);
    EXPECT_EQ(oracle::check_samples(scene, painted(k, exact, exact.back_to_front(qpoint(7, -5, 90))), view, 8).misordered, 0u);
  }
  RecordProperty("float_misordered_samples", std::to_string(mis));
  RecordProperty("float_wrong_side_fragments", std::to_string(wrong));
  std::printf("[ measured ] float: %zu misordered of %zu samples, %zu wrong-side fragments\n", mis, checked, wrong);
  EXPECT_GT(checked, 0u);
  EXPECT_GT(mis + wrong, 0u) << "float is known to go wrong on interpenetrating scenes";
}

}  // namespace
}  // namespace sightline
