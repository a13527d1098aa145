// sightline render's ordering work at CAD scale: back-face culling and the back-to-front
// order of closed meshes of about 10^5 triangles (an icosphere, a closed terrain block, a
// torus through a box, a CAD-like part of many boxes with coplanar faces), seen from the
// render command's default camera, in the filtered kernel (the command's default).
//
//   render_bench [Google Benchmark flags]
//
// Methods: `default` (what `sightline render` does: cull, then bsp with the sampled split
// choice), `painter` (cull, then the painter's sort: the peer), and without culling
// `bsp-nocull` and `painter-nocull`. Each run reports its time and the peak heap in use
// during an iteration (counted by this program's operator new). The table at the end gives
// default / painter for time and peak memory, from the same run (the target: ≤ 10).
//
// The `svg/` runs time the whole render command (run_render: read, cull, order, draw, write)
// on a 20,000-triangle terrain block written as an OFF file, for painter's SVG, the default
// (bsp) SVG and the default with --visible-only, and report the SVG's size; the second table
// gives --visible-only's size and time against painter's (the target: size ≤ 1).
//
// The `svg/torus-10k/` runs time the whole command on a closed 10^4-triangle torus in each of
// the kernels double, filtered, implicit and exact (three repetitions each; the last table
// gives the best of the three and the ratios to double and filtered: issue 11's end to end).
#include <benchmark/benchmark.h>

#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <new>
#include <string>
#include <vector>

#include <sightline/fuzz/meshes.hpp>
#include <sightline/geom/clip/backface_cull.hpp>
#include <sightline/geom/depth_sort/paint_order.hpp>
#include <sightline/geom/kernel/kernels.hpp>

#include <filesystem>
#include <fstream>

#include "render.hpp"

// Heap accounting: bytes in use and the peak since the last reset.
namespace {
std::atomic<std::size_t> g_in_use{0}, g_peak{0};
void note_alloc(void* p) {
  if (!p) return;
  const std::size_t now = g_in_use.fetch_add(malloc_usable_size(p)) + malloc_usable_size(p);
  std::size_t peak = g_peak.load();
  while (now > peak && !g_peak.compare_exchange_weak(peak, now)) {
  }
}
}  // namespace

void* operator new(std::size_t n) {
  void* p = std::malloc(n ? n : 1);
  if (!p) throw std::bad_alloc();
  note_alloc(p);
  return p;
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept {
  if (!p) return;
  g_in_use.fetch_sub(malloc_usable_size(p));
  std::free(p);
}
void operator delete[](void* p) noexcept { operator delete(p); }
void operator delete(void* p, std::size_t) noexcept { operator delete(p); }
void operator delete[](void* p, std::size_t) noexcept { operator delete(p); }

namespace sightline {
namespace {

using meshes::Mesh;

// A closed terrain block: an n×n grid of height samples (two triangles per cell) over
// [-1, 1]², four vertical skirts down to z = -0.5 and one bottom polygon.
Mesh terrain(int n) {
  Mesh m;
  auto height = [](double x, double y) {
    return 0.18 * std::sin(3.1 * x + 0.4) * std::cos(2.3 * y) + 0.07 * std::sin(9.7 * x * y + 1.3) + 0.03 * std::cos(17.0 * x - 11.0 * y);
  };
  auto top = [&](int i, int j) { return static_cast<std::size_t>(i * (n + 1) + j); };
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const double x = -1 + 2.0 * i / n, y = -1 + 2.0 * j / n;
      m.points.push_back({x, y, height(x, y)});
    }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      m.faces.push_back({top(i, j), top(i + 1, j), top(i + 1, j + 1)});
      m.faces.push_back({top(i, j), top(i + 1, j + 1), top(i, j + 1)});
    }
  // The boundary, counter-clockwise seen from above, and its copy at the bottom.
  std::vector<std::size_t> ring;
  for (int i = 0; i < n; ++i) ring.push_back(top(i, 0));
  for (int j = 0; j < n; ++j) ring.push_back(top(n, j));
  for (int i = n; i > 0; --i) ring.push_back(top(i, n));
  for (int j = n; j > 0; --j) ring.push_back(top(0, j));
  std::vector<std::size_t> bottom;
  for (std::size_t v : ring) {
    m.points.push_back({m.points[v][0], m.points[v][1], -0.5});
    bottom.push_back(m.points.size() - 1);
  }
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const std::size_t j = (i + 1) % ring.size();
    m.faces.push_back({ring[i], bottom[i], bottom[j], ring[j]});
  }
  m.faces.push_back(std::vector<std::size_t>(bottom.rbegin(), bottom.rend()));
  meshes::round_to_float(m);
  return m;
}

