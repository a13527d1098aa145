// predicates/stabbing_lines.hpp: the stabbing-line LP on portal sequences whose answer is
// known independently: a witness line checked here by plane crossings in rationals, or a
// sequence that convexity rules out.
#include <sightline/predicates/stabbing_lines.hpp>

#include <gtest/gtest.h>

#include <random>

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
