#include "coverage_tables.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numeric>
#include <string>
#include <vector>

#include <sightline/fuzz/rng.hpp>
#include <sightline/geom/coverage/abuffer.hpp>
#include <sightline/geom/coverage/alpha_to_coverage.hpp>
#include <sightline/geom/coverage/composite.hpp>
#include <sightline/geom/coverage/csaa.hpp>
#include <sightline/geom/coverage/pixel_coverage.hpp>
#include <sightline/geom/coverage/sample_coverage.hpp>
#include <sightline/geom/kernel/kernels.hpp>

namespace sightline {
namespace {

using Q = mpq_class;
using P = Point2<Q>;
using Poly = std::vector<P>;
const ExactKernel kExact{};
const P kPixel{0, 0};

std::string fmt(double v, const char* f = "%.4f") {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// Error statistics of a list of signed errors (estimate − exact), in pixel areas.
struct Errors {
  std::vector<double> e;
  void add(const Q& estimate, const Q& exact) { e.push_back(Q(estimate - exact).get_d()); }
  std::string row() const {
    std::vector<double> a;
    for (double x : e) a.push_back(std::fabs(x));
    std::sort(a.begin(), a.end());
    const double n = static_cast<double>(a.size());
    double mean = 0, bias = 0, sq = 0, over = 0;
    for (double x : e) bias += x;
    for (double x : a) mean += x, sq += x * x, over += x > 1.0 / 16;
    auto q = [&](double p) { return a.empty() ? 0.0 : a[std::min(a.size() - 1, static_cast<std::size_t>(p * n))]; };
    return fmt(bias / n, "%+.4f") + " | " + fmt(mean / n) + " | " + fmt(std::sqrt(sq / n)) + " | " + fmt(q(0.5)) + " | " + fmt(q(0.9)) + " | " +
           fmt(q(0.99)) + " | " + fmt(a.empty() ? 0 : a.back()) + " | " + fmt(100 * over / n, "%.1f") + " %";
  }
};
const std::string kErrorColumns = " mean error | mean abs | RMS | median abs | 90 % | 99 % | max abs | abs > 1/16 |";
const std::string kErrorRule = "---:|---:|---:|---:|---:|---:|---:|---:|";

Q exact_coverage(const Poly& p) { return pixel_coverage(kExact, p, kPixel).coverage; }

// The mask of a pattern of at most 32 samples as bits.
std::uint32_t mask_bits(const Poly& p, const SamplePattern& pattern) {
  const auto m = sample_coverage(kExact, p, kPixel, pattern).mask;
  if (m.size() > 32) throw Error(ErrorCode::internal, "mask_bits: more than 32 samples");
  std::uint32_t b = 0;
  for (std::size_t s = 0; s < m.size(); ++s) b |= m[s] ? (1u << s) : 0u;
  return b;
}

Q fraction(std::size_t covered, std::size_t n) {
  Q q(static_cast<long>(covered), static_cast<long>(n));
  q.canonicalize();
  return q;
}

struct SampledScheme {
  std::string name, model;
  SamplePattern pattern;
};

std::vector<SampledScheme> sampled_schemes() {
  namespace sp = sample_patterns;
  return {{"SSAA grid 2×2", "4 shaded samples, ordered grid", sp::grid(2)},
          {"SSAA grid 4×4", "16 shaded samples, ordered grid", sp::grid(4)},
          {"SSAA grid 16×16", "256 shaded samples, ordered grid", sp::grid(16)},
          {"SSAA rotated grid 4", "4 shaded samples, grid rotated by atan(1/2)", sp::rotated_grid(2)},
          {"SSAA rotated grid 16", "16 shaded samples, grid rotated by atan(1/4)", sp::rotated_grid(4)},
          {"MSAA 1 (no AA)", "the pixel centre", sp::standard(1)},
          {"MSAA 2", "standard D3D/Vulkan pattern, one shade per pixel", sp::standard(2)},
          {"MSAA 4", "standard pattern", sp::standard(4)},
          {"MSAA 8", "standard pattern", sp::standard(8)},
          {"MSAA 16", "standard pattern", sp::standard(16)},
          {"A-buffer", "Carpenter's 4×8 subpixel mask", sp::abuffer()},
          {"CSAA 16/4", "16 coverage samples (one polygon: as MSAA 16)", sp::standard(16)}};
}

// An edge through the pixel: the half-plane left of the line through q with direction
// angle theta, as a quad 8 pixels long (exact rationals of the double inputs).
Poly edge_polygon(double theta, double qx, double qy) {
  const double dx = std::cos(theta), dy = std::sin(theta), L = 8;
  return {{Q(qx - L * dx), Q(qy - L * dy)}, {Q(qx + L * dx), Q(qy + L * dy)}, {Q(qx + L * dx - L * dy), Q(qy + L * dy + L * dx)},
          {Q(qx - L * dx - L * dy), Q(qy - L * dy + L * dx)}};
}

// A fan of six triangles around a centre in the pixel (the conflation ops' "fan" family).
struct Fan {
  P centre;
  Poly ring;
  std::vector<Poly> triangles() const {
    std::vector<Poly> t;
    for (std::size_t i = 0; i < ring.size(); ++i) t.push_back({centre, ring[i], ring[(i + 1) % ring.size()]});
    return t;
  }
};
Fan random_fan(Rng& rng) {
  Fan f{{Q(rng.uniform(0, 1)), Q(rng.uniform(0, 1))}, {}};
  for (int i = 0; i < 6; ++i) {
    const double a = 6.283185307179586 * (i + rng.uniform(-0.4, 0.4)) / 6, r = rng.uniform(1.5, 4);
    f.ring.push_back({Q(0.5 + r * std::cos(a)), Q(0.5 + r * std::sin(a))});
  }
  return f;
}

std::string edges_table(const CoverageTableOptions& o) {
  const auto schemes = sampled_schemes();
  std::vector<Errors> all(schemes.size()), flat(schemes.size()), diagonal(schemes.size());
  Rng rng(o.seed);
  for (std::uint64_t i = 0; i < o.edges; ++i) {
    const double theta = 3.141592653589793 * (static_cast<double>(i) + rng.uniform(0, 1)) / static_cast<double>(o.edges) * 2;
    // One draw per statement (a call's argument order is unspecified), in the order GCC drew them.
    const double second = rng.uniform(0, 1), first = rng.uniform(0, 1);
    const Poly p = edge_polygon(theta, first, second);
    const Q exact = exact_coverage(p);
    const double slope_deg = std::fmod(theta * 180 / 3.141592653589793, 90.0);
    const bool near_axis = slope_deg < 3 || slope_deg > 87, near_diag = std::fabs(slope_deg - 45) < 3;
    for (std::size_t s = 0; s < schemes.size(); ++s) {
      const Q est = fraction(sample_coverage(kExact, p, kPixel, schemes[s].pattern).covered, schemes[s].pattern.size());
      all[s].add(est, exact);
      if (near_axis) flat[s].add(est, exact);
      if (near_diag) diagonal[s].add(est, exact);
    }
  }
  std::string t = "### Edges of every slope\n\n" + std::to_string(o.edges) +
                  " straight edges through the pixel, slopes uniform over the full turn, offsets uniform; the error is the scheme's coverage minus "
                  "the exact analytic coverage, in pixel areas.\n\n| scheme | samples |" +
                  kErrorColumns + "\n|---|---:|" + kErrorRule + "\n";
  for (std::size_t s = 0; s < schemes.size(); ++s)
    t += "| " + schemes[s].name + " | " + std::to_string(schemes[s].pattern.size()) + " | " + all[s].row() + " |\n";
  t += "\nWithin 3° of an axis (" + std::to_string(flat[0].e.size()) + " edges) and of a diagonal (" + std::to_string(diagonal[0].e.size()) +
       " edges): max abs error\n\n| scheme | near an axis | near a diagonal |\n|---|---:|---:|\n";
  auto max_abs = [](const Errors& e) {
    double m = 0;
    for (double x : e.e) m = std::max(m, std::fabs(x));
    return m;
  };
  for (std::size_t s = 0; s < schemes.size(); ++s)
    t += "| " + schemes[s].name + " | " + fmt(max_abs(flat[s])) + " | " + fmt(max_abs(diagonal[s])) + " |\n";
  return t;
}

std::string fans_table(const CoverageTableOptions& o) {
  struct Row {
    std::string name;
    Errors error;
    std::uint64_t conflated = 0, pixels = 0;
  };
  namespace sp = sample_patterns;
  const SamplePattern m4 = sp::standard(4), m16 = sp::standard(16), g16 = sp::grid(4), ab = sp::abuffer();
  std::vector<Row> rows{{"analytic coverage + OVER (cairo, librsvg)", {}}, {"exact analytic union (per-region area)", {}}, {"SSAA grid 4×4", {}},
                        {"MSAA 4", {}}, {"MSAA 16", {}}, {"A-buffer", {}}, {"CSAA 16/4", {}}};
  Rng rng(o.seed + 1);
  std::uint64_t csaa_evictions = 0, csaa_dropped = 0;
  for (std::uint64_t i = 0; i < o.fans; ++i) {
    const Fan f = random_fan(rng);
    const auto tri = f.triangles();
    const Q exact = exact_coverage(f.ring);
    std::vector<Q> a;
    Q sum = 0;
    for (const auto& t : tri) a.push_back(exact_coverage(t)), sum += a.back();
    auto record = [&](Row& r, const Q& got, const Q& union_by_scheme) {
      r.error.add(got, exact);
      ++r.pixels;
      r.conflated += got < union_by_scheme;
    };
    record(rows[0], composite_over(kExact, a).alpha, exact);
    record(rows[1], sum, exact);
    auto sampled = [&](Row& r, const SamplePattern& p) {
      std::uint32_t all = 0;
      for (const auto& t : tri) all |= mask_bits(t, p);
      record(r, fraction(std::popcount(all), p.size()), fraction(std::popcount(mask_bits(f.ring, p)), p.size()));
    };
    sampled(rows[2], g16);
    sampled(rows[3], m4);
    sampled(rows[4], m16);
    {
      std::vector<AbufferFragment<Q>> frags;
      for (const auto& t : tri) frags.push_back({mask_bits(t, ab), Q(1)});
      record(rows[5], abuffer_resolve(kExact, frags).coverage, fraction(std::popcount(mask_bits(f.ring, ab)), 32));
    }
    std::vector<std::uint16_t> m;
    for (const auto& t : tri) m.push_back(static_cast<std::uint16_t>(mask_bits(t, m16)));
    const auto px = csaa_resolve(m);
    csaa_evictions += px.evictions, csaa_dropped += px.dropped;
    record(rows[6], fraction(std::popcount(px.covered()), 16), fraction(std::popcount(mask_bits(f.ring, m16)), 16));
  }
  std::string t = "### Meshes: fans of six triangles sharing edges and a vertex\n\n" + std::to_string(o.fans) +
                  " fans, each six triangles around a vertex uniform in the pixel, their outer ring 1.5 to 4 pixels away (so the union covers the "
                  "pixel: exact coverage 1). Error: the scheme's coverage of the fan minus the exact coverage of the union. Conflation: the fan "
                  "resolves to less coverage than the same scheme gives the union polygon — background showing through the shared edges.\n\n"
                  "| scheme |" +
                  kErrorColumns + " conflation |\n|---|" + kErrorRule + "---:|\n";
  for (const auto& r : rows)
    t += "| " + r.name + " | " + r.error.row() + " | " + fmt(100.0 * static_cast<double>(r.conflated) / static_cast<double>(r.pixels), "%.1f") + " % |\n";
  t += "\nCSAA replaced a colour slot " + std::to_string(csaa_evictions) + " times and dropped a fragment " + std::to_string(csaa_dropped) +
       " times over the " + std::to_string(o.fans) + " pixels.\n";
  return t;
}

std::string exercise_table() {
  std::string t = "### Exercise 36.7, exactly\n\nTwo fragments of one colour that share an edge cut the pixel into coverages t and 1 − t; "
                  "composited with OVER the pixel's coverage is t + (1 − t)(1 − t) = 1 − t(1 − t), not 1. Computed by "
                  "`pixel_coverage` and `composite_over` under the exact kernel:\n\n| shared edge | fragment coverages | OVER | background leak |\n|---|---|---|---|\n";
  for (const auto& [num, den] : std::vector<std::pair<long, long>>{{1, 2}, {1, 3}, {1, 4}, {1, 8}}) {
    Q x(num, den);
    x.canonicalize();
    const Poly left{{0, 0}, {x, 0}, {x, 1}, {0, 1}}, right{{x, 0}, {1, 0}, {1, 1}, {x, 1}};
    const Q a = exact_coverage(left), b = exact_coverage(right);
    const Q alpha = composite_over(kExact, {a, b}).alpha;
    t += "| x = " + x.get_str() + " | " + a.get_str() + ", " + b.get_str() + " | " + alpha.get_str() + " | " + Q(1 - alpha).get_str() + " |\n";
  }
  const Poly below{{0, 0}, {1, 0}, {1, 1}}, above{{0, 0}, {1, 1}, {0, 1}};
  const Q alpha = composite_over(kExact, {exact_coverage(below), exact_coverage(above)}).alpha;
  t += "| the diagonal | 1/2, 1/2 | " + alpha.get_str() + " | " + Q(1 - alpha).get_str() + " |\n";
  return t;
}

std::string alpha_table(std::uint64_t seed) {
  const std::size_t n = 16;
  std::vector<std::size_t> fixed(n);
  std::iota(fixed.begin(), fixed.end(), 0);
  Rng rng(seed + 2);
  double corr_sum = 0, corr_max = 0, ind_sum = 0, ind_max = 0;
  int pairs = 0;
  std::string half;
  const int draws = 400;
  for (int i = 1; i <= 8; ++i)
    for (int j = 1; j <= 8; ++j) {
      const Q a = fraction(static_cast<std::size_t>(i), 8), b = fraction(static_cast<std::size_t>(j), 8);
      const Q over = composite_over(kExact, {a, b}).alpha;
      auto united = [&](const std::vector<std::size_t>& oa, const std::vector<std::size_t>& ob) {
        const auto ma = alpha_to_coverage(kExact, a, oa).mask, mb = alpha_to_coverage(kExact, b, ob).mask;
        std::size_t c = 0;
        for (std::size_t s = 0; s < n; ++s) c += ma[s] || mb[s];
        return fraction(c, n);
      };
      const double corr = Q(united(fixed, fixed) - over).get_d();
      double ind = 0;
      for (int d = 0; d < draws; ++d) {
        std::vector<std::size_t> oa = fixed, ob = fixed;
        for (std::size_t k = n - 1; k > 0; --k) {
          std::swap(oa[k], oa[static_cast<std::size_t>(rng.uniform_int(0, static_cast<std::int64_t>(k)))]);
          std::swap(ob[k], ob[static_cast<std::size_t>(rng.uniform_int(0, static_cast<std::int64_t>(k)))]);
        }
        ind += united(oa, ob).get_d();
      }
      const double ind_err = ind / draws - over.get_d();
      corr_sum += std::fabs(corr), corr_max = std::max(corr_max, std::fabs(corr));
      ind_sum += std::fabs(ind_err), ind_max = std::max(ind_max, std::fabs(ind_err));
      ++pairs;
      if (i == 4 && j == 4)
        half = "For a = b = 1/2: OVER gives " + over.get_str() + "; correlated masks give " + united(fixed, fixed).get_str() +
               "; independent masks give " + fmt(ind / draws, "%.3f") + " on average.\n";
    }
  return "### Alpha to coverage: correlated and independent masks\n\nTwo overlapping fragments of opacities a, b ∈ {1/8, …, 1} (" +
         std::to_string(pairs) +
         " pairs), each turned into a 16-sample mask of round(16 α) samples; the resolve is the union. Reference: OVER, a + b − ab. Correlated: "
         "both masks switch samples on in the same fixed order. Independent: a random order per fragment, averaged over " +
         std::to_string(draws) + " draws.\n\n| masks | mean abs error | max abs error |\n|---|---:|---:|\n| correlated | " + fmt(corr_sum / pairs) +
         " | " + fmt(corr_max) + " |\n| independent (mean of draws) | " + fmt(ind_sum / pairs) + " | " + fmt(ind_max) + " |\n\n" + half;
}

}  // namespace

std::string coverage_tables(const CoverageTableOptions& o) {
  return "Produced by `sightline coverage --edges " + std::to_string(o.edges) + " --fans " + std::to_string(o.fans) + " --seed " +
         std::to_string(o.seed) + "` (exact kernel).\n\n" + edges_table(o) + "\n" + fans_table(o) + "\n" + exercise_table() + "\n" +
         alpha_table(o.seed);
}

}  // namespace sightline
