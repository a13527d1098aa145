// predicates/filtered.hpp: the filtered predicates must equal the exact ones on every finite
// input, whichever path decides (the static filter, the stack expansions, or GMP), and must
// reject NaN and infinite coordinates with ErrorCode::non_finite.
//
// The inputs: random; degenerate and near-degenerate (float-grid points exactly collinear or
// coplanar, then moved by 1-4 ulps); full-mantissa near-degenerate configurations; every
// binary magnitude from 2^-1074 (subnormal) to 2^1023 (where naive evaluation overflows);
// mixtures of subnormal, normal and huge coordinates; the Kettner et al. grid rescaled
// into the subnormal and the overflow ranges; the edges of the expansions' certified range;
// and cases mined (by search) to maximise the naive evaluation's rounding error, which catch
// an error bound that is too small. filtered::stats shows which paths ran. The stage-B short
// cuts of the exact path are also checked with each TwoProduct they are compiled for.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <utility>
#include <vector>

#include <sightline/geom/kernel/double_kernel.hpp>
#include <sightline/geom/kernel/exact_kernel.hpp>
#include <sightline/geom/kernel/filtered_kernel.hpp>
#include <sightline/predicates/expansion.hpp>
#include <sightline/predicates/filtered.hpp>
#include <sightline/predicates/polynomials.hpp>
#include <sightline/predicates/rounding.hpp>

#include "../support/test_support.hpp"

