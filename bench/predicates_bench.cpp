// orient2d and orient3d in every kernel, side by side with CGAL, on the same inputs.
//
// Input sets (generated once, up front, 2^16 cases each by default; every kernel gets the
// same coordinates, converted to its number type before timing starts):
//   random           gen::Family::random: the filter always decides;
//   degenerate       gen::Family::degenerate (exactly collinear / coplanar): the filter can
//                    never decide, every call takes the exact fallback;
//   near-degenerate  gen::Family::near_degenerate (one coordinate moved by 1-4 float ulps):
//                    shown for information, the filter decides most of them.
// The generators' random power-of-two scaling is switched off: scaled degenerate cases
// overflow float (2^±90 coordinates squared), naive float would then produce NaN and the
// float kernel answers with an exception instead of a sign.
//
// One benchmark iteration runs the predicate over the whole array and adds the signs into
// a sum that goes through benchmark::DoNotOptimize; the "per_call" counter is the time of
// one predicate call. CGAL is timed twice: through sightline's adapter (sightline points,
// converted to CGAL points inside every call) and natively, on pre-built CGAL::Epick /
// CGAL::Epeck point arrays, so that CGAL is measured fairly.
//
// With --sightline_table the program prints, after the usual output, markdown tables of
// each kernel's best time per call over the repetitions and its ratio to naive double on the same inputs,
// plus how often each kernel's sign was wrong and how often the filter fell back.
// Extra flags: --sightline_cases_log2=N (default 16), --sightline_markdown=FILE (also write
// the tables there), --sightline_median (tabulate the median repetition instead of the best).
// Everything else goes to Google Benchmark.
#include <benchmark/benchmark.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <sightline/fuzz/generators.hpp>
#include <sightline/fuzz/rng.hpp>
#include <sightline/geom/kernel/cgal.hpp>
#include <sightline/geom/kernel/kernels.hpp>
#include <sightline/predicates/filtered.hpp>

