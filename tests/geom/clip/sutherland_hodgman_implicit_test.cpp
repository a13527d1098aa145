// geom/clip/sutherland_hodgman.hpp under the implicit kernel (geom/kernel/implicit_kernel.hpp):
// clip2d gives the exact kernel's answer, vertex for vertex, as equal rationals (points
// and attributes), on random subjects and boundaries and on crafted degenerate cases:
// vertices on boundary lines, subject edges along boundary lines, clipping a result again
// (cuts of cuts, which lie exactly on the later boundary's lines when two boundaries share
// a line), both inside policies, with and without cleanup. The exact kernel is the
// independent reference: GMP rationals constructed coordinate by coordinate by geom/cut.hpp
// and decided by rational predicates; the implicit kernel never constructs a coordinate.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <sightline/fuzz/rng.hpp>
#include <sightline/geom/clip/sutherland_hodgman.hpp>
#include <sightline/geom/kernel/kernels.hpp>
#include <sightline/predicates/indirect.hpp>
#include <sightline/predicates/rounding.hpp>

namespace {

using namespace sightline;
using Q = mpq_class;
using D2 = Point2<double>;

struct RatVertex {
  Q x, y;
  std::vector<Q> attributes;
  bool operator==(const RatVertex&) const = default;
};
using RatPoly = std::vector<RatVertex>;

RatPoly rational(const ExactKernel&, const ClipPolygon<Point2<Q>, Q>& p) {
  RatPoly r;
  for (const auto& v : p) r.push_back({v.point.x, v.point.y, v.attributes});
  return r;
}
RatPoly rational(const ImplicitKernel& k, const ClipPolygon2Of<ImplicitKernel>& p) {
  RatPoly r;
  for (const auto& v : p) {
    const Point2<Q> q = k.to_rational(v.point);
    r.push_back({q.x, q.y, v.attributes});
  }
  return r;
}

std::string show(const RatPoly& p) {
  std::string s;
  for (const auto& v : p) s += "(" + v.x.get_str() + ", " + v.y.get_str() + ") ";
  return s.empty() ? "empty" : s;
}
std::string show(const std::vector<D2>& p) {
  std::string s;
  for (const auto& v : p) s += "(" + std::to_string(v.x) + ", " + std::to_string(v.y) + ") ";
  return s;
}

std::vector<Point2<Q>> exact_points(const std::vector<D2>& p) {
  std::vector<Point2<Q>> r;
  for (const auto& v : p) r.push_back({Q(v.x), Q(v.y)});
  return r;
}

// One subject clipped by a sequence of boundaries (each pass's result is the next one's
// subject: repeated clipping), under both kernels; returns each stage's result.
struct Run {
  std::vector<RatPoly> exact, implicit;
};
Run clip_both(const std::vector<D2>& subject, const std::vector<std::vector<D2>>& boundaries, Clip2dOptions opt,
              const std::vector<std::vector<double>>& attributes = {}) {
  const ExactKernel ek;
  const ImplicitKernel ik;
  std::vector<std::vector<Q>> qa;
  for (const auto& a : attributes) qa.push_back(std::vector<Q>(a.begin(), a.end()));
  auto e = make_clip_polygon(ek, exact_points(subject), qa);
  auto i = make_clip_polygon(ik, subject, attributes);
  Run r;
  for (const auto& b : boundaries) {
    e = clip2d(ek, e, exact_points(b), opt);
    i = clip2d(ik, i, b, opt);
    r.exact.push_back(rational(ek, e));
    r.implicit.push_back(rational(ik, i));
  }
  return r;
}

// The number of result vertices over all cases that are constructed (not input points),
// and of stages compared: the tests check they exercise what they claim to.
struct Tally {
  std::size_t stages = 0, nonempty = 0;
};

void expect_equal(const std::vector<D2>& subject, const std::vector<std::vector<D2>>& boundaries, Clip2dOptions opt, Tally& t,
                  const std::vector<std::vector<double>>& attributes = {}) {
  const Run r = clip_both(subject, boundaries, opt, attributes);
  for (std::size_t s = 0; s < r.exact.size(); ++s) {
    ++t.stages;
    t.nonempty += !r.exact[s].empty();
    EXPECT_EQ(r.implicit[s], r.exact[s]) << "stage " << s << " subject " << show(subject) << "\n exact    " << show(r.exact[s])
                                         << "\n implicit " << show(r.implicit[s]);
  }
}

double to_float(double x) { return static_cast<double>(static_cast<float>(x)); }

// A star-shaped polygon (simple, non-convex in general) of float coordinates.
std::vector<D2> random_star(Rng& rng, int n, double cx, double cy, double r) {
  std::vector<D2> p;
  for (int i = 0; i < n; ++i) {
    const double a = 6.283185307179586 * (i + rng.uniform(0.1, 0.9)) / n, rr = r * rng.uniform(0.3, 1.0);
    p.push_back({to_float(cx + rr * std::cos(a)), to_float(cy + rr * std::sin(a))});
  }
  return p;
}

// A convex polygon: n points on a circle at increasing angles, rounded to floats (strictly
// convex for the sizes used here), counter-clockwise or reversed.
std::vector<D2> random_convex(Rng& rng, int n, bool ccw) {
  std::vector<D2> p;
  for (int i = 0; i < n; ++i) {
    const double a = 6.283185307179586 * (i + rng.uniform(0.2, 0.8)) / n;
    p.push_back({to_float(std::cos(a)), to_float(std::sin(a))});
  }
  if (!ccw) std::reverse(p.begin(), p.end());
  return p;
}

// c + t (d - c) for a dyadic t: exactly on the line (c, d) when the products are exact.
D2 on_line(const D2& c, const D2& d, double t) { return {c.x + t * (d.x - c.x), c.y + t * (d.y - c.y)}; }

const Clip2dOptions kPolicies[] = {{InsidePolicy::closed, false}, {InsidePolicy::closed, true}, {InsidePolicy::open, false}, {InsidePolicy::open, true}};

TEST(SutherlandHodgmanImplicit, RandomSubjectsAndBoundaries) {
  Rng rng(11);
  Tally t;
  for (int i = 0; i < 300; ++i) {
    const auto subject = random_star(rng, static_cast<int>(rng.uniform_int(3, 9)), rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(0.2, 1.5));
    const auto b1 = random_convex(rng, static_cast<int>(rng.uniform_int(3, 8)), rng.coin());
    const auto b2 = random_convex(rng, static_cast<int>(rng.uniform_int(3, 8)), rng.coin());
    const std::vector<std::vector<double>> attrs = [&] {
      std::vector<std::vector<double>> a;
      for (std::size_t v = 0; v < subject.size(); ++v) a.push_back({to_float(rng.uniform(-4, 4)), to_float(rng.uniform(-4, 4))});
      return a;
    }();
    expect_equal(subject, {b1, b2}, kPolicies[i % 4], t, attrs);
  }
  EXPECT_GT(t.nonempty, 300u);
}

// Subject vertices exactly on the boundary's edge lines (some at its corners, some beyond
// the edge), and subject edges running along boundary lines: orient2d is exactly zero on
// input points and on cuts, which only exact decisions keep consistent.
TEST(SutherlandHodgmanImplicit, VerticesAndEdgesOnBoundaryLines) {
  Rng rng(12);
  Tally t;
  for (int i = 0; i < 400; ++i) {
    const auto b = random_convex(rng, static_cast<int>(rng.uniform_int(3, 7)), rng.coin());
    std::vector<D2> subject;
    const int n = static_cast<int>(rng.uniform_int(3, 7));
    for (int v = 0; v < n; ++v) {
      const std::size_t e = static_cast<std::size_t>(rng.uniform_int(0, static_cast<long>(b.size()) - 1));
      const D2 &c = b[e], &d = b[(e + 1) % b.size()];
      switch (rng.uniform_int(0, 3)) {
        case 0: subject.push_back(c); break;
        case 1:  // two consecutive vertices on one line: an edge along the boundary line
          subject.push_back(on_line(c, d, double(rng.uniform_int(-8, 24)) / 16));
          subject.push_back(on_line(c, d, double(rng.uniform_int(-8, 24)) / 16));
          break;
        case 2: subject.push_back(on_line(c, d, double(rng.uniform_int(-8, 24)) / 16)); break;
        default: subject.push_back({to_float(rng.uniform(-1.5, 1.5)), to_float(rng.uniform(-1.5, 1.5))});
      }
    }
    expect_equal(subject, {b, b}, kPolicies[i % 4], t);  // clipping twice by the same boundary: idempotent
  }
  EXPECT_GT(t.nonempty, 400u);
}

// Repeated clipping by boundaries that share lines: every boundary after the first has
// edges on the lines of the first (through other points of those lines), so the cuts of
// the first pass lie exactly on lines of the later passes, and the corners of the first
// (intersections of two boundary lines) are tested against lines through them.
TEST(SutherlandHodgmanImplicit, RepeatedClippingWithSharedLines) {
  Rng rng(13);
  Tally t;
  std::size_t fallbacks = 0;
  for (int i = 0; i < 300; ++i) {
    const auto b1 = random_convex(rng, static_cast<int>(rng.uniform_int(3, 6)), true);
    // b2: the same lines through other points (c + t (d - c), d + t (d - c)) shifted along
    // them, kept convex (a dilation of the same polygon along its own edges is not in
    // general; use the same polygon with each vertex replaced by points on both of its
    // edges: the polygon with its corners cut, which shares every line of b1).
    std::vector<D2> b2;
    for (std::size_t e = 0; e < b1.size(); ++e) {
      const D2 &c = b1[e], &d = b1[(e + 1) % b1.size()];
      b2.push_back(on_line(c, d, 0.25));
      b2.push_back(on_line(c, d, 0.75));
    }
    std::vector<D2> subject = random_star(rng, static_cast<int>(rng.uniform_int(3, 8)), rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), 1.6);
    const auto before = indirect::stats;
    expect_equal(subject, {b1, b2, b1, b2}, kPolicies[i % 4], t);
    fallbacks += indirect::stats.expansion_fallbacks + indirect::stats.gmp_fallbacks - before.expansion_fallbacks - before.gmp_fallbacks;
  }
  EXPECT_GT(t.nonempty, 600u);
  EXPECT_GT(fallbacks, 100u);  // the filter could not decide the exact zeros: the exact stages did
}