namespace sltest {
namespace {

namespace gen = sightline::gen;
namespace filtered = sightline::filtered;
using sightline::DoubleKernel;
using sightline::ErrorCode;
using sightline::ExactKernel;
using sightline::FilteredKernel;
using sightline::Plane3;
using sightline::Rng;
using sightline::Vector2;
using sightline::Vector3;

using Args = std::array<double, 12>;

// The input families: the generator's three, and full-mantissa near-degenerate ones.
enum class Fam { random, degenerate, near_degenerate, full_mantissa };
constexpr std::array<Fam, 4> kFams = {Fam::random, Fam::degenerate, Fam::near_degenerate, Fam::full_mantissa};
constexpr const char* name(Fam f) {
  switch (f) {
    case Fam::random: return "random";
    case Fam::degenerate: return "degenerate";
    case Fam::near_degenerate: return "near-degenerate";
    case Fam::full_mantissa: return "full-mantissa";
  }
  return "?";
}
gen::Family to_gen(Fam f) {
  return f == Fam::random ? gen::Family::random : f == Fam::degenerate ? gen::Family::degenerate : gen::Family::near_degenerate;
}

const FilteredKernel fk;
const ExactKernel ek;
const DoubleKernel dk;

mpq_class Q(double x) { return mpq_class(x); }
Point2<double> D2(const Args& a, int i) { return {a[i], a[i + 1]}; }
Point3<double> D3(const Args& a, int i) { return {a[i], a[i + 1], a[i + 2]}; }
Point2<mpq_class> Q2(const Args& a, int i) { return {Q(a[i]), Q(a[i + 1])}; }
Point3<mpq_class> Q3(const Args& a, int i) { return {Q(a[i]), Q(a[i + 1]), Q(a[i + 2])}; }

// Rounds the exact value to double (it never overflows for the generators' magnitudes).
double rd(const mpq_class& q) { return sightline::round_to_double(q); }
int ulps(Rng& rng) { return static_cast<int>(rng.uniform_int(1, 4)) * (rng.coin() ? 1 : -1); }
// Moves x by a few ulps: float ulps for the float-grid families (so that the case stays on the
// float grid, and a zero becomes +-2^-149, not a double subnormal), double ulps otherwise.
double nudge(double x, Fam f, Rng& rng) {
  const bool on_float_grid = f != Fam::full_mantissa && gen::is_float(x) && std::fabs(x) < 0x1p100;
  return on_float_grid ? gen::float_ulps(x, ulps(rng)) : double_ulps(x, ulps(rng));
}

template <std::size_t N, class P>
void put(Args& a, const std::array<P, N>& pts) {
  std::size_t i = 0;
  for (auto p : pts) for_coords(p, [&](double x) { a[i++] = x; });
}

// Power-of-two rescaling of a contiguous block of arguments so that its largest entry has
// exponent `target`; returns the shift (0 for an all-zero block).
int rescale_block(Args& a, int from, int to, int target) {
  int e = std::numeric_limits<int>::min();
  for (int i = from; i < to; ++i)
    if (a[i] != 0) e = std::max(e, std::ilogb(a[i]));
  if (e == std::numeric_limits<int>::min()) return 0;
  for (int i = from; i < to; ++i) a[i] = std::ldexp(a[i], target - e);
  return target - e;
}

struct Predicate {
  const char* name;
  int arity;
  void (*make)(Rng&, Fam, Args&);
  // Homogeneous power-of-two rescaling towards magnitude 2^target (keeps a degenerate case
  // degenerate when no bit is lost). Returns false if the result is not finite.
  bool (*rescale)(Args&, int target, Rng&);
  Sign (*filtered)(const Args&);  // through FilteredKernel (which calls sightline::filtered::*)
  Sign (*exact)(const Args&);     // through ExactKernel (GMP rationals)
  Sign (*naive)(const Args&);     // through DoubleKernel (may throw non_finite_result)
};

bool finite(const Args& a, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(a[i])) return false;
  return true;
}

bool rescale_points(Args& a, int target, Rng&, int n) {
  rescale_block(a, 0, n, target);
  return finite(a, n);
}

// ---- orient2d -------------------------------------------------------------------------
void make_o2(Rng& rng, Fam f, Args& a) {
  if (f == Fam::full_mantissa) put(a, near_collinear_full(rng));
  else put(a, gen::points2(rng, to_gen(f)));
}
// ---- orient3d -------------------------------------------------------------------------
void make_o3(Rng& rng, Fam f, Args& a) {
  if (f == Fam::full_mantissa) put(a, near_coplanar_full(rng));
  else put(a, gen::points3(rng, to_gen(f)));
}
// ---- plane_side: n (0..2), d (3), s (4..6) --------------------------------------------
// The plane through three points: n = (q - p) x (r - p) and d = -n . p, exact then rounded
// (exact whenever representable, so the degenerate family gives exact zeros).
void make_plane(Rng& rng, Fam f, Args& a) {
  const auto pts = f == Fam::full_mantissa ? near_coplanar_full(rng) : gen::points3(rng, to_gen(f));
  const mpq_class ux = Q(pts[1].x) - pts[0].x, uy = Q(pts[1].y) - pts[0].y, uz = Q(pts[1].z) - pts[0].z;
  const mpq_class vx = Q(pts[2].x) - pts[0].x, vy = Q(pts[2].y) - pts[0].y, vz = Q(pts[2].z) - pts[0].z;
  const mpq_class nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
  const double n0 = rd(nx), n1 = rd(ny), n2 = rd(nz);
  const double d = rd(-(Q(n0) * pts[0].x + Q(n1) * pts[0].y + Q(n2) * pts[0].z));
  a = {n0, n1, n2, d, pts[3].x, pts[3].y, pts[3].z};
}
bool rescale_plane(Args& a, int target, Rng& rng) {
  const Args orig = a;
  for (int attempt = 0; attempt < 8; ++attempt) {
    a = orig;
    const int kn = rescale_block(a, 0, 3, target);
    const int ks = rescale_block(a, 4, 7, static_cast<int>(rng.uniform_int(-1074, 1023)));
    a[3] = std::ldexp(orig[3], kn + ks);  // n . s scales by 2^(kn + ks): so must d
    if (finite(a, 7)) return true;
  }
  a = orig;
  return true;
}
// ---- dot2: a (0..1), b (2..3); dot3: a (0..2), b (3..5) ------------------------------
void make_dot2(Rng& rng, Fam f, Args& a) {
  const auto pts = f == Fam::full_mantissa ? near_collinear_full(rng) : gen::points2(rng, to_gen(f));
  const double ax = pts[1].x - pts[0].x, ay = pts[1].y - pts[0].y;
  double bx = pts[2].x - pts[0].x, by = pts[2].y - pts[0].y;
  if (f == Fam::full_mantissa) {  // a rotated by 90 degrees and scaled by t, rounded
    const double t = 1.0 + static_cast<double>(rng() >> 12) * 0x1p-52;
    bx = -ay * t;
    by = ax * t;
  } else if (f != Fam::random) {  // perpendicular, then a few ulps off
    bx = -ay;
    by = ax;
    if (f != Fam::degenerate) {
      double& c = rng.coin() ? bx : by;
      c = nudge(c, f, rng);
    }
  }
  a = {ax, ay, bx, by};
}
void make_dot3(Rng& rng, Fam f, Args& a) {
  const auto pts = f == Fam::full_mantissa ? near_coplanar_full(rng) : gen::points3(rng, to_gen(f));
  const double ax = pts[1].x - pts[0].x, ay = pts[1].y - pts[0].y, az = pts[1].z - pts[0].z;
  double b[3] = {pts[2].x - pts[0].x, pts[2].y - pts[0].y, pts[2].z - pts[0].z};
  if (f != Fam::random) {
    // b = a x c for the rounded c = s - p: rounded, so nearly (or, for small integers,
    // exactly) perpendicular to a.
    const mpq_class cx = Q(pts[3].x) - pts[0].x, cy = Q(pts[3].y) - pts[0].y, cz = Q(pts[3].z) - pts[0].z;
    b[0] = rd(ay * cz - az * cy);
    b[1] = rd(az * cx - ax * cz);
    b[2] = rd(ax * cy - ay * cx);
    if (f != Fam::degenerate) {
      const auto j = rng.uniform_int(0, 2);
      b[j] = nudge(b[j], f, rng);
    }
  }
  a = {ax, ay, az, b[0], b[1], b[2]};
}
bool rescale_dot(Args& a, int target, Rng& rng, int dim) {
  rescale_block(a, 0, dim, target);
  rescale_block(a, dim, 2 * dim, static_cast<int>(rng.uniform_int(-1074, 1023)));
  return finite(a, 2 * dim);
}
// ---- compare_squared_distance: p, q, r -------------------------------------------------
// Degenerate: r = p + (q - p) rotated by 90 degrees (2D) or with its coordinates shifted
// cyclically (3D), exactly equidistant when computed exactly; near: r then moved by ulps.
void make_csd2(Rng& rng, Fam f, Args& a) {
  auto pts = f == Fam::full_mantissa ? near_collinear_full(rng) : gen::points2(rng, to_gen(f));
  if (f != Fam::random) {
    pts[2] = {pts[0].x - (pts[1].y - pts[0].y), pts[0].y + (pts[1].x - pts[0].x)};
    if (f != Fam::degenerate) pts[2].x = nudge(pts[2].x, f, rng);
  }
  put(a, pts);
}
void make_csd3(Rng& rng, Fam f, Args& a) {
  auto pts = f == Fam::full_mantissa ? near_coplanar_full(rng) : gen::points3(rng, to_gen(f));
  if (f != Fam::random) {
    pts[2] = {pts[0].x + (pts[1].y - pts[0].y), pts[0].y + (pts[1].z - pts[0].z), pts[0].z + (pts[1].x - pts[0].x)};
    if (f != Fam::degenerate) pts[2].z = nudge(pts[2].z, f, rng);
  }
  std::array<Point3<double>, 3> three = {pts[0], pts[1], pts[2]};
  put(a, three);
}

const std::array<Predicate, 7> kPredicates = {{
    {"orient2d", 6, make_o2, [](Args& a, int t, Rng& r) { return rescale_points(a, t, r, 6); },
     [](const Args& a) { return fk.orient2d(D2(a, 0), D2(a, 2), D2(a, 4)); },
     [](const Args& a) { return ek.orient2d(Q2(a, 0), Q2(a, 2), Q2(a, 4)); },
     [](const Args& a) { return dk.orient2d(D2(a, 0), D2(a, 2), D2(a, 4)); }},
    {"orient3d", 12, make_o3, [](Args& a, int t, Rng& r) { return rescale_points(a, t, r, 12); },
     [](const Args& a) { return fk.orient3d(D3(a, 0), D3(a, 3), D3(a, 6), D3(a, 9)); },
     [](const Args& a) { return ek.orient3d(Q3(a, 0), Q3(a, 3), Q3(a, 6), Q3(a, 9)); },
     [](const Args& a) { return dk.orient3d(D3(a, 0), D3(a, 3), D3(a, 6), D3(a, 9)); }},
    {"side_of_plane", 7, make_plane, rescale_plane,
     [](const Args& a) { return fk.side_of_plane(Plane3<double>{{a[0], a[1], a[2]}, a[3]}, D3(a, 4)); },
     [](const Args& a) { return ek.side_of_plane(Plane3<mpq_class>{{Q(a[0]), Q(a[1]), Q(a[2])}, Q(a[3])}, Q3(a, 4)); },
     [](const Args& a) { return dk.side_of_plane(Plane3<double>{{a[0], a[1], a[2]}, a[3]}, D3(a, 4)); }},
    {"dot2", 4, make_dot2, [](Args& a, int t, Rng& r) { return rescale_dot(a, t, r, 2); },
     [](const Args& a) { return fk.dot_sign(Vector2<double>{a[0], a[1]}, Vector2<double>{a[2], a[3]}); },
     [](const Args& a) { return ek.dot_sign(Vector2<mpq_class>{Q(a[0]), Q(a[1])}, Vector2<mpq_class>{Q(a[2]), Q(a[3])}); },
     [](const Args& a) { return dk.dot_sign(Vector2<double>{a[0], a[1]}, Vector2<double>{a[2], a[3]}); }},
    {"dot3", 6, make_dot3, [](Args& a, int t, Rng& r) { return rescale_dot(a, t, r, 3); },
     [](const Args& a) { return fk.dot_sign(Vector3<double>{a[0], a[1], a[2]}, Vector3<double>{a[3], a[4], a[5]}); },
     [](const Args& a) {
       return ek.dot_sign(Vector3<mpq_class>{Q(a[0]), Q(a[1]), Q(a[2])}, Vector3<mpq_class>{Q(a[3]), Q(a[4]), Q(a[5])});
     },
     [](const Args& a) { return dk.dot_sign(Vector3<double>{a[0], a[1], a[2]}, Vector3<double>{a[3], a[4], a[5]}); }},
    {"compare_squared_distance2", 6, make_csd2, [](Args& a, int t, Rng& r) { return rescale_points(a, t, r, 6); },
     [](const Args& a) { return fk.compare_squared_distance(D2(a, 0), D2(a, 2), D2(a, 4)); },
     [](const Args& a) { return ek.compare_squared_distance(Q2(a, 0), Q2(a, 2), Q2(a, 4)); },
     [](const Args& a) { return dk.compare_squared_distance(D2(a, 0), D2(a, 2), D2(a, 4)); }},
    {"compare_squared_distance3", 9, make_csd3, [](Args& a, int t, Rng& r) { return rescale_points(a, t, r, 9); },
     [](const Args& a) { return fk.compare_squared_distance(D3(a, 0), D3(a, 3), D3(a, 6)); },
     [](const Args& a) { return ek.compare_squared_distance(Q3(a, 0), Q3(a, 3), Q3(a, 6)); },
     [](const Args& a) { return dk.compare_squared_distance(D3(a, 0), D3(a, 3), D3(a, 6)); }},
}};

std::string show_args(const Predicate& p, const Args& a) {
  std::string s = std::string(p.name) + "(";
  for (int i = 0; i < p.arity; ++i) s += (i ? ", " : "") + hex(a[i]);
  return s + ")";
}

// Compares filtered with exact on one case; a thrown exception is a failure too.
void compare(Failures& f, const Predicate& p, const Args& a, SignCounts* counts = nullptr) {
  try {
    const Sign want = p.exact(a);
    if (counts) counts->add(want);
    f.equal(p.filtered(a), want, [&] { return show_args(p, a); });
  } catch (const std::exception& e) {
    f.check(false, [&] { return show_args(p, a) + " threw: " + e.what(); });
  }
}

struct StatsDelta {
  filtered::Stats before = filtered::stats;
  std::uint64_t expansion() const { return filtered::stats.expansion_fallbacks - before.expansion_fallbacks; }
  std::uint64_t gmp() const { return filtered::stats.gmp_fallbacks - before.gmp_fallbacks; }
};

// ---- mining the naive evaluation's worst cases -------------------------------------------
//
// A filter is only as good as its error bound, and random near-degenerate inputs rarely
// push the rounding error of the naive expression far beyond 1u times its permanent (the
// sum of the absolute values of its terms): a filter with a bound several times too small
// would still pass them. So these cases are mined: among many candidates, keep those where
// the naive double sign is wrong and |naive value| / (u * permanent) is largest, then climb
// (move one argument by 1-2 ulps while that ratio grows). A filter whose bound is below the
// ratio reached would certify a wrong sign on them.

Sign sign_of_double(double v) { return v > 0 ? Sign::positive : (v < 0 ? Sign::negative : Sign::zero); }

// The naive value (the filters' own expression tree) and its permanent, per predicate.
std::pair<double, double> naive_and_permanent(std::size_t pi, const Args& a) {
  switch (pi) {
    case 0: {
      const double ux = a[2] - a[0], uy = a[3] - a[1], vx = a[4] - a[0], vy = a[5] - a[1];
      const double l = ux * vy, r = uy * vx;
      return {l - r, std::fabs(l) + std::fabs(r)};
    }
    case 1: {
      const double ux = a[3] - a[0], uy = a[4] - a[1], uz = a[5] - a[2];
      const double vx = a[6] - a[0], vy = a[7] - a[1], vz = a[8] - a[2];
      const double wx = a[9] - a[0], wy = a[10] - a[1], wz = a[11] - a[2];
      const double m[6] = {vy * wz, vz * wy, vz * wx, vx * wz, vx * wy, vy * wx};
      const double det = (ux * (m[0] - m[1]) + uy * (m[2] - m[3])) + uz * (m[4] - m[5]);
      const double perm = (std::fabs(m[0]) + std::fabs(m[1])) * std::fabs(ux) +
                          (std::fabs(m[2]) + std::fabs(m[3])) * std::fabs(uy) + (std::fabs(m[4]) + std::fabs(m[5])) * std::fabs(uz);
      return {det, perm};
    }
    case 2: {
      const double p0 = a[0] * a[4], p1 = a[1] * a[5], p2 = a[2] * a[6];
      return {((p0 + p1) + p2) + a[3], std::fabs(p0) + std::fabs(p1) + std::fabs(p2) + std::fabs(a[3])};
    }
    case 3: {
      const double p0 = a[0] * a[2], p1 = a[1] * a[3];
      return {p0 + p1, std::fabs(p0) + std::fabs(p1)};
    }
    case 4: {
      const double p0 = a[0] * a[3], p1 = a[1] * a[4], p2 = a[2] * a[5];
      return {(p0 + p1) + p2, std::fabs(p0) + std::fabs(p1) + std::fabs(p2)};
    }
    case 5: {
      const double ax = a[0] - a[2], ay = a[1] - a[3], bx = a[0] - a[4], by = a[1] - a[5];
      const double x = ax * ax + ay * ay, y = bx * bx + by * by;
      return {x - y, x + y};
    }
    default: {
      const double ax = a[0] - a[3], ay = a[1] - a[4], az = a[2] - a[5], bx = a[0] - a[6], by = a[1] - a[7], bz = a[2] - a[8];
      const double x = (ax * ax + ay * ay) + az * az, y = (bx * bx + by * by) + bz * bz;
      return {x - y, x + y};
    }
  }
}

// The ratio |naive| / (u * permanent) when the naive sign is wrong, else -1. (Candidates come
// from unit-scale families, inside the expansions' range: their exact sign is cheap there,
// and the final comparison below is against GMP anyway.)
double mining_score(std::size_t pi, const Args& a) {
  const auto [v, perm] = naive_and_permanent(pi, a);
  if (!(perm > 0) || !std::isfinite(v)) return -1;
  const double ratio = std::fabs(v) / (perm * 0x1p-53);
  if (ratio < 0.25) return -1;  // cheap rejection: not a candidate worth an exact sign
  using E1 = sightline::expansion::Expansion<1>;
  namespace poly = sightline::poly;
  Sign exact;
  switch (pi) {
    case 0: exact = poly::orient2d(E1(a[0]), E1(a[1]), E1(a[2]), E1(a[3]), E1(a[4]), E1(a[5])).sign(); break;
    case 1:
      exact = poly::orient3d(E1(a[0]), E1(a[1]), E1(a[2]), E1(a[3]), E1(a[4]), E1(a[5]), E1(a[6]), E1(a[7]), E1(a[8]),
                             E1(a[9]), E1(a[10]), E1(a[11]))
                  .sign();
      break;
    case 2: exact = poly::plane_value(E1(a[0]), E1(a[1]), E1(a[2]), E1(a[3]), E1(a[4]), E1(a[5]), E1(a[6])).sign(); break;
    case 3: exact = poly::dot2(E1(a[0]), E1(a[1]), E1(a[2]), E1(a[3])).sign(); break;
    case 4: exact = poly::dot3(E1(a[0]), E1(a[1]), E1(a[2]), E1(a[3]), E1(a[4]), E1(a[5])).sign(); break;
    case 5: exact = poly::sqdist_difference2(E1(a[0]), E1(a[1]), E1(a[2]), E1(a[3]), E1(a[4]), E1(a[5])).sign(); break;
    default:
      exact = poly::sqdist_difference3(E1(a[0]), E1(a[1]), E1(a[2]), E1(a[3]), E1(a[4]), E1(a[5]), E1(a[6]), E1(a[7]),
                                       E1(a[8]))
                  .sign();
      break;
  }
  return exact == sign_of_double(v) ? -1 : ratio;
}

TEST(Filtered, MinedWorstCasesOfTheNaiveEvaluationMatchExact) {
  Failures f;
  for (std::size_t pi = 0; pi < kPredicates.size(); ++pi) {
    const Predicate& p = kPredicates[pi];
    Rng rng = Rng::for_case(108, pi, 0);
    std::vector<std::pair<double, Args>> pool;
    for (int i = 0; i < 40000; ++i) {
      Args a{};
      p.make(rng, i % 2 ? Fam::full_mantissa : Fam::near_degenerate, a);
      const double s = mining_score(pi, a);
      if (s > 0) pool.emplace_back(s, a);
    }
    std::sort(pool.begin(), pool.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
    if (pool.size() > 60) pool.resize(60);
    double best = 0;
    int beyond_one_u = 0;
    for (auto& [score, a] : pool) {
      for (int step = 0; step < 400; ++step) {
        Args b = a;
        const auto j = rng.uniform_int(0, p.arity - 1);
        b[j] = double_ulps(b[j], static_cast<int>(rng.uniform_int(-2, 2)));
        const double s = mining_score(pi, b);
        if (s > score) {
          score = s;
          a = b;
        }
      }
      best = std::max(best, score);
      beyond_one_u += score > 1.0;
      compare(f, p, a);
    }
    std::cout << "[ measured ] " << p.name << ": worst naive-double ratio |wrong value| / (u * permanent) = " << best
              << " (" << beyond_one_u << " of " << pool.size() << " mined cases beyond 1u)" << std::endl;
    // (dot2 has none here: its rounded sum of two rounded products gives false zeros, but
    // when both products share a binade their two half-ulp errors cannot outweigh a nonzero
    // rounded sum, so the sign does not flip.)
    if (pi != 3) {
      EXPECT_FALSE(pool.empty()) << p.name;
    }
    // orient2d, orient3d and the squared distances (whose subtraction of two large sums
    // cancels) reach beyond 1u; the sums of products stay just below it.
    if (pi == 0 || pi == 1 || pi >= 5) {
      EXPECT_GT(beyond_one_u, 5) << p.name << ": the mining should reach beyond 1u";
    }
  }
  SL_EXPECT_NO_FAILURES(f);
}

// The exact fallbacks' stage-B short cuts (taken when the differences q - p, ... are exact)
// are compiled for a portable TwoProduct and, in x86-64 builds without -mfma, also for a
// hardware FMA chosen at run time. A given machine takes only one of them through the public
// predicates, so both are called here directly (white box: filtered::detail).
TEST(Filtered, StageBShortCutsAreExactWithEveryProduct) {
  namespace detail = sightline::filtered::detail;
  using sightline::expansion::PortableProduct;
  Failures f;
  SignCounts counts;
  // The nine (or four) differences, if every one is exact; else nothing.
  auto exact_differences = [](const double* from, const double* to, int n, double* d) {
    for (int i = 0; i < n; ++i) {
      double t;
      sightline::expansion::two_diff(to[i], from[i % (n == 4 ? 2 : 3)], d[i], t);
      if (t != 0.0) return false;
    }
    return true;
  };
  for (int i = 0; i < 20000; ++i) {
    Rng rng = Rng::for_case(109, 0, static_cast<std::uint64_t>(i));
    const auto fam = i % 2 ? gen::Family::degenerate : gen::Family::near_degenerate;
    const auto a = gen::points2(rng, fam);
    const auto b = gen::points3(rng, fam);
    const double p2[2] = {a[0].x, a[0].y}, qr2[4] = {a[1].x, a[1].y, a[2].x, a[2].y};
    const double p3[3] = {b[0].x, b[0].y, b[0].z};
    const double qrs3[9] = {b[1].x, b[1].y, b[1].z, b[2].x, b[2].y, b[2].z, b[3].x, b[3].y, b[3].z};
    double d2[4], d3[9];
    if (exact_differences(p2, qr2, 4, d2)) {
      const Sign want = ek.orient2d(Point2<mpq_class>{Q(a[0].x), Q(a[0].y)}, Point2<mpq_class>{Q(a[1].x), Q(a[1].y)},
                                    Point2<mpq_class>{Q(a[2].x), Q(a[2].y)});
      counts.add(want);
      const auto at = [&] { return show(a); };
      f.equal(detail::orient2d_stage_b<PortableProduct>(d2[0], d2[1], d2[2], d2[3]), want, at);
#if defined(SIGHTLINE_RUNTIME_FMA)
      if (sightline::expansion::cpu_has_fma()) f.equal(detail::orient2d_stage_b_fma(d2[0], d2[1], d2[2], d2[3]), want, at);
#endif
    }
    if (exact_differences(p3, qrs3, 9, d3)) {
      const Sign want = ek.orient3d(Q3(Args{b[0].x, b[0].y, b[0].z}, 0), Q3(Args{b[1].x, b[1].y, b[1].z}, 0),
                                    Q3(Args{b[2].x, b[2].y, b[2].z}, 0), Q3(Args{b[3].x, b[3].y, b[3].z}, 0));
      counts.add(want);
      const auto at = [&] { return show(b); };
      f.equal(detail::orient3d_stage_b<PortableProduct>(d3), want, at);
#if defined(SIGHTLINE_RUNTIME_FMA)
      if (sightline::expansion::cpu_has_fma()) f.equal(detail::orient3d_stage_b_fma(d3), want, at);
#endif
    }
  }
  SL_EXPECT_NO_FAILURES(f);
  EXPECT_GT(counts.zero, 5000);
  EXPECT_GT(counts.pos + counts.neg, 5000);
}

// ---------------------------------------------------------------------------------------

TEST(Filtered, RandomInputsMatchExactAndRarelyFallBack) {
  Failures f;
  const StatsDelta stats;
  int calls = 0;
  for (std::size_t pi = 0; pi < kPredicates.size(); ++pi)
    for (int i = 0; i < 15000; ++i) {
      Rng rng = Rng::for_case(100, pi, static_cast<std::uint64_t>(i));
      Args a{};
      kPredicates[pi].make(rng, Fam::random, a);
      compare(f, kPredicates[pi], a);
      ++calls;
    }
  SL_EXPECT_NO_FAILURES(f);
  // Random inputs are what the static filter is for: it should decide nearly all of them.
  const double rate = static_cast<double>(stats.expansion() + stats.gmp()) / calls;
  std::cout << "[ measured ] filtered fallback rate on random inputs: " << rate << std::endl;
  EXPECT_LT(rate, 0.01);
}

TEST(Filtered, DegenerateAndNearDegenerateMatchExact) {
  Failures f;
  const StatsDelta stats;
  for (std::size_t pi = 0; pi < kPredicates.size(); ++pi) {
    for (const Fam fam : {Fam::degenerate, Fam::near_degenerate, Fam::full_mantissa}) {
      SignCounts counts;
      for (int i = 0; i < 6000; ++i) {
        Rng rng = Rng::for_case(101, pi * 8 + static_cast<int>(fam), static_cast<std::uint64_t>(i));
        Args a{};
        kPredicates[pi].make(rng, fam, a);
        compare(f, kPredicates[pi], a, &counts);
        if (fam == Fam::degenerate && pi < 2)  // the generator's collinear / coplanar points
          f.equal(kPredicates[pi].filtered(a), Sign::zero, [&] { return show_args(kPredicates[pi], a); });
      }
      if (fam == Fam::degenerate) {
        EXPECT_GT(counts.zero, pi < 2 ? 5999 : 1500) << kPredicates[pi].name << " " << name(fam);
      }
      if (fam == Fam::near_degenerate) {
        EXPECT_GT(counts.pos + counts.neg, 3000) << kPredicates[pi].name << " " << name(fam);
      }
    }
  }
  SL_EXPECT_NO_FAILURES(f);
  // All of these lie inside the expansions' certified range: the stack path decided them.
  EXPECT_GT(stats.expansion(), 50000u);
  EXPECT_EQ(stats.gmp(), 0u);
}

// Every binary magnitude from the smallest subnormal to the largest double, every family:
// below 2^-537 (2D) or 2^-358 (3D) ulps, and above 2^498 / 2^331, the expansions are out of
// range and GMP decides; near 2^1023 the naive differences and products overflow to inf.
TEST(Filtered, EveryMagnitudeMatchesExact) {
  Failures f;
  const StatsDelta stats;
  for (int target = -1074; target <= 1023; ++target)
    for (std::size_t pi = 0; pi < kPredicates.size(); ++pi)
      for (const Fam fam : kFams) {
        Rng rng = Rng::for_case(102, pi * 8 + static_cast<int>(fam), static_cast<std::uint64_t>(target + 2000));
        Args a{};
        kPredicates[pi].make(rng, fam, a);
        if (!kPredicates[pi].rescale(a, target, rng)) continue;
        compare(f, kPredicates[pi], a);
      }
  SL_EXPECT_NO_FAILURES(f);
  EXPECT_GT(f.checked, 50000u);
  EXPECT_GT(stats.expansion(), 1000u);
  EXPECT_GT(stats.gmp(), 1000u);
}

// Coordinates drawn independently from zero, subnormals, the smallest normals, moderate and
// huge magnitudes: the filter's underflow guard and its overflow behaviour meet here.
TEST(Filtered, SubnormalAndMixedMagnitudesMatchExact) {
  Failures f;
  Rng rng(103);
  auto coordinate = [&]() -> double {
    switch (rng.uniform_int(0, 7)) {
      case 0: return 0.0;
      case 1:
      case 2: return std::ldexp(static_cast<double>(rng.uniform_int(-(1ll << 52), 1ll << 52)), -1074);  // subnormal
      case 3: return std::ldexp(static_cast<double>(rng.uniform_int(-64, 64)), -1074);  // tiny subnormal
      case 4: return full_mantissa(rng, static_cast<int>(rng.uniform_int(-1022, -960)));  // smallest normals
      case 5: return full_mantissa(rng, static_cast<int>(rng.uniform_int(-60, 60)));
      case 6: return full_mantissa(rng, static_cast<int>(rng.uniform_int(-560, -480)));  // products near 2^-1074
      default: return full_mantissa(rng, static_cast<int>(rng.uniform_int(900, 1023)));
    }
  };
  const StatsDelta stats;
  for (const auto& p : kPredicates)
    for (int i = 0; i < 10000; ++i) {
      Args a{};
      for (int j = 0; j < p.arity; ++j) a[j] = coordinate();
      // A third of the cases reuse coordinates between points, so that differences cancel.
      if (i % 3 == 0)
        for (int j = p.arity / 2; j < p.arity; ++j) a[j] = rng.coin() ? a[j - p.arity / 2] : a[j];
      compare(f, p, a);
    }
  SL_EXPECT_NO_FAILURES(f);
  EXPECT_GT(stats.gmp(), 0u);
}

// Integer points scaled into the subnormal range (exactly): collinear and coplanar sets stay
// exactly degenerate and near ones stay nonzero. Naive double loses every product there.
TEST(Filtered, SubnormalGridIsExact) {
  Failures f;
  Rng rng(104);
  int naive_wrong = 0, zeros = 0;
  for (int i = 0; i < 20000; ++i) {
    long long g[6];
    for (auto& c : g) c = rng.uniform_int(-(1 << 20), 1 << 20);
    if (i % 2 == 0) {  // r = p + t (q - p), possibly nudged by one unit
      const long long t = rng.uniform_int(-4, 4);
      g[4] = g[0] + t * (g[2] - g[0]) + rng.uniform_int(-1, 1);
      g[5] = g[1] + t * (g[3] - g[1]);
    }
    const long long det = (g[2] - g[0]) * (g[5] - g[1]) - (g[3] - g[1]) * (g[4] - g[0]);
    Args a{};
    for (int j = 0; j < 6; ++j) a[j] = std::ldexp(static_cast<double>(g[j]), -1074);
    const Sign want = sign_of_int(det);
    zeros += want == Sign::zero;
    f.equal(kPredicates[0].filtered(a), want, [&] { return show_args(kPredicates[0], a); });
    naive_wrong += kPredicates[0].naive(a) != want;
  }
  SL_EXPECT_NO_FAILURES(f);
  EXPECT_GT(zeros, 1000);
  std::cout << "[ measured ] naive double wrong on subnormal grid orient2d: " << naive_wrong << " of 20000" << std::endl;
  EXPECT_GT(naive_wrong, 1000);
}

// Near DBL_MAX: differences and products overflow to inf in double; the filter must notice
// (inf and NaN certify nothing), fall back and still be exact, never throw.
TEST(Filtered, OverflowRegionMatchesExact) {
  Failures f;
  const StatsDelta stats;
  Rng rng(105);
  const double big[] = {1.7e308, -1.7e308, 1.6e308, std::numeric_limits<double>::max(),
                        -std::numeric_limits<double>::max(), 0x1p1023, -0x1p1023, 0.0, 1.0, 1e300};
  int naive_throws = 0;
  for (const auto& p : kPredicates)
    for (int i = 0; i < 5000; ++i) {
      Args a{};
      for (int j = 0; j < p.arity; ++j)
        a[j] = rng.coin() ? big[rng.uniform_int(0, 9)] : full_mantissa(rng, static_cast<int>(rng.uniform_int(1015, 1023)));
      if (i % 4 == 0) {  // degenerate: a float-grid case scaled (exactly) up to 2^1023
        p.make(rng, i % 8 == 0 ? Fam::degenerate : Fam::near_degenerate, a);
        p.rescale(a, 1023, rng);
      }
      compare(f, p, a);
      try {
        (void)p.naive(a);
      } catch (const sightline::Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::non_finite_result);
        ++naive_throws;
      }
    }
  SL_EXPECT_NO_FAILURES(f);
  EXPECT_GT(stats.gmp(), 1000u);
  std::cout << "[ measured ] naive double overflowed to NaN in " << naive_throws << " of " << f.checked << " cases"
            << std::endl;
  EXPECT_GT(naive_throws, 100);
}

// The counters: near-degenerate unit-scale input goes to the stack expansions, and input
// spanning 1e-300 .. 1e300 (outside their range) goes to GMP; both give the exact sign.
TEST(Filtered, StatsShowTheExpansionAndTheGmpPaths) {
  {
    const StatsDelta s;
    // Exactly collinear: no filter can certify zero.
    EXPECT_EQ(filtered::orient2d(0.5, 0.5, 12, 12, 24, 24), Sign::zero);
    EXPECT_EQ(filtered::orient2d(0.5, 0.5 + 0x1p-53, 12, 12, 24, 24), Sign::positive);
    EXPECT_EQ(filtered::orient3d(0, 0, 0, 1, 0, 0, 0, 1, 0, 0.25, 0.5, 0x1p-60), Sign::positive);
    EXPECT_EQ(filtered::orient3d(0, 0, 0, 1, 0, 0, 0, 1, 0, 0.25, 0.5, 0), Sign::zero);
    // The two exact zeros (and the 2^-53 nudge, which rounds away in double) fall back;
    // all inside the expansions' range.
    EXPECT_GE(s.expansion(), 3u);
    EXPECT_EQ(s.gmp(), 0u);
  }
  {
    const StatsDelta s;
    const double H = 1e300, T = 1e-300;
    // (T, T), (H, H), (2H, 2H) are on y = x; moving the last point up by one ulp makes it
    // turn counter-clockwise.
    EXPECT_EQ(filtered::orient2d(T, T, H, H, 2 * H, 2 * H), Sign::zero);
    EXPECT_EQ(filtered::orient2d(T, T, H, H, 2 * H, std::nextafter(2 * H, kInf)), Sign::positive);
    EXPECT_EQ(filtered::orient2d(T, T, H, H, 2 * H, std::nextafter(2 * H, 0.0)), Sign::negative);
    EXPECT_EQ(filtered::orient3d(T, T, T, H, T, T, T, H, T, H, H, 0), Sign::negative);
    EXPECT_EQ(filtered::dot2(H, T, -T, H), Sign::zero);
    EXPECT_EQ(filtered::compare_squared_distance2(T, T, H, T, T, H), Sign::zero);
    EXPECT_GE(s.gmp(), 4u);
  }
}

// NaN and infinities, in every argument position of every filtered predicate, are rejected
// with ErrorCode::non_finite, both through FilteredKernel and called directly.
TEST(Filtered, NonFiniteInputsThrow) {
  Rng rng(106);
  int checked = 0;
  for (const auto& p : kPredicates)
    for (const double bad : {kNaN, kInf, -kInf})
      for (int pos = 0; pos < p.arity; ++pos)
        for (int base = 0; base < 3; ++base) {
          Args a{};
          if (base == 1) p.make(rng, Fam::random, a);
          if (base == 2) p.make(rng, Fam::degenerate, a);
          a[pos] = bad;
          SL_EXPECT_ERROR(ErrorCode::non_finite, p.filtered(a));
          ++checked;
        }
  EXPECT_GT(checked, 400);
  SL_EXPECT_ERROR(ErrorCode::non_finite, filtered::orient2d(NAN, 0, 1, 0, 0, 1));
  SL_EXPECT_ERROR(ErrorCode::non_finite, filtered::orient2d(0, 0, 1, 0, 0, INFINITY));
  SL_EXPECT_ERROR(ErrorCode::non_finite, filtered::orient2d(0, 0, 0, 0, 0, -INFINITY));
  SL_EXPECT_ERROR(ErrorCode::non_finite, filtered::orient3d(0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, NAN));
  SL_EXPECT_ERROR(ErrorCode::non_finite, filtered::orient3d(INFINITY, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1));
  SL_EXPECT_ERROR(ErrorCode::non_finite, filtered::dot2(INFINITY, 0, 1, 0));
  SL_EXPECT_ERROR(ErrorCode::non_finite, filtered::dot3(1, 1, 1, 1, 1, NAN));
  SL_EXPECT_ERROR(ErrorCode::non_finite, filtered::plane_side(0, 0, 1, INFINITY, 1, 1, 1));
  SL_EXPECT_ERROR(ErrorCode::non_finite, filtered::plane_side(0, 0, 1, -1, 1, NAN, 5));
  SL_EXPECT_ERROR(ErrorCode::non_finite, filtered::compare_squared_distance2(0, 0, INFINITY, 0, 1, 1));
  SL_EXPECT_ERROR(ErrorCode::non_finite, filtered::compare_squared_distance3(0, 0, 0, 1, 1, 1, 2, 2, -INFINITY));
  SL_EXPECT_ERROR(ErrorCode::non_finite, fk.number(NAN));
  SL_EXPECT_ERROR(ErrorCode::non_finite, fk.number(INFINITY));
}

// The Kettner et al. grid (q = (12, 12), r = (24, 24), p = (0.5 + X 2^-53, 0.5 + Y 2^-53)),
// scaled exactly by 2^k into the subnormal range and towards overflow: the exact answer is
// still the sign of Y - X in every cell, and the filter must find it.
TEST(Filtered, ScaledKettnerGridIsExact) {
  Failures f;
  for (const int k : {-1021, -700, -540, 0, 450, 499, 700, 990}) {
    const StatsDelta s;
    const double qx = std::ldexp(12.0, k), rx = std::ldexp(24.0, k);
    for (int y = 0; y < 256; ++y)
      for (int x = 0; x < 256; ++x) {
        const double px = std::ldexp(0.5 + x * 0x1p-53, k), py = std::ldexp(0.5 + y * 0x1p-53, k);
        ASSERT_EQ(std::ldexp(px, -k), 0.5 + x * 0x1p-53) << "scaling by 2^" << k << " is not exact";
        f.equal(filtered::orient2d(px, py, qx, qx, rx, rx), sign_of_int(y - x),
                [&] { return "k=" + std::to_string(k) + " X=" + std::to_string(x) + " Y=" + std::to_string(y); });
      }
    std::cout << "[ measured ] Kettner grid scaled by 2^" << k << ": " << s.expansion() << " expansion and " << s.gmp()
              << " GMP fallbacks of 65536" << std::endl;
    EXPECT_GE(s.expansion() + s.gmp(), 256u);
  }
  SL_EXPECT_NO_FAILURES(f);
}

// At the edges of the expansions' certified range (2D: |x| < 2^499, ulps >= 2^-537; 3D:
// |x| < 2^332, ulps >= 2^-358) the answer is exact on both sides, and the documented path
// decides: the expansions inside, GMP outside.
TEST(Filtered, CertifiedRangeEdges) {
  Failures f;
  Rng rng(107);
  struct Edge {
    int predicate;   // index in kPredicates
    int top;         // largest exponent still inside
    int low_ulp;     // smallest ulp exponent still inside
  };
  for (const Edge e : {Edge{0, 498, -537}, Edge{1, 331, -358}}) {
    const auto& p = kPredicates[e.predicate];
    for (int i = 0; i < 2000; ++i) {
      for (const int top : {e.top - 1, e.top, e.top + 1, e.top + 2}) {
        Args a{};
        p.make(rng, Fam::full_mantissa, a);
        rescale_block(a, 0, p.arity, top);
        const StatsDelta s;
        compare(f, p, a);
        if (s.expansion() + s.gmp() == 1) {
          if (top <= e.top) f.check(s.expansion() == 1, [&] { return "expected expansions: " + show_args(p, a); });
          else f.check(s.gmp() == 1, [&] { return "expected GMP: " + show_args(p, a); });
        }
      }
      // Lower edge: every coordinate in [1, 2) 2^(low_ulp + 52 + shift), so that its ulp is
      // 2^(low_ulp + shift), by the affine map x -> 1.25 + x / 8 of a nearly degenerate case.
      for (const int shift : {0, -1}) {
        Args a{};
        p.make(rng, Fam::full_mantissa, a);
        for (int j = 0; j < p.arity; ++j) a[j] = std::ldexp(1.25 + a[j] * 0.125, e.low_ulp + 52 + shift);
        const StatsDelta s;
        compare(f, p, a);
        if (s.expansion() + s.gmp() == 1) {
          if (shift == 0) f.check(s.expansion() == 1, [&] { return "expected expansions: " + show_args(p, a); });
          else f.check(s.gmp() == 1, [&] { return "expected GMP: " + show_args(p, a); });
        }
      }
    }
  }
  SL_EXPECT_NO_FAILURES(f);
}

}  // namespace
}  // namespace sltest
