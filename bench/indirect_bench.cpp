// Indirect predicates (predicates/indirect.hpp) against the two ways of answering the same
// question without them, measured in one run on the same inputs:
//   naive   construct the intersection point in double (rounded), then the naive double
//           predicate on it: fast, and wrong near degeneracy (the crack the issue is about);
//   gmp     construct the point as exact GMP rationals, then the predicate in rationals:
//           exact, the cost of the `exact` kernel's approach;
//   indirect  exact, on the defining input doubles.
// Predicates: orient2d(Ssi2, q, r), orient3d(a, b, c, Lpi3), orient3d(a, b, c, Tpi3).
// Inputs: `random` (uniform in [-1, 1]^d, full mantissas: the filter decides) and
// `degenerate` (zero by construction: an Ssi2 on the mirror line of a symmetric pair of
// lines, an Lpi3 / Tpi3 on the plane that cut it: the filter must fall back).
//
//   indirect_bench [Google Benchmark flags]
// prints, after the usual output, a markdown table: ns per call (best repetition) and the
// ratios indirect / naive and gmp / indirect. Recommended:
//   indirect_bench --benchmark_repetitions=5 --benchmark_min_time=0.05
//                  --benchmark_enable_random_interleaving=true   (one line)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <gmpxx.h>

#include <sightline/predicates/implicit_point.hpp>
#include <sightline/predicates/indirect.hpp>
#include <sightline/predicates/polynomials.hpp>

