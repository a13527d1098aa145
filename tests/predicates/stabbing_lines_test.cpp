// predicates/stabbing_lines.hpp: the stabbing-line LP on portal sequences whose answer is
// known independently: a witness line checked here by plane crossings in rationals, or a
// sequence that convexity rules out.
#include <sightline/predicates/stabbing_lines.hpp>

#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <utility>

namespace sightline::stabbing {
namespace {

using Q = mpq_class;

// An axis-aligned square portal on the plane x = x0, y in [y0, y1], z in [z0, z1],
// crossed towards +x (or -x).
Portal square_x(const Q& x0, const Q& y0, const Q& y1, const Q& z0, const Q& z1, int direction = 1) {
  return {{{x0, y0, z0}, {x0, y1, z0}, {x0, y1, z1}, {x0, y0, z1}}, {Q(direction), 0, 0}};
}

// Whether the line p + t d crosses the plane x = x0 inside the square (closed), by its
// crossing point in rationals.
bool crosses(const Point& p, const Point& d, const Q& x0, const Q& y0, const Q& y1, const Q& z0, const Q& z1) {
  if (d[0] == 0) return false;
  const Q t = (x0 - p[0]) / d[0];
  const Q y = p[1] + t * d[1], z = p[2] + t * d[2];
  return y0 <= y && y <= y1 && z0 <= z && z <= z1;
}

TEST(StabbingLines, AlignedSquaresAreStabbed) {
  EXPECT_TRUE(stabbing_cone_nonempty({square_x(0, 0, 1, 0, 1), square_x(1, 0, 1, 0, 1), square_x(2, 0, 1, 0, 1)}));
}

TEST(StabbingLines, AZigzagIsRefuted) {
  // A line through the first and third squares (y in [0, 1] at x = 0 and x = 2) has y in
  // [0, 1] at x = 1, by convexity: it cannot pass y in [10, 11] there.
  EXPECT_FALSE(stabbing_cone_nonempty({square_x(0, 0, 1, 0, 1), square_x(1, 10, 11, 0, 1), square_x(2, 0, 1, 0, 1)}));
  // Crossed in the other direction (-x) every portal must be reversed too.
  EXPECT_FALSE(stabbing_cone_nonempty({square_x(0, 0, 1, 0, 1, -1), square_x(1, 10, 11, 0, 1, -1), square_x(2, 0, 1, 0, 1, -1)}));
}

TEST(StabbingLines, ASingleCommonPointIsEnough) {
  // Squares [0, 1]^2 at x = 0, [1, 2]^2 at x = 1, [2, 3]^2 at x = 2 (y and z): the line
  // through (0, 1, 1) and (2, 2, 2) meets the outer ones at corners and the middle one at
  // (1, 1.5, 1.5). Closed portals: stabbed.
  EXPECT_TRUE(stabbing_cone_nonempty({square_x(0, 0, 1, 0, 1), square_x(1, 1, 2, 1, 2), square_x(2, 2, 3, 2, 3)}));
  // y in [0, 1] at x = 0 and [2, 3] at x = 2 put y in [1, 2] at x = 1 (convexity): a middle
  // square with y in [2.001, 3] is out of reach.
  EXPECT_FALSE(stabbing_cone_nonempty({square_x(0, 0, 1, 0, 1), square_x(1, Q(2001, 1000), 3, 0, 1), square_x(2, 2, 3, 0, 1)}));
}

TEST(StabbingLines, RandomSequencesAgreeWithWitnessesAndConvexity) {
  // Random squares on x = 0, 1, ..., m - 1. When a random line crosses all of them, the LP
  // must find the cone non-empty; when the y or z intervals at x = 0 and x = 2 force (by
  // convexity) an interval at x = 1 that misses the middle square, it must refute.
  std::mt19937_64 rng(4);
  std::uniform_int_distribution<int> coord(-12, 12), width(1, 30);
  int stabbed = 0, refuted = 0;
  for (int n = 0; n < 600; ++n) {
    std::vector<Portal> ps;
    Q lo[3][2], hi[3][2];
    for (int i = 0; i < 3; ++i)
      for (int a = 0; a < 2; ++a) lo[i][a] = Q(coord(rng), 8), hi[i][a] = lo[i][a] + Q(width(rng), 8);
    for (int i = 0; i < 3; ++i) ps.push_back(square_x(i, lo[i][0], hi[i][0], lo[i][1], hi[i][1]));
    const bool got = stabbing_cone_nonempty(ps);
    // Lines through both outer squares reach, at x = 1, the averages of their points.
    bool ruled_out = false;
    for (int a = 0; a < 2; ++a) {
      const Q mid_lo = (lo[0][a] + lo[2][a]) / 2, mid_hi = (hi[0][a] + hi[2][a]) / 2;
      if (mid_hi < lo[1][a] || hi[1][a] < mid_lo) ruled_out = true;
    }
    if (ruled_out) {
      EXPECT_FALSE(got) << n;
      ++refuted;
    }
    // A witness: the line through the centres of the outer squares' overlap with the middle.
    const Point p{0, (lo[0][0] + hi[0][0]) / 2, (lo[0][1] + hi[0][1]) / 2}, q{2, (lo[2][0] + hi[2][0]) / 2, (lo[2][1] + hi[2][1]) / 2};
    const Point d{q[0] - p[0], q[1] - p[1], q[2] - p[2]};
    if (crosses(p, d, 1, lo[1][0], hi[1][0], lo[1][1], hi[1][1])) {
      EXPECT_TRUE(got) << n;
      ++stabbed;
    }
  }
  EXPECT_GT(stabbed, 20);
  EXPECT_GT(refuted, 20);
}

// A null vector of the rows with u != 0, checked here: every side 0.
void expect_affine_null_vector(const std::vector<Row>& rows) {
  const auto x = detail::affine_null_vector(rows);
  ASSERT_TRUE(x.has_value());
  EXPECT_TRUE(sgn((*x)[0]) != 0 || sgn((*x)[1]) != 0 || sgn((*x)[2]) != 0);
  for (const Row& r : rows) {
    Q side = 0;
    for (std::size_t j = 0; j < 6; ++j) side += r[j] * (*x)[j];
    EXPECT_EQ(sgn(side), 0);
  }
}

// The null-space rule: the edge lines of parallel portals all meet a line at infinity (u =
// 0), which is no line of sight; portals on two crossing planes share an affine line (their
// planes' common line), whose sides are all 0.
TEST(StabbingLines, TheNullSpaceHoldsAnAffineLineOnlyForCrossingPlanes) {
  std::vector<Row> parallel;
  for (const Portal& p : {square_x(0, 0, 1, 0, 1), square_x(1, 10, 11, 0, 1), square_x(2, 0, 1, 0, 1)})
    for (const Row& r : stabbing_rows(p)) parallel.push_back(r);
  EXPECT_FALSE(detail::affine_null_vector(parallel));
  std::vector<Row> crossing = stabbing_rows(square_x(0, 0, 1, 0, 1));
  const Portal on_y{{{3, 5, 0}, {4, 5, 0}, {4, 5, 1}, {3, 5, 1}}, {0, 1, 0}};
  for (const Row& r : stabbing_rows(on_y)) crossing.push_back(r);
  expect_affine_null_vector(crossing);
  // Planes x = 0 and y = 0 meet in the z axis, whose v = p x u is 0: its null vector has no
  // v part at all.
  std::vector<Row> through_origin = stabbing_rows(square_x(0, 2, 3, 0, 1));
  const Portal on_y0{{{3, 0, 0}, {4, 0, 0}, {4, 0, 1}, {3, 0, 1}}, {0, 1, 0}};
  for (const Row& r : stabbing_rows(on_y0)) through_origin.push_back(r);
  expect_affine_null_vector(through_origin);
}

// A tilted convex portal near the plane x = x0: a quadrilateral around (x0, cy, cz) whose
// corners move off the plane by a common linear tilt, crossed towards +x.
Portal tilted(std::mt19937_64& rng, int x0) {
  std::uniform_int_distribution<int> centre(-16, 16), half(1, 12), tilt(-3, 3);
  const Q cy(centre(rng), 4), cz(centre(rng), 4), hy(half(rng), 4), hz(half(rng), 4), ty(tilt(rng), 8), tz(tilt(rng), 8);
  Portal p;
  for (const auto& [sy, sz] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
    const Q y = cy + sy * hy, z = cz + sz * hz;
    p.polygon.push_back({x0 + ty * (y - cy) + tz * (z - cz), y, z});
  }
  p.forward = {1, 0, 0};
  return p;
}

// Whether the line through p and q crosses the closed convex portal forward, by its
// crossing point with the portal's plane and the edge orientations about the normal, in
// rationals (independent of the Plucker rows).
bool crosses_portal(const Point& p, const Point& q, const Portal& portal) {
  const auto& v = portal.polygon;
  const Point d = detail::sub(q, p);
  const Point n = detail::cross(detail::sub(v[1], v[0]), detail::sub(v[2], v[0]));
  const Q nd = detail::dot(n, d);
  if (sgn(nd) == 0 || sgn(Q(detail::dot(portal.forward, d))) <= 0) return false;
  const Q t = detail::dot(n, detail::sub(v[0], p)) / nd;
  const Point x{p[0] + t * d[0], p[1] + t * d[1], p[2] + t * d[2]};
  int pos = 0, neg = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const int s = sgn(Q(detail::dot(n, detail::cross(detail::sub(v[(i + 1) % v.size()], v[i]), detail::sub(x, v[i])))));
    pos += s > 0, neg += s < 0;
  }
  return pos == 0 || neg == 0;
}

// Sequences of three to five tilted portals. A refuted one: no sampled line from a point of
// the first portal to a point of the last crosses all the middle ones, and its multipliers
// are positive with A^T y = 0; a possible one: its cone point has every side >= 0 and one
// positive (both checked here). A sequence that a sampled line stabs must be possible.
TEST(StabbingLines, CertificatesHoldAndRefutedSequencesAreMissedBySampledLines) {
  std::mt19937_64 rng(9);
  std::uniform_int_distribution<int> weight(1, 64);
  int refuted = 0, possible = 0, witnessed = 0;
  for (int n = 0; n < 300; ++n) {
    const int count = 3 + n % 3;
    std::vector<Portal> ps;
    for (int i = 0; i < count; ++i) ps.push_back(tilted(rng, 2 * i));
    std::vector<Row> rows;
    for (const Portal& p : ps)
      for (const Row& r : stabbing_rows(p)) rows.push_back(r);
    const ConeTest got = stabbing_cone_test(rows);
    auto sample = [&](const Portal& p) {  // a point of the portal: a random convex combination of its corners
      Point x{0, 0, 0};
      Q total = 0;
      for (const Point& c : p.polygon) {
        const Q w = weight(rng);
        total += w;
        for (int a = 0; a < 3; ++a) x[a] += w * c[a];
      }
      for (int a = 0; a < 3; ++a) x[a] /= total;
      return x;
    };
    bool stabbed = false;
    for (int s = 0; s < 60 && !stabbed; ++s) {
      const Point a = sample(ps.front()), b = sample(ps.back());
      const Point before{a[0] - (b[0] - a[0]), a[1] - (b[1] - a[1]), a[2] - (b[2] - a[2])};
      bool all = true;
      for (const Portal& p : ps) all = all && crosses_portal(before, b, p);
      stabbed = all;
    }
    if (got.possible) {
      ++possible;
      Q sum = 0;
      for (const Row& r : rows) {
        Q side = 0;
        for (std::size_t j = 0; j < 6; ++j) side += r[j] * got.line[j];
        EXPECT_GE(sgn(side), 0) << n;
        sum += side;
      }
      // A positive sum, or every side 0 for an affine line (u != 0) in A's null space.
      EXPECT_TRUE(sgn(sum) > 0 || sgn(got.line[0]) != 0 || sgn(got.line[1]) != 0 || sgn(got.line[2]) != 0) << n;
    } else {
      ++refuted;
      EXPECT_FALSE(stabbed) << n << ": a sampled line crosses every portal of a refuted sequence";
      ASSERT_EQ(got.multipliers.size(), rows.size());
      for (std::size_t c = 0; c < 6; ++c) {
        Q s = 0;
        for (std::size_t j = 0; j < rows.size(); ++j) s += got.multipliers[j] * rows[j][c];
        EXPECT_EQ(sgn(s), 0) << n;
      }
      for (const Q& y : got.multipliers) EXPECT_GT(sgn(y), 0) << n;
    }
    witnessed += stabbed;
  }
  std::printf("tilted sequences: %d possible (%d with a sampled stabbing line), %d refuted\n", possible, witnessed, refuted);
  EXPECT_GT(refuted, 30);
  EXPECT_GT(witnessed, 30);
}

TEST(StabbingLines, ADegeneratePortalIsATypedError) {
  Portal flat{{{0, 0, 0}, {0, 1, 0}, {0, 2, 0}}, {1, 0, 0}};
  try {
    stabbing_cone_nonempty({flat, square_x(1, 0, 1, 0, 1)});
    ADD_FAILURE() << "a portal with no area was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::degenerate);
  }
  Portal two{{{0, 0, 0}, {0, 1, 0}}, {1, 0, 0}};
  EXPECT_THROW(stabbing_cone_nonempty({two}), Error);
}

}  // namespace
}  // namespace sightline::stabbing
