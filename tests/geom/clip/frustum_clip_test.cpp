// geom/clip/frustum_clip.hpp: homogeneous clipping, exact under the exact kernel, correct
// for vertices with w <= 0, attributes perspective-correct (linear in clip space).
#include <gtest/gtest.h>

#include <sightline/fuzz/rng.hpp>
#include <sightline/geom/clip/frustum_clip.hpp>
#include <sightline/geom/kernel/kernels.hpp>

namespace {

using namespace sightline;
using Q = mpq_class;
using P4 = Point4<Q>;

bool inside(const ExactKernel& k, const P4& p, DepthRange depth) {
  for (int plane = 0; plane < 6; ++plane)
    if (frustum_side(k, p, plane, depth) == Sign::negative) return false;
  return true;
}

// A triangle with one vertex behind the eye (w < 0): the result is inside the clip
// volume, and dividing by w (> 0 for every output vertex but the degenerate origin) is safe.
TEST(FrustumClip, VertexBehindTheEye) {
  ExactKernel k;
  const auto poly = make_clip_polygon(k, std::vector<P4>{{Q(0), Q(0), Q(1, 2), Q(1)}, {Q(1, 2), Q(0), Q(1, 2), Q(1)}, {Q(0), Q(0), Q(-3), Q(-2)}});
  for (auto depth : {DepthRange::gl, DepthRange::zero_to_one}) {
    const auto out = clip_frustum(k, poly, {depth});
    ASSERT_GE(out.size(), 3u);
    for (const auto& v : out) {
      EXPECT_TRUE(inside(k, v.point, depth));
      EXPECT_EQ(k.sign(v.point.w), Sign::positive);
    }
  }
}

// The same polygon with its w negated everywhere stands for the same points projectively,
// but lies entirely behind the eye: clipped away (the divide-first listing keeps it).
TEST(FrustumClip, AllBehindTheEyeIsEmpty) {
  ExactKernel k;
  const auto poly = make_clip_polygon(k, std::vector<P4>{{Q(0), Q(0), Q(0), Q(-1)}, {Q(1, 2), Q(0), Q(0), Q(-1)}, {Q(0), Q(1, 2), Q(0), Q(-1)}});
  EXPECT_TRUE(clip_frustum(k, poly).empty());
}

// Random triangles in clip space, attribute a linear function of (x, y, z, w): every
// output vertex is inside and carries exactly that function (perspective-correct after
// the divide, since a/w is then the projective interpolation).
TEST(FrustumClip, ExactInsideAndLinearAttributes) {
  ExactKernel k;
  Rng rng(21);
  auto f = [](const P4& p) { return Q(2 * p.x - p.y + p.z / 3 + 5 * p.w); };
  int nonempty = 0;
  for (int iter = 0; iter < 300; ++iter) {
    std::vector<P4> pts;
    std::vector<std::vector<Q>> attrs;
    for (int i = 0; i < 3; ++i) {
      pts.push_back({Q(rng.uniform(-3, 3)), Q(rng.uniform(-3, 3)), Q(rng.uniform(-3, 3)), Q(rng.uniform(-1, 3))});
      attrs.push_back({f(pts.back())});
    }
    const auto depth = iter % 2 ? DepthRange::gl : DepthRange::zero_to_one;
    const auto out = clip_frustum(k, make_clip_polygon(k, pts, attrs), {depth});
    nonempty += !out.empty();
    for (const auto& v : out) {
      ASSERT_TRUE(inside(k, v.point, depth));
      EXPECT_EQ(v.attributes[0], f(v.point));
    }
  }
  EXPECT_GT(nonempty, 50);
}

}  // namespace
