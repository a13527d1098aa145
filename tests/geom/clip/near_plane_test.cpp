// geom/clip/near_plane.hpp: exact cuts on z = zn with the corrected weights (docs/design.md, errata), attributes
// along, no vertex behind the near plane in any kernel.
#include <gtest/gtest.h>

#include <sightline/fuzz/rng.hpp>
#include <sightline/geom/clip/near_plane.hpp>
#include <sightline/geom/kernel/kernels.hpp>

namespace {

using namespace sightline;
using Q = mpq_class;
using P3 = Point3<Q>;

// Erratum 2: with a = (zn - s.z) / (e.z - s.z) the cut is s (1 - a) + e a. An edge from
// s = (0, 0, 0) to e = (8, 4, -4) against zn = -1: a = 1/4, cut (2, 1, -1), attribute
// 10 + (30 - 10) / 4 = 15. The swapped listing gives (6, 3, -3) and 25.
TEST(NearPlane, CutUsesTheCorrectWeights) {
  ExactKernel k;
  const auto poly = make_clip_polygon(k, std::vector<P3>{{Q(0), Q(0), Q(0)}, {Q(8), Q(4), Q(-4)}, {Q(0), Q(4), Q(-4)}},
                                             {{Q(10)}, {Q(30)}, {Q(30)}});
  const auto out = clip_near(k, poly, Q(-1));
  bool found = false;
  for (const auto& v : out) {
    EXPECT_NE(k.compare(v.point.z, Q(-1)), Sign::positive);
    if (v.point.x == 2 && v.point.y == 1 && v.point.z == -1) {
      found = true;
      EXPECT_EQ(v.attributes[0], Q(15));
    }
  }
  EXPECT_TRUE(found);
  EXPECT_EQ(out.size(), 4u);
}

TEST(NearPlane, BadNearPlaneIsAnError) {
  ExactKernel k;
  const auto poly = make_clip_polygon(k, std::vector<P3>{{Q(0), Q(0), Q(-2)}, {Q(1), Q(0), Q(-2)}, {Q(0), Q(1), Q(-2)}});
  EXPECT_THROW(clip_near(k, poly, Q(0)), Error);
  EXPECT_THROW(clip_near(k, poly, Q(1)), Error);
}

// Random polygons straddling the near plane: exact cuts lie on it and attributes stay the
// affine function of position; in every kernel no output vertex is behind the plane.
template <class K>
void straddle(const K& k, bool exact) {
  using FT = typename K::FT;
  using P = Point3<FT>;
  Rng rng(3);
  auto num = [&](double x) { return k.number(static_cast<double>(static_cast<float>(x))); };
  int cuts = 0;
  for (int iter = 0; iter < 300; ++iter) {
    std::vector<P> pts;
    std::vector<std::vector<FT>> attrs;
    for (int i = 0; i < 4; ++i) {
      pts.push_back({num(rng.uniform(-2, 2)), num(rng.uniform(-2, 2)), num(rng.uniform(-3, 1))});
      attrs.push_back({FT(pts.back().x + FT(pts.back().z * num(3)))});
    }
    const FT zn = num(-rng.uniform(0.01, 1.5));
    const auto out = clip_near(k, make_clip_polygon(k, pts, attrs), zn);
    for (const auto& v : out) {
      ASSERT_NE(k.compare(v.point.z, zn), Sign::positive) << k.name();
      if (exact) {
        EXPECT_EQ(k.compare(v.attributes[0], FT(v.point.x + FT(v.point.z * num(3)))), Sign::zero);
      }
      cuts += k.compare(v.point.z, zn) == Sign::zero;
    }
  }
  EXPECT_GT(cuts, 100);
}

TEST(NearPlane, StraddleExact) { straddle(ExactKernel{}, true); }
TEST(NearPlane, StraddleFloat) { straddle(FloatKernel{}, false); }
TEST(NearPlane, StraddleDouble) { straddle(DoubleKernel{}, false); }
TEST(NearPlane, StraddleMpfr20) { straddle(MpfrKernel{20}, false); }

}  // namespace
