// geom/clip/near_plane.hpp: exact cuts on z = zn with the corrected weights (docs/design.md, errata), attributes
// along, no vertex behind the near plane in any kernel; under implicit, the exact kernel's result.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include <sightline/fuzz/generators.hpp>
#include <sightline/fuzz/rng.hpp>
#include <sightline/geom/clip/near_plane.hpp>
#include <sightline/geom/kernel/kernels.hpp>
#include <sightline/predicates/rounding.hpp>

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

// The exact kernel's result on the same input, as rationals (points, then attributes).
using RatVertex = std::pair<P3, std::vector<Q>>;
std::vector<RatVertex> exact_near(const std::vector<Point3<double>>& pts, const std::vector<std::vector<double>>& attrs, double zn, InsidePolicy inside) {
  const ExactKernel e;
  std::vector<P3> q;
  std::vector<std::vector<Q>> a;
  for (std::size_t i = 0; i < pts.size(); ++i) q.push_back({Q(pts[i].x), Q(pts[i].y), Q(pts[i].z)}), a.push_back({Q(attrs[i][0])});
  std::vector<RatVertex> r;
  for (const auto& v : clip_near(e, make_clip_polygon(e, q, a), Q(zn), {inside})) r.push_back({v.point, v.attributes});
  return r;
}
std::vector<RatVertex> implicit_near(const std::vector<Point3<double>>& pts, const std::vector<std::vector<double>>& attrs, double zn, InsidePolicy inside) {
  const ImplicitKernel k;
  std::vector<std::vector<Q>> a;
  for (const auto& x : attrs) a.push_back({Q(x[0])});
  std::vector<RatVertex> r;
  for (const auto& v : clip_near(k, make_clip_polygon(k, pts, a), zn, {inside})) r.push_back({k.to_rational(v.point), v.attributes});
  return r;
}
bool same(const std::vector<RatVertex>& a, const std::vector<RatVertex>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].first.x != b[i].first.x || a[i].first.y != b[i].first.y || a[i].first.z != b[i].first.z || a[i].second != b[i].second) return false;
  return true;
}

// Under implicit, clip_near gives the exact kernel's polygon vertex for vertex (points and
// attributes as equal rationals), both policies, on polygons with vertices exactly on the
// plane and a few ulps off it, at scales 2^-40..2^40; every cut is a zcut of an input edge.
TEST(NearPlane, ImplicitEqualsExact) {
  Rng rng(17);
  int cuts = 0, rounded_differs = 0;
  for (int iter = 0; iter < 2000; ++iter) {
    const double s = std::ldexp(1.0, static_cast<int>(rng.uniform_int(-40, 40)));
    const double zn = -double(rng.uniform_int(1, 64)) * s;
    std::vector<Point3<double>> pts;
    std::vector<std::vector<double>> attrs;
    const std::size_t n = static_cast<std::size_t>(rng.uniform_int(3, 6));
    for (std::size_t i = 0; i < n; ++i) {
      Point3<double> p{double(rng.uniform_int(-64, 64)) * s, double(rng.uniform_int(-64, 64)) * s, rng.coin() ? zn : zn + double(rng.uniform_int(-64, 64)) * s};
      if (iter % 2) p.z = gen::float_ulps(p.z, static_cast<int>(rng.uniform_int(-3, 3)));
      pts.push_back(p);
      attrs.push_back({double(rng.uniform_int(-7, 7)) * p.x + 3 * p.z + 0.1});
    }
    for (const InsidePolicy inside : {InsidePolicy::closed, InsidePolicy::open}) {
      const auto want = exact_near(pts, attrs, zn, inside);
      EXPECT_TRUE(same(implicit_near(pts, attrs, zn, inside), want)) << iter;
      // What rounded cuts would give: filtered's result as rationals.
      const FilteredKernel f;
      std::vector<RatVertex> got;
      for (const auto& v : clip_near(f, make_clip_polygon(f, pts, attrs), zn, {inside}))
        got.push_back({{Q(v.point.x), Q(v.point.y), Q(v.point.z)}, {Q(v.attributes[0])}});
      rounded_differs += !same(got, want);
    }
    const ImplicitKernel k;
    for (const auto& v : clip_near(k, make_clip_polygon(k, pts, std::vector<std::vector<Q>>(n, {Q(0)})), zn))
      if (v.point.kind != ImplicitPoint3::Kind::input) {
        ++cuts;
        EXPECT_EQ(v.point.kind, ImplicitPoint3::Kind::zcut);
        EXPECT_EQ(k.compare_z(zn, v.point), Sign::zero);
      }
  }
  EXPECT_GT(cuts, 1000);
  EXPECT_GT(rounded_differs, 100);  // the cases do hold cuts that rounding changes
}

// Two triangles sharing an edge that crosses the plane: each stores the cut on that edge
// as the same vertex (endpoints in one order), and to_double rounds it identically, to the
// exact point rounded once to nearest.
TEST(NearPlane, ImplicitSharedCutRoundsIdentically) {
  const ImplicitKernel k;
  Rng rng(23);
  for (int iter = 0; iter < 500; ++iter) {
    auto pt = [&](double zlo, double zhi) {
      return Point3<double>{static_cast<float>(rng.uniform(-3, 3)), static_cast<float>(rng.uniform(-3, 3)), static_cast<float>(rng.uniform(zlo, zhi))};
    };
    const double zn = -0.75;
    const Point3<double> a = pt(-3, -1), b = pt(0, 1), c = pt(-3, 1), d = pt(-3, 1);
    const auto r1 = clip_near(k, make_clip_polygon(k, std::vector<Point3<double>>{a, b, c}), zn);
    const auto r2 = clip_near(k, make_clip_polygon(k, std::vector<Point3<double>>{b, a, d}), zn);
    auto eq = [](const Point3<double>& u, const Point3<double>& w) { return u.x == w.x && u.y == w.y && u.z == w.z; };
    auto on_ab = [&](const auto& r) {
      for (const auto& v : r)
        if (v.point.kind == ImplicitPoint3::Kind::zcut && ((eq(v.point.zcut.a, a) && eq(v.point.zcut.b, b)) || (eq(v.point.zcut.a, b) && eq(v.point.zcut.b, a))))
          return v.point;
      ADD_FAILURE() << "no cut on the shared edge";
      return k.input_point(Point3<double>{0, 0, 0});
    };
    const ImplicitPoint3 p = on_ab(r1), q = on_ab(r2);
    EXPECT_TRUE(eq(p.zcut.a, q.zcut.a) && eq(p.zcut.b, q.zcut.b));
    const Point3<double> dp = k.to_double(p), dq = k.to_double(q);
    EXPECT_TRUE(dp.x == dq.x && dp.y == dq.y && dp.z == dq.z);
    const P3 exact = k.to_rational(p);
    EXPECT_EQ(dp.x, round_to_double(exact.x));
    EXPECT_EQ(dp.y, round_to_double(exact.y));
    EXPECT_EQ(dp.z, zn);
  }
}

}  // namespace
