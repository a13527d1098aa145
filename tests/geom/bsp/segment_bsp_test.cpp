// geom/bsp/segment_bsp.hpp: under the exact kernel, the back-to-front order is right for
// every sample ray from the eye (the fragment painted last is the nearest one it meets),
// cut points lie exactly on their source's line and the fragments of a segment tile it.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <utility>
#include <vector>

#include <sightline/fuzz/rng.hpp>
#include <sightline/geom/bsp/segment_bsp.hpp>
#include <sightline/geom/kernel/kernels.hpp>

namespace {

using namespace sightline;
using Q = mpq_class;
using P2 = Point2<Q>;
using S2 = Segment2<Q>;

// Segments with endpoints on a small integer grid: shared endpoints, collinear segments
// and endpoints exactly on other segments' lines are common.
std::vector<S2> grid_segments(Rng& rng, int n, int grid) {
  std::vector<S2> out;
  while (static_cast<int>(out.size()) < n) {
    const P2 a{Q(rng.uniform_int(-grid, grid)), Q(rng.uniform_int(-grid, grid))};
    const P2 b{Q(rng.uniform_int(-grid, grid)), Q(rng.uniform_int(-grid, grid))};
    if (a.x != b.x || a.y != b.y) out.push_back({a, b});
  }
  return out;
}

Q cross(const Q& ax, const Q& ay, const Q& bx, const Q& by) { return ax * by - ay * bx; }

TEST(SegmentBsp, ExactOrderIsRightForEverySampleRay) {
  ExactKernel k;
  Rng rng(5);
  int checked = 0;
  for (int scene = 0; scene < 40; ++scene) {
    const auto segments = grid_segments(rng, 12, 6);
    const SegmentBsp<ExactKernel> tree(k, segments);
    P2 eye{Q(rng.uniform_int(-16, 16), 2), Q(rng.uniform_int(-16, 16), 2)};
    eye.x.canonicalize();  // GMP needs canonical rationals
    eye.y.canonicalize();
    const auto order = tree.back_to_front(eye);
    for (int r = 0; r < 64; ++r) {
      const Q dx(rng.uniform_int(-50, 50)), dy(rng.uniform_int(-50, 50));
      if (dx == 0 && dy == 0) continue;
      bool any = false;
      Q nearest, last_painted;
      for (const auto& f : order) {
        const Q ex = f.segment.b.x - f.segment.a.x, ey = f.segment.b.y - f.segment.a.y;
        const Q den = cross(dx, dy, ex, ey);
        if (den == 0) continue;  // parallel: the ray meets it in no point or along it (edge-on)
        const Q px = f.segment.a.x - eye.x, py = f.segment.a.y - eye.y;
        const Q t = cross(px, py, ex, ey) / den, s = cross(px, py, dx, dy) / den;
        // Hits at a fragment's endpoint are boundary samples (a ray along a splitting line
        // through the eye touches fragments of both sides there): skipped, like the 3D oracle.
        if (t <= 0 || s <= 0 || s >= 1) continue;
        if (!any || t < nearest) nearest = t;
        last_painted = t;
        any = true;
      }
      if (!any) continue;
      EXPECT_EQ(last_painted, nearest) << "scene " << scene << " ray " << r;
      ++checked;
    }
  }
  EXPECT_GT(checked, 500);
}

TEST(SegmentBsp, FragmentsTileTheirSourcesExactly) {
  ExactKernel k;
  Rng rng(9);
  std::size_t splits = 0;
  for (int scene = 0; scene < 30; ++scene) {
    const auto segments = grid_segments(rng, 15, 5);
    const SegmentBsp<ExactKernel> tree(k, segments);
    splits += tree.stats().splits;
    EXPECT_EQ(tree.stats().fragments, segments.size() + tree.stats().splits);
    std::map<std::size_t, std::vector<std::pair<Q, Q>>> pieces;
    for (const auto& f : tree.back_to_front(P2{Q(1, 3), Q(2, 7)})) {
      const S2& src = segments[f.source];
      EXPECT_EQ(k.orient2d(src.a, src.b, f.segment.a), Sign::zero);
      EXPECT_EQ(k.orient2d(src.a, src.b, f.segment.b), Sign::zero);
      const Q ux = src.b.x - src.a.x, uy = src.b.y - src.a.y, len2 = ux * ux + uy * uy;
      auto param = [&](const P2& p) { return Q(((p.x - src.a.x) * ux + (p.y - src.a.y) * uy) / len2); };
      Q s0 = param(f.segment.a), s1 = param(f.segment.b);
      if (s1 < s0) std::swap(s0, s1);
      pieces[f.source].push_back({s0, s1});
    }
    ASSERT_EQ(pieces.size(), segments.size());
    for (auto& [source, iv] : pieces) {
      std::sort(iv.begin(), iv.end());
      EXPECT_EQ(iv.front().first, 0) << source;
      EXPECT_EQ(iv.back().second, 1) << source;
      for (std::size_t i = 0; i + 1 < iv.size(); ++i) EXPECT_EQ(iv[i].second, iv[i + 1].first) << source;
    }
  }
  EXPECT_GT(splits, 30u);
}

TEST(SegmentBsp, BadInputIsATypedError) {
  const P2 a{Q(0), Q(0)}, b{Q(1), Q(0)};
  try {
    SegmentBsp<ExactKernel> tree(ExactKernel{}, {{a, b}, {b, b}});
    FAIL() << "a point segment was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::degenerate);
  }
  // Crossing segments make fragments; a limit below what they need is a clear error.
  Rng rng(3);
  const auto many = grid_segments(rng, 40, 8);
  try {
    SegmentBsp<ExactKernel> tree(ExactKernel{}, many, {41});
    FAIL() << "the fragment limit was not enforced";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::limit_exceeded);
  }
  EXPECT_TRUE(SegmentBsp<ExactKernel>(ExactKernel{}, {}).back_to_front(a).empty());
}

}  // namespace
