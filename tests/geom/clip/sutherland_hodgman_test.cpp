// geom/clip/sutherland_hodgman.hpp and geom/polygon.hpp: exact results under the exact
// kernel (inside the boundary, area partition, attributes), the errata of docs/design.md, the
// boundary errors, and crack-free shared edges in every kernel.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include <sightline/fuzz/rng.hpp>
#include <sightline/geom/clip/sutherland_hodgman.hpp>
#include <sightline/geom/kernel/kernels.hpp>

namespace {

using namespace sightline;
using Q = mpq_class;
using P2 = Point2<Q>;
using Poly = ClipPolygon<P2, Q>;

Q frac(double num, long den) {
  Q q(num, den);
  q.canonicalize();  // mpq_class(num, den) does not reduce
  return q;
}

Poly poly(std::vector<P2> pts) { return make_clip_polygon(ExactKernel{}, pts); }

std::vector<P2> points_of(const Poly& p) {
  std::vector<P2> r;
  for (const auto& v : p) r.push_back(v.point);
  return r;
}

Q area(const Poly& p) { return p.empty() ? Q(0) : Q(twice_signed_area(ExactKernel{}, points_of(p)) / 2); }

int count_equal(const Poly& p, const P2& x) {
  return static_cast<int>(std::count_if(p.begin(), p.end(), [&](const auto& v) { return v.point.x == x.x && v.point.y == x.y; }));
}

const std::vector<P2> kSquare{{0, 0}, {4, 0}, {4, 4}, {0, 4}};

// A random polygon (star-shaped around the origin, so simple; non-convex in general) on a
// 1/64 grid.
std::vector<P2> random_star(Rng& rng, int n) {
  std::vector<std::pair<double, P2>> v;
  for (int i = 0; i < n; ++i) {
    const double a = 6.283185307179586 * (i + rng.uniform(0.1, 0.9)) / n, r = rng.uniform(0.5, 3);
    v.push_back({a, P2{frac(std::round(64 * r * std::cos(a)), 64), frac(std::round(64 * r * std::sin(a)), 64)}});
  }
  std::vector<P2> r;
  for (auto& [a, p] : v) r.push_back(p);
  return r;
}

// Erratum 1: t = f(C) / (f(C) - f(D)), not a length. A long edge across a slanted line:
// the cut lies exactly on the line.
TEST(SutherlandHodgman, CutParameterIsTheCorrectedOne) {
  ExactKernel k;
  const std::vector<P2> tri{{Q(-5), Q(-7)}, {Q(9), Q(-3)}, {Q(1), Q(11, 3)}};
  const Poly subject = poly({{Q(-3), Q(-3)}, {Q(20), Q(1, 3)}, {Q(7), Q(17)}, {Q(-9), Q(2)}});
  const Poly out = clip2d(k, subject, tri);
  ASSERT_FALSE(out.empty());
  for (const auto& v : out) {
    bool on_some_edge_or_vertex = false;
    for (std::size_t e = 0; e < 3; ++e) on_some_edge_or_vertex |= k.orient2d(tri[e], tri[(e + 1) % 3], v.point) == Sign::zero;
    const bool subject_vertex = count_equal(subject, v.point) == 1;
    EXPECT_TRUE(on_some_edge_or_vertex || subject_vertex);
    for (std::size_t e = 0; e < 3; ++e) EXPECT_NE(k.orient2d(tri[e], tri[(e + 1) % 3], v.point), Sign::negative);
  }
}

// Erratum 4: a vertex exactly on the clip line, between an inside and an outside
// neighbour, is emitted exactly once (the closed listing doubles it, the strict one
// recomputes it as a cut).
TEST(SutherlandHodgman, OnLineVertexBetweenInsideAndOutsideOnce) {
  ExactKernel k;
  const Poly subject = poly({{Q(1), Q(1)}, {Q(4), Q(2)}, {Q(6), Q(3)}, {Q(2), Q(3)}});  // (4, 2) on x = 4
  for (auto policy : {InsidePolicy::closed, InsidePolicy::open}) {
    const Poly out = clip2d(k, subject, kSquare, {policy, false});
    EXPECT_EQ(count_equal(out, {Q(4), Q(2)}), 1);
    for (std::size_t i = 0; i < out.size(); ++i) {
      const auto& a = out[i].point;
      const auto& b = out[(i + 1) % out.size()].point;
      EXPECT_FALSE(a.x == b.x && a.y == b.y) << "duplicate vertex at " << i;
    }
  }
}

// A vertex on the line with both neighbours inside is kept once under both policies (the
// strict listing drops it or duplicates it through two cuts).
TEST(SutherlandHodgman, OnLineVertexWithInsideNeighboursKept) {
  ExactKernel k;
  const Poly subject = poly({{Q(1), Q(1)}, {Q(4), Q(2)}, {Q(1), Q(3)}});
  for (auto policy : {InsidePolicy::closed, InsidePolicy::open}) {
    const Poly out = clip2d(k, subject, kSquare, {policy, false});
    EXPECT_EQ(out.size(), 3u);
    EXPECT_EQ(count_equal(out, {Q(4), Q(2)}), 1);
    EXPECT_EQ(area(out), area(subject));
  }
}

// A subject touching the boundary from outside at one vertex: closed keeps that point,
// open returns empty.
TEST(SutherlandHodgman, TouchingVertexPolicy) {
  ExactKernel k;
  const Poly subject = poly({{Q(4), Q(2)}, {Q(6), Q(1)}, {Q(6), Q(3)}});
  const Poly closed = clip2d(k, subject, kSquare, {InsidePolicy::closed, false});
  ASSERT_EQ(closed.size(), 1u);
  EXPECT_EQ(count_equal(closed, {Q(4), Q(2)}), 1);
  EXPECT_TRUE(clip2d(k, subject, kSquare, {InsidePolicy::open, false}).empty());
  EXPECT_TRUE(clip2d(k, subject, kSquare, {InsidePolicy::closed, true}).empty());  // cleanup: no area
}

TEST(SutherlandHodgman, EitherBoundaryOrientation) {
  ExactKernel k;
  std::vector<P2> cw(kSquare.rbegin(), kSquare.rend());
  const Poly subject = poly({{Q(-1), Q(-1)}, {Q(2), Q(-1)}, {Q(2), Q(2)}, {Q(-1), Q(2)}});
  EXPECT_EQ(area(clip2d(k, subject, kSquare)), Q(4));
  EXPECT_EQ(area(clip2d(k, subject, cw)), Q(4));
  const Poly reversed(subject.rbegin(), subject.rend());
  EXPECT_EQ(area(clip2d(k, reversed, cw)), Q(-4));  // keeps the subject's orientation
}

TEST(SutherlandHodgman, BadBoundaryIsAnError) {
  ExactKernel k;
  const Poly subject = poly({{Q(0), Q(0)}, {Q(1), Q(0)}, {Q(0), Q(1)}});
  auto code = [&](std::vector<P2> b) {
    try {
      clip2d(k, subject, b);
    } catch (const Error& e) {
      return e.code();
    }
    return ErrorCode::io_error;  // no error: reported as a mismatch below
  };
  EXPECT_EQ(code({{Q(0), Q(0)}, {Q(4), Q(0)}, {Q(1), Q(1)}, {Q(0), Q(4)}}), ErrorCode::bad_argument);  // reflex
  EXPECT_EQ(code({{Q(0), Q(0)}, {Q(2), Q(0)}, {Q(4), Q(0)}, {Q(0), Q(4)}}), ErrorCode::degenerate);   // collinear
  EXPECT_EQ(code({{Q(0), Q(0)}, {Q(4), Q(0)}}), ErrorCode::degenerate);
  EXPECT_EQ(code({{Q(0), Q(0)}, {Q(0), Q(0)}, {Q(4), Q(0)}, {Q(0), Q(4)}}), ErrorCode::degenerate);   // repeated
  // A pentagram turns left at every vertex but winds twice.
  EXPECT_EQ(code({{Q(0), Q(10)}, {Q(6), Q(-8)}, {Q(-10), Q(3)}, {Q(10), Q(3)}, {Q(-6), Q(-8)}}), ErrorCode::bad_argument);
  const std::vector<P2> two{{Q(0), Q(0)}, {Q(1), Q(0)}};
  const std::vector<std::vector<Q>> one_list{{Q(1)}}, ragged{{Q(1)}, {Q(1), Q(2)}};
  EXPECT_THROW(make_clip_polygon(k, two, one_list), Error);
  EXPECT_THROW(make_clip_polygon(k, two, ragged), Error);
}

// Exact kernel, random non-convex subjects against random convex boundaries: every output
// vertex is inside (closed), and the pieces inside the boundary and outside each edge
// partition the subject's area exactly.
TEST(SutherlandHodgman, ExactAreaPartition) {
  ExactKernel k;
  Rng rng(5);
  const std::vector<P2> boundary{{Q(-2), Q(-1)}, {Q(2), Q(-2)}, {Q(3), Q(1, 2)}, {Q(1), Q(5, 2)}, {Q(-2), Q(2)}};
  for (int iter = 0; iter < 150; ++iter) {
    const Poly subject = poly(random_star(rng, 3 + iter % 6));
    const Poly in = clip2d(k, subject, boundary);
    for (const auto& v : in)
      for (std::size_t e = 0; e < boundary.size(); ++e)
        ASSERT_NE(k.orient2d(boundary[e], boundary[(e + 1) % boundary.size()], v.point), Sign::negative);
    Q total = area(in);
    Poly rest = subject;  // inside the edges so far
    for (std::size_t e = 0; e < boundary.size() && !rest.empty(); ++e) {
      const P2 c = boundary[e], d = boundary[(e + 1) % boundary.size()];
      auto value = [&](const P2& p) { return Q((d.x - c.x) * (p.y - c.y) - (d.y - c.y) * (p.x - c.x)); };
      auto none = [](auto&) {};
      const Poly outside = clip_pass(k, rest, [&](const P2& p) { return Sign(-to_int(k.orient2d(c, d, p))); }, value, none, InsidePolicy::closed);
      total += area(outside);
      rest = clip_pass(k, rest, [&](const P2& p) { return k.orient2d(c, d, p); }, value, none, InsidePolicy::closed);
    }
    EXPECT_EQ(total, area(subject)) << "iteration " << iter;
    // Open and closed agree on the area; cleanup leaves it unchanged and removes degeneracies.
    EXPECT_EQ(area(clip2d(k, subject, boundary, {InsidePolicy::open, false})), area(in));
    const Poly clean = clip2d(k, subject, boundary, {InsidePolicy::closed, true});
    EXPECT_EQ(area(clean), area(in));
    for (std::size_t i = 0; i < clean.size(); ++i) {
      const std::size_t n = clean.size();
      EXPECT_NE(k.orient2d(clean[(i + n - 1) % n].point, clean[i].point, clean[(i + 1) % n].point), Sign::zero);
    }
  }
}

// Attributes interpolate linearly: an affine function of position stays exactly that
// function at every output vertex.
TEST(SutherlandHodgman, AttributesStayAffine) {
  ExactKernel k;
  Rng rng(9);
  auto f = [](const P2& p) { return std::vector<Q>{Q(3 * p.x - p.y / 7 + 1), Q(p.x * 0 + 5), Q(-p.y)}; };
  const std::vector<P2> boundary{{Q(-1), Q(-1)}, {Q(2), Q(-1)}, {Q(2), Q(2)}, {Q(-1), Q(2)}};
  for (int iter = 0; iter < 50; ++iter) {
    const auto pts = random_star(rng, 5);
    std::vector<std::vector<Q>> attrs;
    for (const auto& p : pts) attrs.push_back(f(p));
    const Poly out = clip2d(k, make_clip_polygon(k, pts, attrs), boundary);
    for (const auto& v : out) EXPECT_EQ(v.attributes, f(v.point));
  }
}

// Two triangles sharing an edge, clipped against the same boundary: every vertex of one
// that lies on the shared edge (attribute 0, see below) is bitwise a vertex of the other.
template <class K>
void expect_no_crack(const K& k) {
  using FT = typename K::FT;
  using P = Point2<FT>;
  Rng rng(17);
  auto num = [&](double x) { return k.number(static_cast<double>(static_cast<float>(x))); };
  int shared_cuts = 0;
  for (int iter = 0; iter < 300; ++iter) {
    const P a{num(rng.uniform(-3, 3)), num(rng.uniform(-3, 3))}, b{num(rng.uniform(-3, 3)), num(rng.uniform(-3, 3))};
    const P c{num(rng.uniform(-3, 3)), num(rng.uniform(-3, 3))}, d{num(rng.uniform(-3, 3)), num(rng.uniform(-3, 3))};
    const std::vector<P> boundary{{num(-1.1), num(-0.9)}, {num(1.3), num(-1.2)}, {num(0.9), num(1.4)}, {num(-1.2), num(1.0)}};
    // The attribute is 1 at the apex and 0 on the shared edge: exactly 0 on every cut of it.
    const FT one = num(1), zero = num(0);
    const auto t1 = make_clip_polygon(k, std::vector<P>{a, b, c}, {{zero}, {zero}, {one}});
    const auto t2 = make_clip_polygon(k, std::vector<P>{b, a, d}, {{zero}, {zero}, {one}});
    const auto r1 = clip2d(k, t1, boundary), r2 = clip2d(k, t2, boundary);
    auto on_edge = [&](const auto& r) {
      std::vector<P> v;
      for (const auto& x : r)
        if (k.sign(x.attributes[0]) == Sign::zero) v.push_back(x.point);
      return v;
    };
    const auto e1 = on_edge(r1), e2 = on_edge(r2);
    EXPECT_EQ(e1.size(), e2.size());
    for (const auto& p : e1) {
      const bool found = std::any_of(e2.begin(), e2.end(), [&](const P& q) {
        return k.compare(p.x, q.x) == Sign::zero && k.compare(p.y, q.y) == Sign::zero;
      });
      EXPECT_TRUE(found) << k.name() << " iteration " << iter;
    }
    shared_cuts += static_cast<int>(e1.size());
  }
  EXPECT_GT(shared_cuts, 100);
}

TEST(SutherlandHodgman, NoCrackFloat) { expect_no_crack(FloatKernel{}); }
TEST(SutherlandHodgman, NoCrackDouble) { expect_no_crack(DoubleKernel{}); }
TEST(SutherlandHodgman, NoCrackFiltered) { expect_no_crack(FilteredKernel{}); }
TEST(SutherlandHodgman, NoCrackMpfr11) { expect_no_crack(MpfrKernel{11}); }
TEST(SutherlandHodgman, NoCrackExact) { expect_no_crack(ExactKernel{}); }

}  // namespace