// docs/bsp/torus_box.off at scale: a torus (nu × nv quads as triangles) through a thin box.
Mesh torus_box(int nu, int nv) {
  return meshes::joined(meshes::torus(nu, nv, 1.0, 0.35), meshes::box({-1.6, -0.12, -0.6}, {1.6, 0.12, 0.6}));
}

// A CAD-like part: a g×g grid of blocks (12 triangles each) of three heights on one plane,
// in aligned rows, so that bottoms, tops and sides are coplanar across many blocks.
Mesh cad_part(int g) {
  Mesh m;
  for (int i = 0; i < g; ++i)
    for (int j = 0; j < g; ++j) {
      const double x0 = -1 + 2.0 * i / g, y0 = -1 + 2.0 * j / g, w = 1.4 / g;
      const double h = 0.05 * (1 + (i * 7 + j * 3) % 3);
      const Mesh b = meshes::box({x0, y0, 0}, {x0 + w, y0 + w, h});
      const std::size_t base = m.points.size();
      m.points.insert(m.points.end(), b.points.begin(), b.points.end());
      for (const auto& q : b.faces) {
        m.faces.push_back({base + q[0], base + q[1], base + q[2]});
        m.faces.push_back({base + q[0], base + q[2], base + q[3]});
      }
    }
  return m;
}

struct Case {
  std::string name;
  Mesh mesh;
  std::size_t triangles = 0;
};

const std::vector<Case>& cases() {
  static const std::vector<Case> c = [] {
    std::vector<Case> out;
    out.push_back({"icosphere", meshes::icosphere(6)});
    out.push_back({"terrain", terrain(224)});
    out.push_back({"torus-box", torus_box(316, 158)});
    out.push_back({"cad-part", cad_part(91)});
    for (auto& c : out)
      for (const auto& f : c.mesh.faces) c.triangles += f.size() - 2;
    return out;
  }();
  return c;
}

// The render command's default camera: from above-front-right, 1.15 bounding radii / sin(20°).
std::array<double, 3> default_eye(const Mesh& m) {
  std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (const auto& p : m.points)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], p[a]), hi[a] = std::max(hi[a], p[a]);
  double r = 0;
  for (int a = 0; a < 3; ++a) r += (hi[a] - lo[a]) * (hi[a] - lo[a]);
  r = 0.5 * std::sqrt(r);
  const double d[3] = {0.9, 0.7, 1.3}, len = std::sqrt(0.81 + 0.49 + 1.69), dist = 1.15 * r / std::sin(20 * std::acos(-1.0) / 180);
  std::array<double, 3> e;
  for (int a = 0; a < 3; ++a) e[a] = 0.5 * (lo[a] + hi[a]) + dist * d[a] / len;
  return e;
}

enum class Method { default_method, painter, bsp_nocull, painter_nocull };
const char* method_name(Method m) {
  switch (m) {
    case Method::default_method: return "default";
    case Method::painter: return "painter";
    case Method::bsp_nocull: return "bsp-nocull";
    case Method::painter_nocull: return "painter-nocull";
  }
  return "";
}

