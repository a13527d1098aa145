// fuzz/visibility_oracle.hpp: the exact sample oracle judges an eye far away relative to the
// scene (2^62 against polygons of 2^-7, or coordinates from 2^-136 to 2^103) by the rays it
// means to cast. Its perspective rays used to be aimed through their point at depth 1, which
// rounding to doubles (for the filtered fast path) moved by up to an ulp of the eye's
// coordinates: every ray then went elsewhere, the screen-box culling still tested the
// intended sample, and correct exact orders (the libFuzzer reproducers of depth_sort and
// bsp_order in docs/fuzzing-open-violations.md) were reported misordered and uncovered.
#include <sightline/fuzz/visibility_oracle.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <vector>

#include <sightline/geom/bsp/bsp_tree.hpp>
#include <sightline/geom/depth_sort/newell.hpp>
#include <sightline/geom/kernel/exact_kernel.hpp>

namespace sightline {
namespace {

using Q = mpq_class;

Q hex(const char* s) { return Q(std::strtod(s, nullptr)); }  // hex floats are exact doubles

struct HexPoint {
  const char* x;
  const char* y;
  const char* z;
};
Point3<Q> point(const HexPoint& p) { return {hex(p.x), hex(p.y), hex(p.z)}; }

Scene<Q> scene_of(const std::vector<std::vector<HexPoint>>& polys) {
  Scene<Q> s;
  for (const auto& poly : polys) {
    Polygon3<Q> p;
    for (const auto& v : poly) p.push_back(point(v));
    s.polygons.push_back(p);
  }
  return s;
}

std::vector<oracle::Painted> painted(const std::vector<Fragment<Q>>& frags) {
  std::vector<oracle::Painted> out;
  for (const auto& f : frags) out.push_back({f.source, f.polygon});
  return out;
}

std::vector<oracle::Painted> reversed(std::vector<oracle::Painted> p) {
  std::reverse(p.begin(), p.end());
  return p;
}

// Two parallel squares 2^-7 apart, the near one half as wide, and an eye 3 · 2^60 away on
// their axis: far-then-near is right on every sample, near-then-far wrong on the samples
// inside the near square: 4 × 4 of 8 × 8. (Before the fix the rays, rounded at the eye's
// magnitude, piled onto a few directions, and 32 samples were misordered.)
TEST(VisibilityOracle, FarEyeJudgesTheRaysItMeans) {
  const ExactKernel k;
  const Scene<Q> scene = scene_of({
      {{"-0x1p-7", "-0x1p-7", "0x1p-7"}, {"0x1p-7", "-0x1p-7", "0x1p-7"}, {"0x1p-7", "0x1p-7", "0x1p-7"}, {"-0x1p-7", "0x1p-7", "0x1p-7"}},
      {{"-0x1p-8", "-0x1p-8", "0"}, {"0x1p-8", "-0x1p-8", "0"}, {"0x1p-8", "0x1p-8", "0"}, {"-0x1p-8", "0x1p-8", "0"}},
  });
  const View<Q> view = view_from_eye(k, scene, Point3<Q>{Q(0), Q(0), hex("-0x1.8p+61")});
  const std::vector<oracle::Painted> far_first = {{0, scene.polygons[0]}, {1, scene.polygons[1]}};
  const auto good = oracle::check_samples(scene, far_first, view, 8);
  EXPECT_EQ(good.checked, 64u);  // the nudged grid puts no sample on an edge
  EXPECT_EQ(good.misordered, 0u);
  EXPECT_EQ(good.uncovered, 0u);
  const auto bad = oracle::check_samples(scene, reversed(far_first), view, 8);
  EXPECT_EQ(bad.misordered, 16u);
  EXPECT_EQ(bad.uncovered, 0u);
}

// docs/fuzzing-open-violations.md, depth_sort: Newell's exact order of three small
// triangles seen from 1.5 · 2^62 away (five splits and a BSP fallback) is right.
TEST(VisibilityOracle, DepthSortReproducerFarEye) {
  const ExactKernel k;
  const Scene<Q> scene = scene_of({
      {{"0x1.4p-10", "-0x1.8p-7", "-0x1.4p-10"}, {"-0x1.18p-7", "-0x1.ep-9", "-0x1.cp-9"}, {"0x1.4p-9", "0x1.9p-7", "0x1.6p-8"}},
      {{"0x1.2p-8", "0x1.6p-7", "0x1.48p-7"}, {"-0x1.c8p-7", "-0x1.8p-7", "-0x1.ep-9"}, {"0x1.6p-7", "0x1.8p-11", "-0x1p-9"}},
      {{"0x1.ap-8", "0x1.bp-7", "-0x1.48p-7"}, {"-0x1.bp-7", "-0x1.1p-8", "0x0p+0"}, {"0x1p-10", "-0x1.c8p-7", "0x1.d8p-7"}},
  });
  const View<Q> view = view_from_eye(k, scene, point({"0x1.f7f15p-128", "0x1.79a6ep-108", "-0x1.7e58c8p+62"}));
  const auto r = newell_sort(k, scene, view);
  const auto p = painted(r.fragments);
  EXPECT_TRUE(oracle::coverage_failures(scene, p).empty());
  const auto rep = oracle::check_samples(scene, p, view, 7);
  EXPECT_EQ(rep.misordered, 0u);  // was 7
  EXPECT_EQ(rep.uncovered, 0u);   // was 14
  EXPECT_GE(rep.checked, 40u);
  EXPECT_GT(oracle::check_samples(scene, reversed(p), view, 7).misordered, 0u);
}

// docs/fuzzing-open-violations.md, bsp_order: a BSP tree (input order) of coordinates from
// 2^-136 to 2^103 seen from an eye at 2^83 is right.
TEST(VisibilityOracle, BspOrderReproducerHugeExponentRange) {
  const ExactKernel k;
  const Scene<Q> scene = scene_of({
      {{"0x1.a973ap-2", "-0x1.379f4ap-1", "-0x1.80ce34p-2"}, {"0x1.dd7708p-3", "0x1.32049cp-2", "-0x1.da698p-2"}, {"0x1.0bd49ep-1", "0x1.997574p-2", "-0x1.c9a06p-5"}},
      {{"-0x1.ee2378p-2", "-0x1.c9eafcp-2", "0x1.4d8e8p-1"}, {"0x1.86a68p-3", "0x1.724d04p-2", "0x1.d473e6p-1"}, {"0x1.6b783ep-1", "-0x1.459344p-2", "-0x1.251c98p-2"}},
      {{"-0x1.8da9dp-1", "-0x1.4ce716p-1", "-0x1.38e838p-1"}, {"0x1.05a02p-3", "0x1.8edc8cp-1", "0x1.6ce694p-1"}, {"-0x1.0e7c88p-3", "-0x1.82b7dp-1", "0x1.2cdec8p-2"}},
      {{"0x1.e50b1p-3", "-0x1.bc1d38p-2", "0x1.32bc5cp-1"}, {"-0x1.36adfp-4", "0x1.c311c8p-1", "-0x1.ee35dp-2"}, {"0x1.e6d274p-2", "-0x1.3bdecp-1", "0x1.097816p-1"}},
      {{"0x1.1988b2p-51", "0x1.e67d72p-12", "-0x1.3e7ed4p-7"}, {"-0x1.447e6ap+20", "-0x1.997d44p-99", "0x1.7d24p-134"}, {"0x0p+0", "0x0p+0", "-0x1.dp+42"}},
      {{"0x1.8c7c04p+93", "0x1.947e8ep+103", "0x1.887e6cp-3"}, {"0x1.d17c0ep+56", "0x1.c97e82p+95", "0x1.f4bp-136"}, {"0x0p+0", "0x0p+0", "-0x1.1p-116"}},
  });
  const Point3<Q> eye = point({"-0x1.c97b36p-110", "0x1.d07ec2p-74", "0x1.757deep+83"});
  BspOptions o;
  o.heuristic = SplitHeuristic::input;
  o.seed = 682;
  o.candidates = 4;
  const BspTree<ExactKernel> tree(k, scene, o);
  std::vector<oracle::Painted> p;
  for (std::size_t f : tree.back_to_front(eye)) p.push_back({tree.fragments()[f].source, tree.fragments()[f].polygon});
  EXPECT_TRUE(oracle::coverage_failures(scene, p).empty());
  const View<Q> view = view_from_eye(k, scene, eye);
  const auto rep = oracle::check_samples(scene, p, view, 7);
  EXPECT_EQ(rep.misordered, 0u);
  EXPECT_EQ(rep.uncovered, 0u);  // was 28
  EXPECT_GE(rep.checked, 40u);
}

}  // namespace
}  // namespace sightline
