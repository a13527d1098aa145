// The sampled split choice: axis planes are exact and oriented by +e_axis; the tree of a
// convex mesh is shallow (an autopartition's is a list of depth n); exact orders with axis
// planes pass the sample oracle; scenes where no axis plane can make progress terminate.
#include <sightline/geom/bsp/split_choice.hpp>

#include <gtest/gtest.h>

#include <cmath>

#include <sightline/fuzz/meshes.hpp>
#include <sightline/fuzz/visibility_oracle.hpp>
#include <sightline/geom/bsp/bsp_tree.hpp>
#include <sightline/geom/kernel/kernels.hpp>

namespace sightline {
namespace {

using Q = mpq_class;

template <class K>
Scene<typename K::FT> scene_of(const K& k, const meshes::Mesh& m) {
  Scene<typename K::FT> s;
  for (const auto& f : m.faces) {
    Polygon3<typename K::FT> p;
    for (std::size_t i : f) p.push_back({k.number(m.points[i][0]), k.number(m.points[i][1]), k.number(m.points[i][2])});
    s.polygons.push_back(p);
  }
  return s;
}

BspOptions sampled() {
  BspOptions o;
  o.heuristic = SplitHeuristic::sampled;
  return o;
}

TEST(SplitChoice, AxisPlanesAreExactAndOrientedAlongTheAxis) {
  const ExactKernel k;
  for (int axis = 0; axis < 3; ++axis) {
    const SourcePlane<Q> h = axis_plane(k, axis, Q(7, 3));
    for (int other = 0; other < 3; ++other) {
      Point3<Q> above{Q(-5), Q(11), Q(2)}, on = above, below = above;
      Q* a[3] = {&above.x, &above.y, &above.z};
      Q* o[3] = {&on.x, &on.y, &on.z};
      Q* b[3] = {&below.x, &below.y, &below.z};
      *a[axis] = Q(7, 3) + Q(1, 1000000), *o[axis] = Q(7, 3), *b[axis] = Q(7, 3) - Q(1, 1000000);
      EXPECT_EQ(k.side_of_plane(h.through, above), Sign::positive);
      EXPECT_EQ(k.side_of_plane(h.through, on), Sign::zero);
      EXPECT_EQ(k.side_of_plane(h.through, below), Sign::negative);
      EXPECT_EQ(k.side_of_plane(h.equation, above), Sign::positive);
      EXPECT_EQ(k.side_of_plane(h.equation, on), Sign::zero);
      (void)other;
    }
  }
}

// An icosphere's 320 faces: the autopartition of a convex polyhedron is a list (depth n);
// the sampled choice's tree is shallow: kd-like above the sample size, lists of at most
// `sample` fragments below it (depth 49 here, 54 for 1280 faces), and its exact orders
// pass the oracle.
TEST(SplitChoice, ConvexMeshesGiveShallowTreesWithCorrectOrders) {
  const ExactKernel k;
  meshes::Mesh m = meshes::icosphere(2);
  meshes::quantize(m, 4096);
  const auto scene = scene_of(k, m);
  BspOptions list;
  list.heuristic = SplitHeuristic::input;
  const BspTree<ExactKernel> auto_tree(k, scene, list);
  EXPECT_EQ(auto_tree.stats().depth, scene.polygons.size());  // the degenerate case this fixes
  const BspTree<ExactKernel> tree(k, scene, sampled());
  EXPECT_LE(tree.stats().depth, SampledSplitOptions{}.sample + 2 * static_cast<std::size_t>(std::log2(scene.polygons.size())));
  EXPECT_GT(tree.planes().size(), scene.polygons.size());  // axis planes were chosen
  EXPECT_EQ(oracle::wrong_side_fragments(k, tree), 0u);
  std::vector<oracle::Painted> painted;
  const Point3<Q> eye{Q(9000), Q(7000), Q(13000)};
  for (std::size_t f : tree.back_to_front(eye)) painted.push_back({tree.fragments()[f].source, oracle::rational(k, tree.fragments()[f].polygon)});
  EXPECT_TRUE(oracle::coverage_failures(scene, painted).empty());
  const auto rep = oracle::check_samples(scene, painted, view_from_eye(k, scene, eye), 24);
  EXPECT_EQ(rep.misordered, 0u);
  EXPECT_EQ(rep.uncovered, 0u);
  EXPECT_GT(rep.checked, 400u);
}

// Triangles spanning y ∈ [0, 100] with two of their three points at y = 100: the median
// plane y = 100 has every fragment behind it or in it, so it may not be chosen (its back
// child would be the whole node again: without the check the construction never ends).
// And every polygon in one plane. (Without the check this test never ends.)
TEST(SplitChoice, NoAxisPlaneWithoutProgress) {
  const ExactKernel k;
  meshes::Mesh flat;
  meshes::Mesh fan;
  for (int i = 0; i < 60; ++i) {
    const double y = i, z = (i * 7) % 13;
    flat.points.insert(flat.points.end(), {{0, y, z}, {0, y + 1, z}, {0, y, z + 1}});
    flat.faces.push_back({flat.points.size() - 3, flat.points.size() - 2, flat.points.size() - 1});
    fan.points.insert(fan.points.end(), {{y, 0, z}, {y + 0.5, 100, z}, {y, 100, z + 1}});
    fan.faces.push_back({fan.points.size() - 3, fan.points.size() - 2, fan.points.size() - 1});
  }
  for (const auto& m : {flat, fan}) {
    const auto scene = scene_of(k, m);
    BspOptions only_axis = sampled();
    only_axis.sampled.candidates = 0;  // no polygon plane to fall back on but the first fragment's
    const BspTree<ExactKernel> tree(k, scene, only_axis);
    EXPECT_EQ(tree.fragments().size(), scene.polygons.size() + tree.stats().splits);
    EXPECT_EQ(oracle::wrong_side_fragments(k, tree), 0u);
  }
}

}  // namespace
}  // namespace sightline