namespace {

using sightline::Sign;
using sightline::implicit::Lpi3;
using sightline::implicit::P2;
using sightline::implicit::P3;
using sightline::implicit::Ssi2;
using sightline::implicit::Tpi3;
namespace indirect = sightline::indirect;
namespace poly = sightline::poly;

constexpr std::size_t kCases = 1024;

struct Case2 {
  Ssi2 p;
  P2 q, r;
};
struct CaseL {
  P3 a, b, c;
  Lpi3 p;
};
struct CaseT {
  P3 a, b, c;
  Tpi3 p;
};

std::mt19937_64 g_rng{7};
double uni() { return std::uniform_real_distribution<double>(-1.0, 1.0)(g_rng); }
P2 p2() { return {uni(), uni()}; }
P3 p3() { return {uni(), uni(), uni()}; }

std::vector<Case2> make2(bool degenerate) {
  std::vector<Case2> v;
  while (v.size() < kCases) {
    if (degenerate) {
      const P2 a = p2(), b = p2();
      const double t = uni(), s = uni();
      v.push_back({{a, b, {a[1], a[0]}, {b[1], b[0]}}, {t, t}, {s, s}});
    } else {
      v.push_back({{p2(), p2(), p2(), p2()}, p2(), p2()});
    }
  }
  return v;
}
std::vector<CaseL> makeL(bool degenerate) {
  std::vector<CaseL> v;
  while (v.size() < kCases) {
    const Lpi3 l{p3(), p3(), p3(), p3(), p3()};
    if (degenerate) v.push_back({l.r, l.s, l.t, l});
    else v.push_back({p3(), p3(), p3(), l});
  }
  return v;
}
std::vector<CaseT> makeT(bool degenerate) {
  std::vector<CaseT> v;
  while (v.size() < kCases) {
    const Tpi3 t{{{{p3(), p3(), p3()}, {p3(), p3(), p3()}, {p3(), p3(), p3()}}}};
    if (degenerate) v.push_back({t.planes[1].p, t.planes[1].q, t.planes[1].r, t});
    else v.push_back({p3(), p3(), p3(), t});
  }
  return v;
}

// ---- naive double: the rounded point, then the naive predicate -------------------------
P2 naive_point(const Ssi2& s) {
  const double ux = s.b[0] - s.a[0], uy = s.b[1] - s.a[1], vx = s.d[0] - s.c[0], vy = s.d[1] - s.c[1];
  const double t = ((s.c[0] - s.a[0]) * vy - (s.c[1] - s.a[1]) * vx) / (ux * vy - uy * vx);
  return {s.a[0] + t * ux, s.a[1] + t * uy};
}
P3 cross(const P3& e, const P3& f) { return {e[1] * f[2] - e[2] * f[1], e[2] * f[0] - e[0] * f[2], e[0] * f[1] - e[1] * f[0]}; }
P3 diff(const P3& a, const P3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const P3& a, const P3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
P3 naive_point(const Lpi3& l) {
  const P3 n = cross(diff(l.s, l.r), diff(l.t, l.r)), u = diff(l.q, l.p);
  const double t = dot(n, diff(l.r, l.p)) / dot(n, u);
  return {l.p[0] + t * u[0], l.p[1] + t * u[1], l.p[2] + t * u[2]};
}
P3 naive_point(const Tpi3& t) {
  std::array<P3, 3> n;
  P3 d;
  for (int i = 0; i < 3; ++i) {
    const auto& pl = t.planes[i];
    n[i] = cross(diff(pl.q, pl.p), diff(pl.r, pl.p));
    d[i] = dot(n[i], pl.p);
  }
  const P3 c12 = cross(n[1], n[2]), c20 = cross(n[2], n[0]), c01 = cross(n[0], n[1]);
  const double w = dot(n[0], c12);
  return {(d[0] * c12[0] + d[1] * c20[0] + d[2] * c01[0]) / w, (d[0] * c12[1] + d[1] * c20[1] + d[2] * c01[1]) / w,
          (d[0] * c12[2] + d[1] * c20[2] + d[2] * c01[2]) / w};
}
Sign naive_orient2d(const P2& p, const P2& q, const P2& r) {
  return sightline::sign_of(poly::orient2d(p[0], p[1], q[0], q[1], r[0], r[1]));
}
Sign naive_orient3d(const P3& a, const P3& b, const P3& c, const P3& p) {
  return sightline::sign_of(poly::orient3d(a[0], a[1], a[2], b[0], b[1], b[2], c[0], c[1], c[2], p[0], p[1], p[2]));
}

// ---- exact rationals: the constructed point, then the predicate ------------------------
Sign sgnq(const mpq_class& v) { return v > 0 ? Sign::positive : (v < 0 ? Sign::negative : Sign::zero); }
Sign gmp_orient2d(const Case2& c) {
  const auto p = sightline::implicit::to_rational(c.p);
  return sgnq(poly::orient2d(p[0], p[1], mpq_class(c.q[0]), mpq_class(c.q[1]), mpq_class(c.r[0]), mpq_class(c.r[1])));
}
template <class C>
Sign gmp_orient3d(const C& c) {
  const auto p = sightline::implicit::to_rational(c.p);
  auto q = [](double x) { return mpq_class(x); };
  return sgnq(poly::orient3d(q(c.a[0]), q(c.a[1]), q(c.a[2]), q(c.b[0]), q(c.b[1]), q(c.b[2]), q(c.c[0]), q(c.c[1]),
                             q(c.c[2]), p[0], p[1], p[2]));
}

struct Data {
  std::vector<Case2> s[2];
  std::vector<CaseL> l[2];
  std::vector<CaseT> t[2];
};
Data& data() {
  static Data d = [] {
    Data x;
    for (int k = 0; k < 2; ++k) {
      x.s[k] = make2(k == 1);
      x.l[k] = makeL(k == 1);
      x.t[k] = makeT(k == 1);
    }
    return x;
  }();
  return d;
}

template <class V, class F>
void run(benchmark::State& st, const V& cases, F f) {
  std::uint64_t fb0 = indirect::stats.expansion_fallbacks + indirect::stats.gmp_fallbacks;
  for (auto _ : st) {
    int acc = 0;
    for (const auto& c : cases) acc += sightline::to_int(f(c));
    benchmark::DoNotOptimize(acc);
  }
  const double fb = static_cast<double>(indirect::stats.expansion_fallbacks + indirect::stats.gmp_fallbacks - fb0);
  st.counters["fallbacks/call"] = fb / (static_cast<double>(st.iterations()) * static_cast<double>(cases.size()));
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations() * cases.size()));
}