namespace {

using namespace sightline;

#ifndef SIGHTLINE_BENCH_BUILD_TYPE
#define SIGHTLINE_BENCH_BUILD_TYPE "?"
#endif
#ifndef SIGHTLINE_BENCH_CXX_FLAGS
#define SIGHTLINE_BENCH_CXX_FLAGS "?"
#endif

constexpr std::uint64_t kSeed = 20240601;

template <class FT>
struct Case2 {
  Point2<FT> p, q, r;
};
template <class FT>
struct Case3 {
  Point3<FT> p, q, r, s;
};
struct CgalCase2Epick {
  CGAL::Epick::Point_2 p, q, r;
};
struct CgalCase3Epick {
  CGAL::Epick::Point_3 p, q, r, s;
};
struct CgalCase2Epeck {
  CGAL::Epeck::Point_2 p, q, r;
};
struct CgalCase3Epeck {
  CGAL::Epeck::Point_3 p, q, r, s;
};

const std::array<gen::Family, 3> kFamilies = {gen::Family::random, gen::Family::degenerate,
                                              gen::Family::near_degenerate};

// The double-coordinate inputs every kernel starts from.
struct Inputs {
  std::vector<Case2<double>> c2;
  std::vector<Case3<double>> c3;
};

Inputs make_inputs(gen::Family family, std::size_t n) {
  Inputs in;
  in.c2.reserve(n);
  in.c3.reserve(n);
  const auto stream = static_cast<std::uint64_t>(family);
  for (std::size_t i = 0; i < n; ++i) {
    Rng rng = Rng::for_case(kSeed, 2 * stream, i);
    const auto a = gen::points2(rng, family, /*scaled=*/false);
    in.c2.push_back({a[0], a[1], a[2]});
    Rng rng3 = Rng::for_case(kSeed, 2 * stream + 1, i);
    const auto b = gen::points3(rng3, family, /*scaled=*/false);
    in.c3.push_back({b[0], b[1], b[2], b[3]});
  }
  return in;
}

template <class K>
std::vector<Case2<typename K::FT>> convert2(const K& k, const std::vector<Case2<double>>& in) {
  std::vector<Case2<typename K::FT>> out;
  out.reserve(in.size());
  auto pt = [&](const Point2<double>& p) { return Point2<typename K::FT>{k.number(p.x), k.number(p.y)}; };
  for (const auto& c : in) out.push_back({pt(c.p), pt(c.q), pt(c.r)});
  return out;
}

template <class K>
std::vector<Case3<typename K::FT>> convert3(const K& k, const std::vector<Case3<double>>& in) {
  std::vector<Case3<typename K::FT>> out;
  out.reserve(in.size());
  auto pt = [&](const Point3<double>& p) {
    return Point3<typename K::FT>{k.number(p.x), k.number(p.y), k.number(p.z)};
  };
  for (const auto& c : in) out.push_back({pt(c.p), pt(c.q), pt(c.r), pt(c.s)});
  return out;
}

template <class CK, class Out>
std::vector<Out> cgal2(const std::vector<Case2<double>>& in) {
  std::vector<Out> out;
  out.reserve(in.size());
  auto pt = [](const Point2<double>& p) { return typename CK::Point_2(p.x, p.y); };
  for (const auto& c : in) out.push_back({pt(c.p), pt(c.q), pt(c.r)});
  return out;
}

template <class CK, class Out>
std::vector<Out> cgal3(const std::vector<Case3<double>>& in) {
  std::vector<Out> out;
  out.reserve(in.size());
  auto pt = [](const Point3<double>& p) { return typename CK::Point_3(p.x, p.y, p.z); };
  for (const auto& c : in) out.push_back({pt(c.p), pt(c.q), pt(c.r), pt(c.s)});
  return out;
}

// The timed loop: one iteration = one pass over every case; signs summed, sum kept alive.
template <class Cases, class F>
void timed_loop(benchmark::State& state, const Cases& cases, F f) {
  for (auto _ : state) {
    long long sum = 0;
    for (const auto& c : cases) sum += f(c);
    benchmark::DoNotOptimize(sum);
  }
  state.counters["per_call"] = benchmark::Counter(static_cast<double>(cases.size()),
                                                  benchmark::Counter::kIsIterationInvariantRate |
                                                      benchmark::Counter::kInvert);
}

// ------------------------------------------------------------------------------------------
// Results collected for the table.

struct Meta {
  std::string predicate;  // orient2d, orient3d
  std::string family;     // random, degenerate, near-degenerate
  std::string kernel;     // row label
  std::size_t cases = 0;
};
std::map<std::string, Meta> g_meta;  // by benchmark name
// kernel row label -> (predicate/family -> wrong signs versus exact)
std::map<std::string, std::map<std::string, long long>> g_wrong;
std::map<std::string, double> g_fallback_rate;  // predicate/family -> filtered fallbacks / calls
std::vector<std::string> g_row_order;

const std::vector<std::string> kRows = {"double (naive)",       "float (naive)",        "filtered",
                                        "exact (GMP mpq)",      "mpfr:53",              "cgal-epick (adapter)",
                                        "cgal-epick (native)",  "cgal-epeck (adapter)", "cgal-epeck (native)",
                                        "double, branchless sign (reference)"};

// A reference point, not a kernel: the same naive double polynomial as DoubleKernel, with
// its sign taken without a data-dependent branch. On random inputs DoubleKernel's sign
// branch (naive_sign) is mispredicted half of the time, and that misprediction is most of
// its cost; this row shows what naive double costs without it.
template <class V>
int branchless_sign(V v) {
  if (v != v) [[unlikely]]
    throw Error(ErrorCode::non_finite_result, "the evaluation overflowed to NaN");
  return static_cast<int>(v > 0) - static_cast<int>(v < 0);
}

template <class Cases, class F>
void add(const std::string& predicate, gen::Family family, const std::string& kernel, const Cases* cases, F f) {
  const std::string name = predicate + "/" + std::string(gen::to_string(family)) + "/" + kernel;
  g_meta[name] = {predicate, std::string(gen::to_string(family)), kernel, cases->size()};
  benchmark::RegisterBenchmark(name.c_str(), [cases, f](benchmark::State& st) { timed_loop(st, *cases, f); })
      ->Unit(benchmark::kMicrosecond);
}

// Signs of every case, for the correctness summary (not timed).
template <class Cases, class F>
std::vector<int> signs_of(const Cases& cases, F f) {
  std::vector<int> s;
  s.reserve(cases.size());
  for (const auto& c : cases) s.push_back(f(c));
  return s;
}

long long mismatches(const std::vector<int>& a, const std::vector<int>& b) {
  long long n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) n += a[i] != b[i];
  return n;
}

