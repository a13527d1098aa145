// 2D clipping speed and agreement: 10^5 small polygons (4 to 6 vertices, star-shaped,
// float coordinates) against one convex octagon, with sightline's Sutherland–Hodgman under
// every kernel (implicit included: exact line-line cut points, never rounded) and three
// peers on the same inputs:
//   Clipper 1 (libpolyclipping, 64-bit integer coordinates: inputs scaled by 2^30, exact),
//   Boost.Geometry `intersection` (double),
//   CGAL Boolean_set_operations_2 `intersection` with Epeck (exact; on every 10th polygon,
//   it is slow),
// and sightline's own body with CGAL Epeck as its kernel (cgal-epeck-body, every 10th polygon).
// Then clip_frustum on 10^5 clip-space triangles, per kernel and with cgal-epeck-body.
// Two input kinds: `random` (the filter always decides) and `on-boundary` (every polygon
// has vertices exactly on the octagon's edge lines: orient2d is exactly 0 there, so the
// filter falls back to exact arithmetic on those calls).
//
//   clip_bench                       plain Google Benchmark output
//   clip_bench --sightline_table     ... then markdown tables: time per polygon and ratio to
//                                    double, and area agreement with the exact result
// See run_clip.sh for the settings used in docs/clipping.md.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_with_holes_2.h>
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#include <polyclipping/clipper.hpp>

#include <sightline/fuzz/rng.hpp>
#include <sightline/geom/clip/frustum_clip.hpp>
#include <sightline/geom/clip/sutherland_hodgman.hpp>
#include <sightline/geom/kernel/cgal.hpp>
#include <sightline/geom/kernel/kernels.hpp>