const char* kFam[2] = {"random", "degenerate"};

void register_all() {
  for (int k = 0; k < 2; ++k) {
    const std::string f = kFam[k];
    benchmark::RegisterBenchmark(("orient2d_ssi/indirect/" + f).c_str(), [k](benchmark::State& st) {
      run(st, data().s[k], [](const Case2& c) { return indirect::orient2d(c.p, c.q, c.r); });
    });
    benchmark::RegisterBenchmark(("orient2d_ssi/naive/" + f).c_str(), [k](benchmark::State& st) {
      run(st, data().s[k], [](const Case2& c) { return naive_orient2d(naive_point(c.p), c.q, c.r); });
    });
    benchmark::RegisterBenchmark(("orient2d_ssi/gmp/" + f).c_str(),
                                 [k](benchmark::State& st) { run(st, data().s[k], gmp_orient2d); });
    benchmark::RegisterBenchmark(("orient3d_lpi/indirect/" + f).c_str(), [k](benchmark::State& st) {
      run(st, data().l[k], [](const CaseL& c) { return indirect::orient3d(c.a, c.b, c.c, c.p); });
    });
    benchmark::RegisterBenchmark(("orient3d_lpi/naive/" + f).c_str(), [k](benchmark::State& st) {
      run(st, data().l[k], [](const CaseL& c) { return naive_orient3d(c.a, c.b, c.c, naive_point(c.p)); });
    });
    benchmark::RegisterBenchmark(("orient3d_lpi/gmp/" + f).c_str(),
                                 [k](benchmark::State& st) { run(st, data().l[k], gmp_orient3d<CaseL>); });
    benchmark::RegisterBenchmark(("orient3d_tpi/indirect/" + f).c_str(), [k](benchmark::State& st) {
      run(st, data().t[k], [](const CaseT& c) { return indirect::orient3d(c.a, c.b, c.c, c.p); });
    });
    benchmark::RegisterBenchmark(("orient3d_tpi/naive/" + f).c_str(), [k](benchmark::State& st) {
      run(st, data().t[k], [](const CaseT& c) { return naive_orient3d(c.a, c.b, c.c, naive_point(c.p)); });
    });
    benchmark::RegisterBenchmark(("orient3d_tpi/gmp/" + f).c_str(),
                                 [k](benchmark::State& st) { run(st, data().t[k], gmp_orient3d<CaseT>); });
  }
}

class TableReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.run_type != Run::RT_Iteration || r.error_occurred) continue;
      const double ns = r.GetAdjustedCPUTime() * (1e9 / benchmark::GetTimeUnitMultiplier(r.time_unit)) /
                        static_cast<double>(kCases);
      auto& best = best_ns[r.run_name.function_name];
      best = best == 0.0 ? ns : std::min(best, ns);
    }
  }
  std::map<std::string, double> best_ns;
};

}  // namespace

int main(int argc, char** argv) {
  register_all();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  TableReporter rep;
  benchmark::RunSpecifiedBenchmarks(&rep);
  benchmark::Shutdown();
  std::printf("\n| predicate | inputs | naive ns | indirect ns | gmp ns | indirect / naive | gmp / indirect |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|\n");
  for (const char* pred : {"orient2d_ssi", "orient3d_lpi", "orient3d_tpi"}) {
    for (const char* fam : kFam) {
      auto get = [&](const char* m) {
        const auto it = rep.best_ns.find(std::string(pred) + "/" + m + "/" + fam);
        return it == rep.best_ns.end() ? 0.0 : it->second;
      };
      const double n = get("naive"), i = get("indirect"), g = get("gmp");
      if (n == 0.0 || i == 0.0 || g == 0.0) continue;
      std::printf("| %s | %s | %.1f | %.1f | %.0f | %.2f | %.0f |\n", pred, fam, n, i, g, i / n, g / i);
    }
  }
  return 0;
}