// Every input set and its per-kernel conversions live for the whole program.
struct Prepared {
  gen::Family family;
  Inputs in;
  std::vector<Case2<float>> f2;
  std::vector<Case3<float>> f3;
  std::vector<Case2<mpq_class>> q2;
  std::vector<Case3<mpq_class>> q3;
  std::vector<Case2<MpfrNumber>> m2;
  std::vector<Case3<MpfrNumber>> m3;
  std::vector<Case2<CGAL::Epeck::FT>> e2;
  std::vector<Case3<CGAL::Epeck::FT>> e3;
  std::vector<CgalCase2Epick> ck2;
  std::vector<CgalCase3Epick> ck3;
  std::vector<CgalCase2Epeck> ce2;
  std::vector<CgalCase3Epeck> ce3;
};

std::vector<std::unique_ptr<Prepared>> g_sets;

void prepare_and_register(std::size_t n) {
  static const DoubleKernel dk;
  static const FloatKernel fk;
  static const FilteredKernel filk;
  static const ExactKernel ek;
  static const MpfrKernel mk(53);
  static const CgalEpickKernel cik;
  static const CgalEpeckKernel cek;

  for (const gen::Family fam : kFamilies) {
    auto ps = std::make_unique<Prepared>();
    Prepared& P = *ps;
    P.family = fam;
    P.in = make_inputs(fam, n);
    P.f2 = convert2(fk, P.in.c2);
    P.f3 = convert3(fk, P.in.c3);
    P.q2 = convert2(ek, P.in.c2);
    P.q3 = convert3(ek, P.in.c3);
    P.m2 = convert2(mk, P.in.c2);
    P.m3 = convert3(mk, P.in.c3);
    P.e2 = convert2(cek, P.in.c2);
    P.e3 = convert3(cek, P.in.c3);
    P.ck2 = cgal2<CGAL::Epick, CgalCase2Epick>(P.in.c2);
    P.ck3 = cgal3<CGAL::Epick, CgalCase3Epick>(P.in.c3);
    P.ce2 = cgal2<CGAL::Epeck, CgalCase2Epeck>(P.in.c2);
    P.ce3 = cgal3<CGAL::Epeck, CgalCase3Epeck>(P.in.c3);

    // The predicate calls, one per kernel. Each returns the sign as an int.
    auto d2 = [](const Case2<double>& c) { return to_int(dk.orient2d(c.p, c.q, c.r)); };
    auto d3 = [](const Case3<double>& c) { return to_int(dk.orient3d(c.p, c.q, c.r, c.s)); };
    auto b2 = [](const Case2<double>& c) {
      return branchless_sign(poly::orient2d(c.p.x, c.p.y, c.q.x, c.q.y, c.r.x, c.r.y));
    };
    auto b3 = [](const Case3<double>& c) {
      return branchless_sign(
          poly::orient3d(c.p.x, c.p.y, c.p.z, c.q.x, c.q.y, c.q.z, c.r.x, c.r.y, c.r.z, c.s.x, c.s.y, c.s.z));
    };
    auto fl2 = [](const Case2<float>& c) { return to_int(fk.orient2d(c.p, c.q, c.r)); };
    auto fl3 = [](const Case3<float>& c) { return to_int(fk.orient3d(c.p, c.q, c.r, c.s)); };
    auto fi2 = [](const Case2<double>& c) { return to_int(filk.orient2d(c.p, c.q, c.r)); };
    auto fi3 = [](const Case3<double>& c) { return to_int(filk.orient3d(c.p, c.q, c.r, c.s)); };
    auto ex2 = [](const Case2<mpq_class>& c) { return to_int(ek.orient2d(c.p, c.q, c.r)); };
    auto ex3 = [](const Case3<mpq_class>& c) { return to_int(ek.orient3d(c.p, c.q, c.r, c.s)); };
    auto mp2 = [](const Case2<MpfrNumber>& c) { return to_int(mk.orient2d(c.p, c.q, c.r)); };
    auto mp3 = [](const Case3<MpfrNumber>& c) { return to_int(mk.orient3d(c.p, c.q, c.r, c.s)); };
    auto ka2 = [](const Case2<double>& c) { return to_int(cik.orient2d(c.p, c.q, c.r)); };
    auto ka3 = [](const Case3<double>& c) { return to_int(cik.orient3d(c.p, c.q, c.r, c.s)); };
    auto kn2 = [](const CgalCase2Epick& c) { return static_cast<int>(CGAL::orientation(c.p, c.q, c.r)); };
    auto kn3 = [](const CgalCase3Epick& c) { return static_cast<int>(CGAL::orientation(c.p, c.q, c.r, c.s)); };
    auto ea2 = [](const Case2<CGAL::Epeck::FT>& c) { return to_int(cek.orient2d(c.p, c.q, c.r)); };
    auto ea3 = [](const Case3<CGAL::Epeck::FT>& c) { return to_int(cek.orient3d(c.p, c.q, c.r, c.s)); };
    auto en2 = [](const CgalCase2Epeck& c) { return static_cast<int>(CGAL::orientation(c.p, c.q, c.r)); };
    auto en3 = [](const CgalCase3Epeck& c) { return static_cast<int>(CGAL::orientation(c.p, c.q, c.r, c.s)); };

    // Correctness and filter statistics (not timed): every kernel against exact.
    const std::string fam_name(gen::to_string(fam));
    try {
      const auto x2 = signs_of(P.q2, ex2), x3 = signs_of(P.q3, ex3);
      auto record = [&](const std::string& row, long long w2, long long w3) {
        g_wrong[row]["orient2d/" + fam_name] = w2;
        g_wrong[row]["orient3d/" + fam_name] = w3;
      };
      record("double (naive)", mismatches(signs_of(P.in.c2, d2), x2), mismatches(signs_of(P.in.c3, d3), x3));
      record("float (naive)", mismatches(signs_of(P.f2, fl2), x2), mismatches(signs_of(P.f3, fl3), x3));
      filtered::stats = {};
      const long long w2 = mismatches(signs_of(P.in.c2, fi2), x2);
      g_fallback_rate["orient2d/" + fam_name] =
          double(filtered::stats.expansion_fallbacks + filtered::stats.gmp_fallbacks) / double(n);
      filtered::stats = {};
      const long long w3 = mismatches(signs_of(P.in.c3, fi3), x3);
      g_fallback_rate["orient3d/" + fam_name] =
          double(filtered::stats.expansion_fallbacks + filtered::stats.gmp_fallbacks) / double(n);
      record("filtered", w2, w3);
      record("exact (GMP mpq)", 0, 0);
      record("mpfr:53", mismatches(signs_of(P.m2, mp2), x2), mismatches(signs_of(P.m3, mp3), x3));
      record("cgal-epick (adapter)", mismatches(signs_of(P.in.c2, ka2), x2), mismatches(signs_of(P.in.c3, ka3), x3));
      record("cgal-epick (native)", mismatches(signs_of(P.ck2, kn2), x2), mismatches(signs_of(P.ck3, kn3), x3));
      record("cgal-epeck (adapter)", mismatches(signs_of(P.e2, ea2), x2), mismatches(signs_of(P.e3, ea3), x3));
      record("cgal-epeck (native)", mismatches(signs_of(P.ce2, en2), x2), mismatches(signs_of(P.ce3, en3), x3));
      record(kRows[9], mismatches(signs_of(P.in.c2, b2), x2), mismatches(signs_of(P.in.c3, b3), x3));
    } catch (const Error& e) {
      // A naive kernel overflowed to NaN: the timed loops would throw too. Say so and stop.
      std::fprintf(stderr, "input set %s: a kernel has no answer (%s); not benchmarking it\n", fam_name.c_str(),
                   e.what());
      std::exit(2);
    }

    // Registration: double first, so that the baseline is measured with everything else.
    for (const std::string pred : {"orient2d", "orient3d"}) {
      const bool two = pred == "orient2d";
      if (two) {
        add(pred, fam, kRows[0], &P.in.c2, d2);
        add(pred, fam, kRows[1], &P.f2, fl2);
        add(pred, fam, kRows[2], &P.in.c2, fi2);
        add(pred, fam, kRows[3], &P.q2, ex2);
        add(pred, fam, kRows[4], &P.m2, mp2);
        add(pred, fam, kRows[5], &P.in.c2, ka2);
        add(pred, fam, kRows[6], &P.ck2, kn2);
        add(pred, fam, kRows[7], &P.e2, ea2);
        add(pred, fam, kRows[8], &P.ce2, en2);
        add(pred, fam, kRows[9], &P.in.c2, b2);
      } else {
        add(pred, fam, kRows[0], &P.in.c3, d3);
        add(pred, fam, kRows[1], &P.f3, fl3);
        add(pred, fam, kRows[2], &P.in.c3, fi3);
        add(pred, fam, kRows[3], &P.q3, ex3);
        add(pred, fam, kRows[4], &P.m3, mp3);
        add(pred, fam, kRows[5], &P.in.c3, ka3);
        add(pred, fam, kRows[6], &P.ck3, kn3);
        add(pred, fam, kRows[7], &P.e3, ea3);
        add(pred, fam, kRows[8], &P.ce3, en3);
        add(pred, fam, kRows[9], &P.in.c3, b3);
      }
    }
    g_sets.push_back(std::move(ps));
  }
}