namespace {

using namespace sightline;
namespace bg = boost::geometry;

using Pt = std::array<double, 2>;
using Poly = std::vector<Pt>;

struct InputSet {
  std::string kind;
  std::vector<Poly> subjects;
};

Poly g_boundary;  // the octagon, counter-clockwise
std::vector<InputSet> g_sets;

double to_float(double x) { return static_cast<double>(static_cast<float>(x)); }

void make_inputs(std::size_t n) {
  for (int i = 0; i < 8; ++i) {
    const double a = 6.283185307179586 * (i + 0.5) / 8;
    g_boundary.push_back({to_float(std::cos(a)), to_float(std::sin(a))});
  }
  Rng rng(2026);
  for (const std::string kind : {"random", "on-boundary"}) {
    InputSet s{kind, {}};
    for (std::size_t i = 0; i < n; ++i) {
      const int m = static_cast<int>(rng.uniform_int(4, 6));
      const double cx = rng.uniform(-1.1, 1.1), cy = rng.uniform(-1.1, 1.1), r = rng.uniform(0.05, 0.3);
      Poly p;
      for (int j = 0; j < m; ++j) {
        const double a = 6.283185307179586 * (j + rng.uniform(0.2, 0.8)) / m, rr = r * rng.uniform(0.5, 1.0);
        p.push_back({to_float(cx + rr * std::cos(a)), to_float(cy + rr * std::sin(a))});
      }
      if (kind == "on-boundary") {
        // Move two vertices onto edge lines of the octagon: c + t (d - c), t = j / 16,
        // exact in double (and in float: the products have few bits).
        for (int v = 0; v < 2; ++v) {
          const std::size_t e = static_cast<std::size_t>(rng.uniform_int(0, 7));
          const Pt& c = g_boundary[e];
          const Pt& d = g_boundary[(e + 1) % 8];
          const double t = static_cast<double>(rng.uniform_int(-4, 20)) / 16;
          const Pt q{c[0] + t * (d[0] - c[0]), c[1] + t * (d[1] - c[1])};
          if (q[0] == to_float(q[0]) && q[1] == to_float(q[1])) p[static_cast<std::size_t>(v * (m / 2))] = q;
        }
      }
      s.subjects.push_back(std::move(p));
    }
    g_sets.push_back(std::move(s));
  }
}

// Areas by method, per input set (for agreement with the exact area).
std::map<std::string, std::vector<double>> g_areas;

template <class K>
std::vector<ClipPolygon2Of<K>> convert(const K& k, const std::vector<Poly>& polys) {
  std::vector<ClipPolygon2Of<K>> r;
  for (const auto& p : polys) {
    std::vector<Point2<typename K::FT>> q;
    for (const auto& v : p) q.push_back({k.number(v[0]), k.number(v[1])});
    r.push_back(make_clip_polygon(k, q));
  }
  return r;
}

// A result vertex's exact coordinates (its stored coordinates, or an implicit point's value).
template <class K, class P>
Point2<mpq_class> rational_point(const K& k, const P& p) {
  if constexpr (ImplicitPoints2<K>) return k.to_rational(p);
  else return {k.to_rational(p.x), k.to_rational(p.y)};
}

// Every `stride`th polygon (1: all), the areas kept under `row` (default: the kernel's name).
template <class K>
void sightline_bench(benchmark::State& state, const K k, const InputSet* set, std::size_t stride = 1, std::string row = "") {
  std::vector<Poly> taken;
  for (std::size_t i = 0; i < set->subjects.size(); i += stride) taken.push_back(set->subjects[i]);
  const auto subjects = convert(k, taken);
  std::vector<Point2<typename K::FT>> boundary;
  for (const auto& v : g_boundary) boundary.push_back({k.number(v[0]), k.number(v[1])});
  std::size_t sink = 0;
  for (auto _ : state) {
    for (const auto& s : subjects) sink += clip2d(k, s, boundary).size();
    benchmark::DoNotOptimize(sink);
  }
  std::vector<double> areas;
  for (const auto& s : subjects) {
    const auto out = clip2d(k, s, boundary);
    mpq_class a = 0;
    for (std::size_t i = 0; i < out.size(); ++i) {
      const Point2<mpq_class> p = rational_point(k, out[i].point), q = rational_point(k, out[(i + 1) % out.size()].point);
      a += p.x * q.y - q.x * p.y;
    }
    areas.push_back(mpq_class(a / 2).get_d());
  }
  g_areas[set->kind + "/" + (row.empty() ? k.name() : row)] = areas;
}

void clipper_bench(benchmark::State& state, const InputSet* set) {
  constexpr double scale = 1073741824.0;  // 2^30: float inputs in [-2, 2] become exact integers
  auto path = [&](const Poly& p) {
    ClipperLib::Path r;
    for (const auto& v : p) r.push_back({static_cast<ClipperLib::cInt>(v[0] * scale), static_cast<ClipperLib::cInt>(v[1] * scale)});
    return r;
  };
  std::vector<ClipperLib::Path> subjects;
  for (const auto& p : set->subjects) subjects.push_back(path(p));
  const ClipperLib::Path boundary = path(g_boundary);
  std::vector<double> areas(subjects.size());
  std::size_t sink = 0;
  auto clip = [&](std::size_t i) {
    ClipperLib::Clipper c;
    c.AddPath(subjects[i], ClipperLib::ptSubject, true);
    c.AddPath(boundary, ClipperLib::ptClip, true);
    ClipperLib::Paths out;
    c.Execute(ClipperLib::ctIntersection, out, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
    return out;
  };
  for (auto _ : state) {
    for (std::size_t i = 0; i < subjects.size(); ++i) sink += clip(i).size();
    benchmark::DoNotOptimize(sink);
  }
  for (std::size_t i = 0; i < subjects.size(); ++i) {  // areas, outside the timing
    double a = 0;
    for (const auto& q : clip(i)) a += ClipperLib::Area(q);
    areas[i] = a / (scale * scale);
  }
  g_areas[set->kind + "/clipper"] = areas;
}

void boost_bench(benchmark::State& state, const InputSet* set) {
  using BPoint = bg::model::d2::point_xy<double>;
  using BPoly = bg::model::polygon<BPoint, false, true>;  // counter-clockwise, closed
  auto poly = [](const Poly& p) {
    BPoly r;
    for (const auto& v : p) bg::append(r.outer(), BPoint(v[0], v[1]));
    bg::correct(r);
    return r;
  };
  std::vector<BPoly> subjects;
  for (const auto& p : set->subjects) subjects.push_back(poly(p));
  const BPoly boundary = poly(g_boundary);
  std::vector<double> areas(subjects.size());
  std::size_t sink = 0;
  auto clip = [&](std::size_t i) {
    std::vector<BPoly> out;
    bg::intersection(subjects[i], boundary, out);
    return out;
  };
  for (auto _ : state) {
    for (std::size_t i = 0; i < subjects.size(); ++i) sink += clip(i).size();
    benchmark::DoNotOptimize(sink);
  }
  for (std::size_t i = 0; i < subjects.size(); ++i) {
    double a = 0;
    for (const auto& q : clip(i)) a += bg::area(q);
    areas[i] = a;
  }
  g_areas[set->kind + "/boost"] = areas;
}

// clip_frustum's inputs: triangles in homogeneous clip space (float coordinates), w in
// [0.25, 2] or, for a fifth of the vertices, behind the eye (w in [-1, -0.25]); x, y, z
// within 1.5 w of the centre, so most triangles cross some plane.
std::vector<std::vector<std::array<double, 4>>> g_frustum;

void make_frustum_inputs(std::size_t n) {
  Rng rng(2027);
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<std::array<double, 4>> t;
    for (int v = 0; v < 3; ++v) {
      const double w = rng.uniform(0, 1) < 0.2 ? rng.uniform(-1, -0.25) : rng.uniform(0.25, 2);
      const double a = std::fabs(w) * 1.5;
      t.push_back({to_float(rng.uniform(-a, a)), to_float(rng.uniform(-a, a)), to_float(rng.uniform(-a, a)), to_float(w)});
    }
    g_frustum.push_back(std::move(t));
  }
}

template <class K>
void frustum_bench(benchmark::State& state, const K k, std::size_t stride) {
  using P = Point4<typename K::FT>;
  std::vector<ClipPolygon<P, AttributeOf<K>>> subjects;
  for (std::size_t i = 0; i < g_frustum.size(); i += stride) {
    std::vector<P> q;
    for (const auto& v : g_frustum[i]) q.push_back({k.number(v[0]), k.number(v[1]), k.number(v[2]), k.number(v[3])});
    subjects.push_back(make_clip_polygon(k, q));
  }
  std::size_t sink = 0;
  for (auto _ : state) {
    for (const auto& s : subjects) sink += clip_frustum(k, s).size();
    benchmark::DoNotOptimize(sink);
  }
}

constexpr std::size_t kCgalStride = 10;  // CGAL runs on every 10th polygon

void cgal_bench(benchmark::State& state, const InputSet* set) {
  using K = CGAL::Epeck;
  using CPoly = CGAL::Polygon_2<K>;
  auto poly = [](const Poly& p) {
    CPoly r;
    for (const auto& v : p) r.push_back(K::Point_2(v[0], v[1]));
    if (r.is_clockwise_oriented()) r.reverse_orientation();
    return r;
  };
  std::vector<CPoly> subjects;
  for (std::size_t i = 0; i < set->subjects.size(); i += kCgalStride) subjects.push_back(poly(set->subjects[i]));
  const CPoly boundary = poly(g_boundary);
  std::vector<double> areas(subjects.size());
  std::size_t sink = 0;
  auto clip = [&](std::size_t i) {
    std::vector<CGAL::Polygon_with_holes_2<K>> out;
    CGAL::intersection(subjects[i], boundary, std::back_inserter(out));
    return out;
  };
  for (auto _ : state) {
    for (std::size_t i = 0; i < subjects.size(); ++i) sink += clip(i).size();
    benchmark::DoNotOptimize(sink);
  }
  for (std::size_t i = 0; i < subjects.size(); ++i) {
    K::FT a = 0;
    for (const auto& q : clip(i)) {
      a += q.outer_boundary().area();
      for (auto h = q.holes_begin(); h != q.holes_end(); ++h) a += h->area();  // holes are clockwise: negative
    }
    areas[i] = CGAL::to_double(CGAL::exact(a));  // to_double of a lazy number is only its interval's estimate
  }
  g_areas[set->kind + "/cgal-epeck"] = areas;
}

// cgal-epeck: CGAL's Boolean operations; cgal-epeck-body: sightline's clip2d body with CGAL
// Epeck as its kernel (through the adapter, which builds lazy points in every predicate).
const std::vector<std::string> kRows = {"double", "float", "filtered", "implicit", "exact", "clipper", "boost", "cgal-epeck", "cgal-epeck-body"};
std::map<std::string, std::size_t> g_calls;  // polygons per iteration, by benchmark name

// clip_frustum rows.
const std::vector<std::string> kFrustumRows = {"double", "float", "filtered", "implicit", "exact", "cgal-epeck-body"};

void register_all() {
  {
    auto reg = [&](const std::string& row, auto fn, std::size_t calls) {
      g_calls["clip_frustum/random/" + row] = calls;
      benchmark::RegisterBenchmark(("clip_frustum/random/" + row).c_str(), fn)->Unit(benchmark::kMillisecond);
    };
    const std::size_t n = g_frustum.size(), m = (n + kCgalStride - 1) / kCgalStride;
    reg("double", [](benchmark::State& st) { frustum_bench(st, DoubleKernel{}, 1); }, n);
    reg("float", [](benchmark::State& st) { frustum_bench(st, FloatKernel{}, 1); }, n);
    reg("filtered", [](benchmark::State& st) { frustum_bench(st, FilteredKernel{}, 1); }, n);
    reg("implicit", [](benchmark::State& st) { frustum_bench(st, ImplicitKernel{}, 1); }, n);
    reg("exact", [](benchmark::State& st) { frustum_bench(st, ExactKernel{}, 1); }, n);
    reg("cgal-epeck-body", [](benchmark::State& st) { frustum_bench(st, CgalEpeckKernel{}, kCgalStride); }, m);
  }
  for (const auto& s : g_sets) {
    const std::string base = "clip2d/" + s.kind + "/";
    auto reg = [&](const std::string& row, auto fn, std::size_t calls) {
      g_calls[base + row] = calls;
      benchmark::RegisterBenchmark((base + row).c_str(), fn)->Unit(benchmark::kMillisecond);
    };
    const InputSet* set = &s;
    const std::size_t n = s.subjects.size();
    reg("double", [set](benchmark::State& st) { sightline_bench(st, DoubleKernel{}, set); }, n);
    reg("float", [set](benchmark::State& st) { sightline_bench(st, FloatKernel{}, set); }, n);
    reg("filtered", [set](benchmark::State& st) { sightline_bench(st, FilteredKernel{}, set); }, n);
    reg("implicit", [set](benchmark::State& st) { sightline_bench(st, ImplicitKernel{}, set); }, n);
    reg("exact", [set](benchmark::State& st) { sightline_bench(st, ExactKernel{}, set); }, n);
    reg("clipper", [set](benchmark::State& st) { clipper_bench(st, set); }, n);
    reg("boost", [set](benchmark::State& st) { boost_bench(st, set); }, n);
    reg("cgal-epeck", [set](benchmark::State& st) { cgal_bench(st, set); }, (n + kCgalStride - 1) / kCgalStride);
    reg("cgal-epeck-body", [set](benchmark::State& st) { sightline_bench(st, CgalEpeckKernel{}, set, kCgalStride, "cgal-epeck-body"); },
        (n + kCgalStride - 1) / kCgalStride);
  }
}

class TableReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.run_type != Run::RT_Iteration || r.error_occurred) continue;
      const std::string name = r.run_name.function_name;
      const auto it = g_calls.find(name);
      if (it == g_calls.end()) continue;
      const double ns = r.GetAdjustedCPUTime() * (1e9 / benchmark::GetTimeUnitMultiplier(r.time_unit)) / static_cast<double>(it->second);
      samples[name].push_back(ns);
    }
  }
  std::map<std::string, std::vector<double>> samples;
};

