// predicates/clip_space.hpp: the side of a clip plane of a clip-space cut point, against the
// sign of the plane's function at the exact cut point computed here in rationals (the point
// from its parameter or its barycentric weights, each found by solving the defining
// equations directly), on inputs built so that the cut lies within rounding of the plane:
// there the filter must give way to the exact stages, and they must still agree.
#include <sightline/predicates/clip_space.hpp>

#include <gtest/gtest.h>

#include <array>
#include <random>

namespace sightline::clip_space {
namespace {

using Q = mpq_class;
using QP = std::array<Q, 4>;

QP rational(const P4& p) { return {Q(p[0]), Q(p[1]), Q(p[2]), Q(p[3])}; }

// f_h at a rational point, written from the plane list (not from plane_terms).
Q f(const QP& p, int h) {
  const Q& w = p[3];
  switch (h) {
    case 0: return w + p[0];
    case 1: return w - p[0];
    case 2: return w + p[1];
    case 3: return w - p[1];
    case 4: return w + p[2];
    case 5: return w - p[2];
    default: return p[2];
  }
}

int sgn_of(const Q& x) { return sgn(x); }

// Points near X = (1, 1, 1, 1), which lies on planes 1, 3 and 5 (w = x, w = y, w = z).
P4 near_corner(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> d(-1, 1);
  return {1 + scale * d(rng), 1 + scale * d(rng), 1 + scale * d(rng), 1 + scale * d(rng)};
}

TEST(ClipSpace, EdgeCutSidesAgreeWithRationals) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> d(-1, 1);
  const auto before = indirect::stats;
  int checked = 0, zero = 0;
  for (int n = 0; n < 20000; ++n) {
    // An edge through (about) X, crossing plane 1, and tested against planes 3 and 5,
    // which X also lies on: the cut is within rounding of them.
    P4 dir{d(rng), d(rng), d(rng), d(rng)};
    const P4 p{1 + dir[0], 1 + dir[1], 1 + dir[2], 1 + dir[3]};
    const double back = 0.5 + d(rng) * 0.25;
    const P4 q{1 - back * dir[0], 1 - back * dir[1], 1 - back * dir[2], 1 - back * dir[3]};
    for (int i : {1, 0, 6}) {
      const Sign den = edge_denominator(p, q, i);
      const QP qp = rational(p), qq = rational(q);
      const Q fp = f(qp, i), fq = f(qq, i);
      if (sgn(fp) * sgn(fq) >= 0) {
        EXPECT_EQ(den, Sign::zero) << n;
        continue;
      }
      EXPECT_EQ(to_int(den), sgn(Q(fp - fq))) << n;
      const Q t = fp / (fp - fq);
      QP x;
      for (int a = 0; a < 4; ++a) x[a] = qp[a] + t * (qq[a] - qp[a]);
      ASSERT_EQ(sgn(f(x, i)), 0);
      for (int k : {3, 5, 2, 6}) {
        const int got = to_int(edge_numerator(p, q, i, k)) * to_int(den);
        EXPECT_EQ(got, sgn_of(f(x, k))) << n << " planes " << i << " " << k;
        ++checked, zero += got == 0;
      }
    }
  }
  EXPECT_GT(checked, 20000);
  EXPECT_GT(indirect::stats.running_decided + indirect::stats.expansion_fallbacks + indirect::stats.gmp_fallbacks,
            before.running_decided + before.expansion_fallbacks + before.gmp_fallbacks)
      << "no case reached the exact stages";
}

TEST(ClipSpace, CornerSidesAgreeWithRationals) {
  std::mt19937_64 rng(5);
  const auto before = indirect::stats;
  int checked = 0, exactly_on = 0;
  for (int n = 0; n < 20000; ++n) {
    const double scale = n % 3 == 0 ? 1e-12 : n % 3 == 1 ? 1e-3 : 1.0;
    // A triangle around X: its plane meets planes 1 and 3 near X, which is near plane 5.
    // Every 10th triangle has a vertex exactly at X, so that the corner can be on plane 5.
    P4 a = near_corner(rng, scale), b = near_corner(rng, 1.0), c = near_corner(rng, 1.0);
    if (n % 10 == 0) a = {1, 1, 1, 1};
    const Sign den = corner_denominator(a, b, c, 1, 3);
    const QP qa = rational(a), qb = rational(b), qc = rational(c);
    const Q ai = f(qa, 1), bi = f(qb, 1), ci = f(qc, 1), aj = f(qa, 3), bj = f(qb, 3), cj = f(qc, 3);
    // Solve alpha + beta + gamma = 1, alpha ai + beta bi + gamma ci = 0, ... by elimination.
    const Q dd = ai * (bj - cj) - bi * (aj - cj) + ci * (aj - bj);
    EXPECT_EQ(to_int(den), sgn(dd)) << n;
    if (sgn(dd) == 0) continue;
    const auto wt = corner_weights(a, b, c, 1, 3);
    QP x;
    for (int k = 0; k < 4; ++k) x[k] = wt[0] * qa[k] + wt[1] * qb[k] + wt[2] * qc[k];
    ASSERT_EQ(wt[0] + wt[1] + wt[2], Q(1));
    ASSERT_EQ(sgn(f(x, 1)), 0);
    ASSERT_EQ(sgn(f(x, 3)), 0);
    for (int k : {5, 0, 6}) {
      const int got = to_int(corner_numerator(a, b, c, 1, 3, k)) * to_int(den);
      EXPECT_EQ(got, sgn_of(f(x, k))) << n << " plane " << k;
      ++checked, exactly_on += got == 0;
    }
  }
  EXPECT_GT(checked, 50000);
  EXPECT_GT(exactly_on, 100) << "no corner exactly on a third plane";
  EXPECT_GT(indirect::stats.running_decided + indirect::stats.expansion_fallbacks + indirect::stats.gmp_fallbacks,
            before.running_decided + before.expansion_fallbacks + before.gmp_fallbacks)
      << "no case reached the exact stages";
}

TEST(ClipSpace, NonFiniteInputIsATypedError) {
  const P4 p{1, 2, 3, INFINITY}, q{0, 0, 0, 1};
  EXPECT_THROW(edge_numerator(p, q, 0, 1), Error);
  EXPECT_THROW(corner_numerator(p, q, q, 0, 1, 2), Error);
  EXPECT_THROW(edge_numerator(q, q, 0, 9), Error);
}

}  // namespace
}  // namespace sightline::clip_space