// ------------------------------------------------------------------------------------------
// A console reporter that also keeps every per-repetition CPU time, for the table.

class TableReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.run_type != Run::RT_Iteration || r.error_occurred) continue;
      const std::string name = r.run_name.function_name;
      const auto it = g_meta.find(name);
      if (it == g_meta.end()) continue;
      // Adjusted CPU time is per iteration, in r.time_unit; one iteration = `cases` calls.
      const double ns = r.GetAdjustedCPUTime() * (1e9 / benchmark::GetTimeUnitMultiplier(r.time_unit)) /
                        static_cast<double>(it->second.cases);
      samples[name].push_back(ns);
    }
  }
  std::map<std::string, std::vector<double>> samples;  // ns per call, one per repetition
};

// The statistic over repetitions: the minimum by default. On a shared machine noise only
// ever adds time (another process on the sibling hardware thread, a migration, a cold
// cache), and it comes in bursts that can double a fast kernel's time for a whole
// repetition; the best repetition of each kernel is the most reproducible estimate of its
// undisturbed cost, and the ratio of two minima the most reproducible ratio.
bool g_use_median = false;

double summary(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  if (!g_use_median) return v.front();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string fmt(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

std::string time_str(double ns) {
  if (ns < 9.995) return fmt("%.2f", ns);  // thresholds at the rounding points: no "10.00"
  if (ns < 99.95) return fmt("%.1f", ns);
  return fmt("%.0f", ns);
}

std::string ratio_str(double r) {
  if (r < 9.995) return fmt("%.2f×", r);
  if (r < 99.95) return fmt("%.1f×", r);
  return fmt("%.0f×", r);
}

std::string make_tables(const TableReporter& rep, std::size_t n, int repetitions) {
  std::ostringstream o;
  const std::vector<std::string> fams = {"random", "degenerate", "near-degenerate"};
  auto med = [&](const std::string& name) -> double {
    const auto it = rep.samples.find(name);
    return it == rep.samples.end() || it->second.empty() ? -1.0 : summary(it->second);
  };
  o << "Build: " << SIGHTLINE_BENCH_BUILD_TYPE << " (`" << SIGHTLINE_BENCH_CXX_FLAGS
    << " -ffp-contract=off`), compiler " << __VERSION__ << ", " << std::thread::hardware_concurrency()
    << " hardware threads. " << n << " cases per input set; CPU time per call, "
    << (g_use_median ? "median" : "best") << " of " << repetitions
    << " repetition(s); ratio = that time / double (naive)'s on the same inputs.\n\n";
  for (const std::string pred : {"orient2d", "orient3d"}) {
    o << "### " << pred << "\n\n";
    o << "| kernel |";
    for (const auto& f : fams) o << " " << f << " ns/call | " << f << " vs double |";
    o << "\n|---|";
    for (std::size_t i = 0; i < fams.size(); ++i) o << "---:|---:|";
    o << "\n";
    for (const auto& row : kRows) {
      o << "| " << row << " |";
      for (const auto& f : fams) {
        const double t = med(pred + "/" + f + "/" + row);
        const double base = med(pred + "/" + f + "/" + kRows[0]);
        if (t < 0 || base <= 0) o << " – | – |";
        else o << " " << time_str(t) << " | " << ratio_str(t / base) << " |";
      }
      o << "\n";
    }
    o << "\n";
  }
  o << "### Signs wrong versus exact (of " << n << " cases) and filter fallbacks\n\n";
  o << "| kernel |";
  for (const std::string pred : {"orient2d", "orient3d"})
    for (const auto& f : fams) o << " " << pred << " " << f << " |";
  o << "\n|---|";
  for (int i = 0; i < 6; ++i) o << "---:|";
  o << "\n";
  for (const auto& row : kRows) {
    o << "| " << row << " |";
    for (const std::string pred : {"orient2d", "orient3d"})
      for (const auto& f : fams) o << " " << g_wrong[row][pred + "/" + f] << " |";
    o << "\n";
  }
  o << "| *filtered: share of calls that fell back to exact* |";
  for (const std::string pred : {"orient2d", "orient3d"})
    for (const auto& f : fams) o << " " << fmt("%.1f%%", 100.0 * g_fallback_rate[pred + "/" + f]) << " |";
  o << "\n";
  return o.str();
}

}  // namespace

int main(int argc, char** argv) {
  bool table = false;
  int cases_log2 = 16;
  std::string markdown_path;
  int repetitions = 1;
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--sightline_table") table = true;
    else if (a.rfind("--sightline_cases_log2=", 0) == 0) cases_log2 = std::stoi(a.substr(23));
    else if (a.rfind("--sightline_markdown=", 0) == 0) markdown_path = a.substr(21), table = true;
    else if (a == "--sightline_median") g_use_median = true;
    else {
      if (a.rfind("--benchmark_repetitions=", 0) == 0) repetitions = std::stoi(a.substr(24));
      rest.push_back(argv[i]);
    }
  }
  if (cases_log2 < 4 || cases_log2 > 22) {
    std::fprintf(stderr, "--sightline_cases_log2 must be between 4 and 22\n");
    return 1;
  }
  const std::size_t n = std::size_t{1} << cases_log2;
  prepare_and_register(n);

  int bargc = static_cast<int>(rest.size());
  benchmark::Initialize(&bargc, rest.data());
  if (benchmark::ReportUnrecognizedArguments(bargc, rest.data())) return 1;
  TableReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();

  if (table) {
    const std::string md = make_tables(reporter, n, repetitions);
    std::cout << "\n" << md << std::flush;
    if (!markdown_path.empty()) {
      std::ofstream f(markdown_path);
      f << md;
      if (!f) {
        std::fprintf(stderr, "could not write %s\n", markdown_path.c_str());
        return 1;
      }
    }
  }
  return 0;
}
