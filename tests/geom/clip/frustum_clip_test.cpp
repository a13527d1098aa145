// geom/clip/frustum_clip.hpp: homogeneous clipping, exact under the exact kernel, correct
// for vertices with w <= 0, attributes perspective-correct (linear in clip space).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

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

namespace {

// Under the implicit kernel every clipped vertex is kept as the input that defines it: an
// input edge cut by a clip plane, or the triangle's plane cut by two. Its answer must be
// the exact kernel's (coordinate arithmetic in rationals, an independent path): equal
// rational vertices in the same order and equal attributes, on random triangles with
// vertices behind the eye, vertices exactly on clip planes and nudged off them, in both
// depth ranges and both inside policies. Cuts of cuts (corner vertices) must occur.
TEST(FrustumClip, ImplicitEqualsExact) {
  const ExactKernel ek;
  const ImplicitKernel ik;
  Rng rng(23);
  std::size_t corners = 0, nonempty = 0;
  for (int n = 0; n < 3000; ++n) {
    std::vector<Point4<double>> pts;
    for (int i = 0; i < 3; ++i) {
      const double w = double(rng.uniform_int(-4, 16)) / 4;
      double c[3];
      for (double& x : c) {
        const int kind = static_cast<int>(rng.uniform_int(0, 3));
        x = kind == 0 ? w : kind == 1 ? -w : double(rng.uniform_int(-40, 40)) / 8;
        if (n % 3 == 2) x = std::nextafter(x, rng.coin() ? 1e9 : -1e9);  // a hair off the plane
      }
      pts.push_back({c[0], c[1], c[2], w});
    }
    std::vector<std::vector<mpq_class>> attrs;
    for (int i = 0; i < 3; ++i) {
      mpq_class a(static_cast<long>(rng.uniform_int(-9, 9)), 7);
      a.canonicalize();
      attrs.push_back({a});
    }
    std::vector<P4> qpts;
    for (const auto& p : pts) qpts.push_back({Q(p.x), Q(p.y), Q(p.z), Q(p.w)});
    const FrustumClipOptions o{n % 2 ? DepthRange::gl : DepthRange::zero_to_one, n % 5 == 0 ? InsidePolicy::open : InsidePolicy::closed};
    const auto got = clip_frustum(ik, make_clip_polygon(ik, pts, attrs), o);
    const auto want = clip_frustum(ek, make_clip_polygon(ek, qpts, attrs), o);
    ASSERT_EQ(got.size(), want.size()) << "case " << n;
    for (std::size_t i = 0; i < got.size(); ++i) {
      const Point4<mpq_class> g = ik.to_rational(got[i].point);
      const P4& w = want[i].point;
      EXPECT_TRUE(g.x == w.x && g.y == w.y && g.z == w.z && g.w == w.w) << "case " << n << " vertex " << i;
      EXPECT_EQ(got[i].attributes, want[i].attributes) << "case " << n << " vertex " << i;
      corners += got[i].point.kind == ImplicitPoint4::Kind::corner;
    }
    nonempty += !got.empty();
  }
  EXPECT_GT(nonempty, 1000u);
  EXPECT_GT(corners, 300u) << "too few cuts of cuts to show anything";
}

}  // namespace

namespace {

// Degenerate inputs under the implicit kernel are clipped as exact clips them: a segment
// (two vertices) and a triangle with two equal vertices, crossing several planes.
TEST(FrustumClip, ImplicitClipsDegeneratePolygonsAsExactDoes) {
  const ExactKernel ek;
  const ImplicitKernel ik;
  const std::vector<std::vector<Point4<double>>> cases = {
      {{-3, 0.5, 0.25, 1}, {2, -2, 0.5, 1.5}},
      {{-3, 0.5, 0.25, 1}, {-3, 0.5, 0.25, 1}, {2, -2, 0.5, 1.5}},
      {{-3, 2.5, 0.25, 1}, {0.5, -0.25, 3, -0.5}, {2, -2, 0.5, 1.5}, {2, -2, 0.5, 1.5}},
  };
  for (const auto& pts : cases) {
    std::vector<P4> q;
    for (const auto& p : pts) q.push_back({Q(p.x), Q(p.y), Q(p.z), Q(p.w)});
    const auto got = clip_frustum(ik, make_clip_polygon(ik, pts));
    const auto want = clip_frustum(ek, make_clip_polygon(ek, q));
    ASSERT_EQ(got.size(), want.size()) << pts.size() << " vertices";
    for (std::size_t i = 0; i < got.size(); ++i) {
      const Point4<mpq_class> g = ik.to_rational(got[i].point);
      EXPECT_TRUE(g.x == want[i].point.x && g.y == want[i].point.y && g.z == want[i].point.z && g.w == want[i].point.w) << i;
    }
  }
}

}  // namespace