// A subject covering the whole boundary: the result is the boundary itself, each vertex the
// intersection of two boundary lines (an ssi of two boundary edges), equal to the input
// corner exactly.
TEST(SutherlandHodgmanImplicit, CornersAreIntersectionsOfBoundaryLines) {
  const ImplicitKernel k;
  const std::vector<D2> big{{-8, -8}, {8, -8}, {8, 8}, {-8, 8}};
  const std::vector<D2> b{{0.1, 0.2}, {1.3, -0.7}, {2.9, 1.1}, {0.3, 2.7}};
  const auto r = clip2d(k, make_clip_polygon(k, big), b, {InsidePolicy::closed, true});
  ASSERT_EQ(r.size(), 4u);
  std::size_t constructed = 0;
  for (const auto& v : r) {
    constructed += v.point.kind == ImplicitPoint2::Kind::ssi;
    const Point2<Q> q = k.to_rational(v.point);
    bool found = false;
    for (const auto& c : b) found = found || (q.x == Q(c.x) && q.y == Q(c.y));
    EXPECT_TRUE(found) << q.x.get_str() << ", " << q.y.get_str();
  }
  EXPECT_EQ(constructed, 4u);  // constructed as line-line intersections, yet exactly the corners
  Tally t;
  expect_equal(big, {b}, {InsidePolicy::closed, false}, t);
  expect_equal(big, {b}, {InsidePolicy::open, true}, t);
}