std::string fmt(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

std::string make_tables(const TableReporter& rep, std::size_t n, int repetitions) {
  std::ostringstream o;
  auto best = [&](const std::string& name) {
    const auto it = rep.samples.find(name);
    return it == rep.samples.end() || it->second.empty() ? -1.0 : *std::min_element(it->second.begin(), it->second.end());
  };
  o << "Build: " << SIGHTLINE_BENCH_BUILD_TYPE << " (`" << SIGHTLINE_BENCH_CXX_FLAGS << " -ffp-contract=off`), compiler " << __VERSION__ << ", "
    << std::thread::hardware_concurrency() << " hardware threads. " << n << " polygons of 4-6 vertices per input kind against a convex octagon "
    << "(CGAL on every " << kCgalStride << "th); CPU time per polygon, best of " << repetitions << " repetition(s); ratio = that time / "
    << "sightline double's on the same inputs.\n\n";
  o << "| method |";
  for (const auto& s : g_sets) o << " " << s.kind << " µs/polygon | " << s.kind << " vs double |";
  o << "\n|---|---:|---:|---:|---:|\n";
  for (const auto& row : kRows) {
    o << "| " << row << " |";
    for (const auto& s : g_sets) {
      const double t = best("clip2d/" + s.kind + "/" + row), base = best("clip2d/" + s.kind + "/double");
      if (t < 0 || base <= 0) o << " – | – |";
      else o << " " << fmt("%.3f", t / 1000) << " | " << fmt(t / base < 10 ? "%.2f×" : "%.1f×", t / base) << " |";
    }
    o << "\n";
  }
  o << "\nArea agreement with sightline `exact` (the exact intersection area), per polygon: share within a relative error of "
       "1e-12 and of 1e-6 (relative to the subject's clipped area; absolute 1e-15 when that is 0), and the largest relative error.\n\n";
  o << "| method |";
  for (const auto& s : g_sets) o << " " << s.kind << " ≤1e-12 | ≤1e-6 | max rel. error |";
  o << "\n|---|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& row : kRows) {
    o << "| " << row << " |";
    for (const auto& s : g_sets) {
      const auto it = g_areas.find(s.kind + "/" + row);
      const auto ex = g_areas.find(s.kind + "/exact");
      if (it == g_areas.end() || ex == g_areas.end()) {
        o << " – | – | – |";
        continue;
      }
      const std::size_t stride = row == "cgal-epeck" || row == "cgal-epeck-body" ? kCgalStride : 1;
      std::size_t tight = 0, loose = 0, count = 0;
      double worst = 0;
      for (std::size_t i = 0; i < it->second.size(); ++i) {
        const double e = ex->second[i * stride], a = it->second[i];
        const double err = std::fabs(e) > 0 ? std::fabs(a - e) / std::fabs(e) : (std::fabs(a) > 1e-15 ? 1.0 : 0.0);
        tight += err <= 1e-12, loose += err <= 1e-6, ++count;
        worst = std::max(worst, err);
      }
      o << " " << fmt("%.2f%%", 100.0 * tight / count) << " | " << fmt("%.2f%%", 100.0 * loose / count) << " | " << fmt("%.2g", worst) << " |";
    }
    o << "\n";
  }
  o << "\nclip_frustum (" << g_frustum.size() << " triangles in clip space, a fifth of the vertices behind the eye; cgal-epeck-body on every "
    << kCgalStride << "th): CPU time per triangle, best of " << repetitions << ", ratio to double.\n\n| kernel | µs/triangle | vs double |\n|---|---:|---:|\n";
  for (const auto& row : kFrustumRows) {
    const double t = best("clip_frustum/random/" + row), base = best("clip_frustum/random/double");
    if (t < 0 || base <= 0) o << "| " << row << " | – | – |\n";
    else o << "| " << row << " | " << fmt("%.3f", t / 1000) << " | " << fmt(t / base < 10 ? "%.2f×" : "%.1f×", t / base) << " |\n";
  }
  return o.str();
}

}  // namespace

int main(int argc, char** argv) {
  bool table = false;
  std::size_t n = 100000;
  std::string markdown_path;
  int repetitions = 1;
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--sightline_table") table = true;
    else if (a.rfind("--sightline_polygons=", 0) == 0) n = std::stoul(a.substr(21));
    else if (a.rfind("--sightline_markdown=", 0) == 0) markdown_path = a.substr(21), table = true;
    else {
      if (a.rfind("--benchmark_repetitions=", 0) == 0) repetitions = std::stoi(a.substr(24));
      rest.push_back(argv[i]);
    }
  }
  if (n < 10 || n > 10000000) {
    std::fprintf(stderr, "--sightline_polygons must be between 10 and 10^7\n");
    return 1;
  }
  make_inputs(n);
  make_frustum_inputs(n);
  register_all();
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
      if (!f) return 1;
    }
  }
  return 0;
}