namespace {

// Two triangles sharing an edge that crosses x = w, the edge running one way in one and the
// other way in the other: under the implicit kernel both results hold that cut as the same
// stored vertex (the edge's endpoints in lexicographic order, the same plane), so consumers
// that compare stored vertices see one point; its exact value is exact's.
TEST(FrustumClip, ImplicitSharedEdgeCutIsStoredIdentically) {
  const ImplicitKernel ik;
  const ExactKernel ek;
  const Point4<double> a{-0.5, 0.25, 0.25, 1}, b{3, -0.5, 0.5, 1.5}, c{0.25, 0.75, 0.125, 1}, d{0.5, -0.75, 0.25, 1};
  const auto first = clip_frustum(ik, make_clip_polygon(ik, std::vector<Point4<double>>{a, b, c}));
  const auto second = clip_frustum(ik, make_clip_polygon(ik, std::vector<Point4<double>>{b, a, d}));
  auto cut_of_ab = [](const auto& poly) {
    std::vector<ImplicitPoint4> cuts;
    for (const auto& v : poly)
      if (v.point.kind == ImplicitPoint4::Kind::edge) cuts.push_back(v.point);
    return cuts;
  };
  const auto c1 = cut_of_ab(first), c2 = cut_of_ab(second);
  ASSERT_EQ(c1.size(), 2u);
  ASSERT_EQ(c2.size(), 2u);
  // The cut of (a, b) is the one whose endpoints are a and b, in either result.
  auto on_ab = [&](const ImplicitPoint4& p) {
    auto same = [](const Point4<double>& u, const Point4<double>& v) { return u.x == v.x && u.y == v.y && u.z == v.z && u.w == v.w; };
    return (same(p.edge.p, a) && same(p.edge.q, b)) || (same(p.edge.p, b) && same(p.edge.q, a));
  };
  const ImplicitPoint4* p1 = nullptr;
  const ImplicitPoint4* p2 = nullptr;
  for (const auto& p : c1) if (on_ab(p)) p1 = &p;
  for (const auto& p : c2) if (on_ab(p)) p2 = &p;
  ASSERT_TRUE(p1 != nullptr && p2 != nullptr);
  EXPECT_EQ(std::memcmp(&p1->edge.p, &p2->edge.p, sizeof(Point4<double>)), 0);
  EXPECT_EQ(std::memcmp(&p1->edge.q, &p2->edge.q, sizeof(Point4<double>)), 0);
  EXPECT_EQ(p1->edge.plane, p2->edge.plane);
  // Exact's cut of that edge on x = w (plane 1): a + t (b - a), t = f(a) / (f(a) - f(b)).
  const Point4<mpq_class> g = ik.to_rational(*p1);
  const P4 qa{Q(a.x), Q(a.y), Q(a.z), Q(a.w)}, qb{Q(b.x), Q(b.y), Q(b.z), Q(b.w)};
  const Q fa = qa.w - qa.x, fb = qb.w - qb.x, t = fa / (fa - fb);
  EXPECT_TRUE(g.x == qa.x + t * (qb.x - qa.x) && g.y == qa.y + t * (qb.y - qa.y) && g.z == qa.z + t * (qb.z - qa.z) && g.w == qa.w + t * (qb.w - qa.w));
  EXPECT_TRUE(inside(ek, P4{g.x, g.y, g.z, g.w}, DepthRange::gl));
}

}  // namespace