// A cut of a cut stays a line-line intersection of input lines: after two passes every
// constructed vertex is an ssi whose lines are input subject edges or boundary edges,
// never a point defined by a constructed point.
TEST(SutherlandHodgmanImplicit, CutsOfCutsAreIntersectionsOfInputLines) {
  const ImplicitKernel k;
  const std::vector<D2> subject{{-3, -1}, {3, -1.5}, {2.5, 2}, {-2, 2.5}};
  const std::vector<D2> b1{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  const std::vector<D2> b2{{0, -1.75}, {1.75, 0}, {0, 1.75}, {-1.75, 0}};
  auto r = clip2d(k, make_clip_polygon(k, subject), b1);
  r = clip2d(k, r, b2);
  std::vector<std::pair<D2, D2>> lines;
  for (const auto* p : {&subject, &b1, &b2})
    for (std::size_t i = 0; i < p->size(); ++i) lines.push_back({(*p)[i], (*p)[(i + 1) % p->size()]});
  auto is_input_line = [&](const implicit::P2& a, const implicit::P2& b) {
    for (const auto& [c, d] : lines)
      if (a[0] == c.x && a[1] == c.y && b[0] == d.x && b[1] == d.y) return true;
    return false;
  };
  std::size_t constructed = 0;
  for (const auto& v : r) {
    if (v.point.kind != ImplicitPoint2::Kind::ssi) continue;
    ++constructed;
    EXPECT_TRUE(is_input_line(v.point.ssi.a, v.point.ssi.b));
    EXPECT_TRUE(is_input_line(v.point.ssi.c, v.point.ssi.d));
    EXPECT_TRUE(is_input_line({v.edge.a.x, v.edge.a.y}, {v.edge.b.x, v.edge.b.y}));
  }
  EXPECT_EQ(constructed, 8u);  // the octagon b1 ∩ b2, all of whose corners are cuts
  Tally t;
  expect_equal(subject, {b1, b2}, {}, t);
}

// Cleanup removes a vertex equal to its predecessor (here the subject's last vertex
// repeats its first, so the wrap-around edge has zero length): the survivor takes the
// removed vertex's edge label, so a later pass that cuts that edge cuts the right line
// (with the zero-length edge's label the cut would be a degenerate ssi).
TEST(SutherlandHodgmanImplicit, CleanupHandsTheEdgeLabelToTheSurvivor) {
  const std::vector<D2> big{{-4, -4}, {4, -4}, {4, 4}, {-4, 4}};
  const std::vector<D2> unit{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  Tally t;
  for (const auto& subject : {std::vector<D2>{{0, 0}, {2, 0.5}, {0.5, 2}, {0, 0}}, std::vector<D2>{{0, 0}, {0, 0}, {2, 0.5}, {0.5, 2}},
                              std::vector<D2>{{0.5, 2}, {0, 0}, {0, 0}, {2, 0.5}}})
    expect_equal(subject, {big, unit}, {InsidePolicy::closed, true}, t);
  EXPECT_EQ(t.nonempty, 6u);
}

// to_double is the exact point rounded once per coordinate (MPFR, round to nearest), so a
// vertex reached through two definitions rounds identically.
TEST(SutherlandHodgmanImplicit, ToDoubleIsTheRoundedExactPoint) {
  const ImplicitKernel k;
  Rng rng(14);
  std::size_t checked = 0;
  for (int i = 0; i < 50; ++i) {
    const auto subject = random_star(rng, 6, 0, 0, 1.5);
    const auto b = random_convex(rng, 5, true);
    for (const auto& v : clip2d(k, make_clip_polygon(k, subject), b)) {
      const Point2<Q> q = k.to_rational(v.point);
      const D2 d = k.to_double(v.point);
      EXPECT_EQ(d.x, round_to_double(q.x));
      EXPECT_EQ(d.y, round_to_double(q.y));
      ++checked;
    }
  }
  EXPECT_GT(checked, 100u);
}

// The implicit kernel's clip2d refuses what the exact kernel refuses, with the same codes.
TEST(SutherlandHodgmanImplicit, BadBoundariesAreTypedErrors) {
  const ImplicitKernel k;
  const auto subject = make_clip_polygon(k, std::vector<D2>{{0, 0}, {1, 0}, {0, 1}});
  auto code = [&](const std::vector<D2>& b) {
    try {
      clip2d(k, subject, b);
    } catch (const Error& e) {
      return e.code();
    }
    return ErrorCode::internal;
  };
  EXPECT_EQ(code({{0, 0}, {1, 1}}), ErrorCode::degenerate);
  EXPECT_EQ(code({{0, 0}, {1, 1}, {2, 2}}), ErrorCode::degenerate);
  EXPECT_EQ(code({{0, 0}, {2, 0}, {1, 0.5}, {2, 2}, {0, 2}}), ErrorCode::bad_argument);
  EXPECT_THROW(make_clip_polygon(k, std::vector<D2>{{0, 0}, {1, 0}}, std::vector<std::vector<double>>{{1.0}}), Error);
}

}  // namespace