void run(benchmark::State& st, const Case& c, Method method) {
  const FilteredKernel k;
  Scene<double> scene;
  std::vector<std::vector<std::size_t>> ids;
  for (const auto& f : c.mesh.faces) {
    Polygon3<double> poly;
    for (std::size_t i : f) poly.push_back({c.mesh.points[i][0], c.mesh.points[i][1], c.mesh.points[i][2]});
    scene.polygons.push_back(std::move(poly));
    ids.push_back(f);
  }
  const auto e = default_eye(c.mesh);
  const Viewpoint<double> vp = Viewpoint<double>::from_eye({e[0], e[1], e[2]});
  const bool cull = method == Method::default_method || method == Method::painter;
  PaintOrderOptions options;
  options.method = method == Method::painter || method == Method::painter_nocull ? PaintMethod::painter : PaintMethod::bsp;
  options.bsp.heuristic = SplitHeuristic::sampled;
  std::size_t fragments = 0, culled = 0, splits = 0, peak = 0;
  for (auto _ : st) {
    const std::size_t base = g_in_use.load();
    g_peak.store(base);
    const BackfaceCullResult r = backface_cull(k, scene, ids, vp, {cull});
    Scene<double> kept;
    for (std::size_t i = 0; i < scene.polygons.size(); ++i)
      if (r.keep[i]) kept.polygons.push_back(scene.polygons[i]);
    const PaintOrder<double> order = paint_order(k, kept, vp, options);
    fragments = order.fragments.size(), culled = r.culled, splits = order.splits;
    benchmark::DoNotOptimize(order.fragments.data());
    peak = std::max(peak, g_peak.load() - base);
  }
  st.counters["triangles"] = static_cast<double>(c.triangles);
  st.counters["culled"] = static_cast<double>(culled);
  st.counters["fragments"] = static_cast<double>(fragments);
  st.counters["splits"] = static_cast<double>(splits);
  st.counters["peak_MB"] = static_cast<double>(peak) / (1 << 20);
}

// A mesh written once as an OFF file in the temporary directory.
std::string off_file(const std::string& name, const Mesh& m) {
  const auto p = std::filesystem::temp_directory_path() / ("sightline-render-bench-" + name + "-" + std::to_string(::getpid()) + ".off");
  std::ofstream(p) << meshes::off_text(m);
  return p.string();
}
const std::string& terrain_file() {
  static const std::string path = off_file("terrain", terrain(100));  // 20,000 top triangles, as the terrain
  return path;
}
// A closed 10^4-triangle torus (issue 11's end to end: implicit against double, filtered, exact).
const std::string& torus_file() {
  static const std::string path = off_file("torus", meshes::torus(100, 50));
  return path;
}

// The whole command with options `o`: its time, the picture's size and the summary's end.
void time_render(benchmark::State& st, const RenderOptions& o) {
  std::string log;
  for (auto _ : st) run_render(o, &log);
  st.counters["svg_bytes"] = static_cast<double>(std::filesystem::file_size(o.out));
  st.counters["peak_MB"] = 0;
  st.counters["fragments"] = 0;
  st.SetLabel(log.substr(log.rfind(';') + 2));
  std::filesystem::remove(o.out);
}

// The terrain: `variant` is painter, bsp or visible-only.
void run_svg(benchmark::State& st, const std::string& variant) {
  RenderOptions o;
  o.mesh = terrain_file();
  o.out = o.mesh + "." + variant + ".svg";
  o.method = variant == "painter" ? "painter" : "bsp";
  o.visible_only = variant == "visible-only";
  time_render(st, o);
}

// The torus with the default options but the kernel: `svg/torus-10k/<kernel>`.
void run_kernel_svg(benchmark::State& st, const std::string& kernel) {
  RenderOptions o;
  o.mesh = torus_file();
  o.out = o.mesh + "." + kernel + ".svg";
  o.kernel = kernel;
  time_render(st, o);
}

struct Result {
  double seconds = 0, peak_mb = 0, fragments = 0, svg_bytes = 0;
  double best = 0;  // the least CPU time over repetitions
};

class TableReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.run_type != Run::RT_Iteration || r.error_occurred) continue;
      Result& out = results[r.run_name.function_name];
      out.seconds = r.GetAdjustedCPUTime() / benchmark::GetTimeUnitMultiplier(r.time_unit);
      out.best = out.best == 0 ? out.seconds : std::min(out.best, out.seconds);  // CPU time: the machine may be shared
      out.peak_mb = r.counters.at("peak_MB");
      out.fragments = r.counters.at("fragments");
      if (r.counters.count("svg_bytes")) out.svg_bytes = r.counters.at("svg_bytes");
    }
  }
  std::map<std::string, Result> results;
};

}  // namespace
}  // namespace sightline

int main(int argc, char** argv) {
  using namespace sightline;
  const Method methods[] = {Method::default_method, Method::painter, Method::bsp_nocull, Method::painter_nocull};
  for (const Case& c : cases())
    for (Method m : methods)
      benchmark::RegisterBenchmark((c.name + "/" + method_name(m)).c_str(), [&c, m](benchmark::State& st) { run(st, c, m); })
          ->Unit(benchmark::kMillisecond);
  for (const std::string v : {"painter", "bsp", "visible-only"})
    benchmark::RegisterBenchmark(("svg/terrain-20k/" + v).c_str(), [v](benchmark::State& st) { run_svg(st, v); })
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
  const std::vector<std::string> kernels = {"double", "filtered", "implicit", "exact"};
  for (const std::string& k : kernels)
    benchmark::RegisterBenchmark(("svg/torus-10k/" + k).c_str(), [k](benchmark::State& st) { run_kernel_svg(st, k); })
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1)
        ->Repetitions(3);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  TableReporter rep;
  benchmark::RunSpecifiedBenchmarks(&rep);
  benchmark::Shutdown();
  std::printf("\n| mesh | triangles | default ms | painter ms | time default/painter | default peak MB | painter peak MB | memory default/painter | fragments |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const Case& c : cases()) {
    const auto d = rep.results.find(c.name + "/default"), p = rep.results.find(c.name + "/painter");
    if (d == rep.results.end() || p == rep.results.end()) continue;
    std::printf("| %s | %zu | %.1f | %.1f | %.2f | %.1f | %.1f | %.2f | %.0f |\n", c.name.c_str(), c.triangles, 1e3 * d->second.seconds,
                1e3 * p->second.seconds, d->second.seconds / p->second.seconds, d->second.peak_mb, p->second.peak_mb,
                d->second.peak_mb / p->second.peak_mb, d->second.fragments);
  }
  std::printf("\n| terrain 20k, whole command | SVG bytes | ms | size / painter's | time / painter's |\n|---|---:|---:|---:|---:|\n");
  const auto p = rep.results.find("svg/terrain-20k/painter");
  for (const std::string v : {"painter", "bsp", "visible-only"}) {
    const auto r = rep.results.find("svg/terrain-20k/" + v);
    if (r == rep.results.end() || p == rep.results.end()) continue;
    std::printf("| %s | %.0f | %.0f | %.3f | %.1f |\n", v.c_str(), r->second.svg_bytes, 1e3 * r->second.seconds, r->second.svg_bytes / p->second.svg_bytes,
                r->second.seconds / p->second.seconds);
  }
  std::printf("\n| torus 10k, whole command, best of 3 (CPU) | ms | / double | / filtered |\n|---|---:|---:|---:|\n");
  const auto d = rep.results.find("svg/torus-10k/double"), f = rep.results.find("svg/torus-10k/filtered");
  for (const std::string& k : kernels) {
    const auto r = rep.results.find("svg/torus-10k/" + k);
    if (r == rep.results.end() || d == rep.results.end() || f == rep.results.end()) continue;
    std::printf("| %s | %.0f | %.2f | %.2f |\n", k.c_str(), 1e3 * r->second.best, r->second.best / d->second.best, r->second.best / f->second.best);
  }
  std::filesystem::remove(terrain_file());
  std::filesystem::remove(torus_file());
  return 0;
}
