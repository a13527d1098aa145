// Ray casting and bumping, measured.
//
//   ray_bench --sightline_measure [--rays=N] [--spawns=N] [--offsets=N] [--gaps=N]
//             [--sections=leaks,spawns,offsets,gaps] [--methods=...] [--policies=...] [--kernels=...]
//       counts, not times: edge leaks and double hits on closed convex meshes (rays exactly
//       through shared vertices and edges, scales 2^-26..2^26), self-hit rates and offsets
//       per bumping policy (pbrt's Reintersect), the exact minimal safe offset, and the
//       smallest occluder gap each policy resolves. Prints markdown.
//   ray_bench --sightline_costs [--rounds=N]
//       cost ratios per ray/triangle test, each from paired passes in the same run.
//   ray_bench [Google Benchmark flags]
//       costs: one ray/triangle test per method and kernel, BVH first hit (double, filtered)
//       and Embree 3 in robust mode on the same scene (when built with Embree); the same on
//       scenes of 10^4 to 10^6 triangles with random and camera rays, and build times
//       (bvh_build/...), sightline's beside Embree's.
// bench/run_rays.sh runs both and turns the costs into ratios.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include <sightline/fuzz/meshes.hpp>
#include <sightline/fuzz/ray_cases.hpp>
#include <sightline/fuzz/safe_offset.hpp>
#include <sightline/geom/kernel/kernels.hpp>
#include <sightline/geom/ray/bvh.hpp>
#include <sightline/geom/ray/scene_queries.hpp>

#if defined(SIGHTLINE_HAVE_EMBREE)
#include <embree3/rtcore.h>
#endif

using namespace sightline;

namespace {

// --- leak counts -----------------------------------------------------------------------------

// Closed convex meshes: a line through an interior point crosses each exactly twice.
std::vector<meshes::Mesh> convex_meshes(int scale_exp) {
  std::vector<meshes::Mesh> v;
  for (int kind : {0, 2, 3}) v.push_back(raycases::make_mesh(kind, scale_exp));
  return v;
}

template <class K>
RayScene<K> scene_of(const K& k, const meshes::Mesh& m, RayMethod method) {
  Scene<typename K::FT> s;
  for (const auto& f : m.faces) {
    Polygon3<typename K::FT> poly;
    for (std::size_t i : f) poly.push_back({k.number(m.points[i][0]), k.number(m.points[i][1]), k.number(m.points[i][2])});
    s.polygons.push_back(std::move(poly));
  }
  return RayScene<K>(k, s, {method, Traversal::bvh});
}

struct LeakCount {
  long long rays = 0, leaks = 0, doubles = 0;
  double seconds = 0;
};

template <class K>
LeakCount count_leaks(const K& k, RayMethod method, long long rays) {
  LeakCount out;
  const auto start = std::chrono::steady_clock::now();
  Rng rng(2026);
  const long long per_scale = std::max(1LL, rays / 53);
  for (int s = -26; s <= 26 && out.rays < rays; ++s) {
    const auto ms = convex_meshes(s);
    std::vector<RayScene<K>> scenes;
    for (const auto& m : ms) scenes.push_back(scene_of(k, m, method));
    for (long long i = 0; i < per_scale && out.rays < rays; ++i) {
      const std::size_t which = static_cast<std::size_t>(i % 3);
      const auto& m = ms[which];
      std::array<double, 3> centre{0, 0, 0};
      for (const auto& p : m.points)
        for (int a = 0; a < 3; ++a) centre[a] += p[a] / static_cast<double>(m.points.size());
      const auto& f = m.faces[static_cast<std::size_t>(rng.uniform_int(0, static_cast<std::int64_t>(m.faces.size()) - 1))];
      const std::size_t j = static_cast<std::size_t>(rng.uniform_int(0, static_cast<std::int64_t>(f.size()) - 1));
      const auto& a = m.points[f[j]];
      const auto& b = m.points[f[(j + 1) % f.size()]];
      std::array<double, 3> x = a;
      if (i % 2) x = {(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2};
      double c[6];
      if (!raycases::aim_through(rng, x, centre, c)) continue;
      const Ray3<typename K::FT> ray{{k.number(c[0]), k.number(c[1]), k.number(c[2])}, {k.number(c[3]), k.number(c[4]), k.number(c[5])}, {}};
      const std::size_t n = scenes[which].depth_complexity(ray);
      ++out.rays;
      out.leaks += n < 2;
      out.doubles += n > 2;
    }
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

// --- spawned rays --------------------------------------------------------------------------

struct SpawnStats {
  long long spawned = 0, self_hits = 0;
  std::vector<double> offset_ulps;  // offset in ulps of FT at the point's largest coordinate
};

template <class K>
double ulps_of(const K& k, const mpq_class& offset, const mpq_class& scale) {
  // ulp(scale) = 2^(floor(log2 scale)) * 2u.
  const double u = k.to_double(k.unit_roundoff());
  const double sc = scale.get_d();
  if (sc == 0) return 0;
  const double ulp = std::ldexp(1.0, std::ilogb(sc)) * 2 * u;
  return offset.get_d() / ulp;
}

template <class K>
SpawnStats spawn_stats(const K& k, BumpPolicy p, long long n) {
  SpawnStats st;
  Rng rng(99);
  double c[raycases::spawn_case_size];
  for (long long i = 0; i < n; ++i) {
    raycases::generate_spawn(rng, 1 + static_cast<int>(i % 2), c);
    const auto r = raycases::run_spawn(k, c, p, p == BumpPolicy::relative ? 0x1p-20 : 1e-4);
    if (!r.valid) continue;
    ++st.spawned;
    st.self_hits += r.self_hit;
    if (st.offset_ulps.size() < 200000) st.offset_ulps.push_back(ulps_of(k, r.offset, r.scale));
  }
  return st;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// The ratio of the error-bound offset to the exact minimal safe offset (median, p90).
template <class K>
std::pair<double, double> minimal_offset_ratio(const K& k, long long n) {
  using FT = typename K::FT;
  Rng rng(7);
  double c[raycases::spawn_case_size];
  std::vector<double> ratios;
  for (long long i = 0; i < n; ++i) {
    raycases::generate_spawn(rng, 1 + static_cast<int>(i % 2), c);
    auto pt = [&](const double* p) { return Point3<FT>{k.number(p[0]), k.number(p[1]), k.number(p[2])}; };
    const Triangle3<FT> tri{pt(c), pt(c + 3), pt(c + 6)};
    const RayScene<K> scene(k, std::vector<SceneTriangle<FT>>{{tri, 0}}, {RayMethod::watertight, Traversal::scan});
    const auto h = scene.first_hit(Ray3<FT>{pt(c + 9), {k.number(c[12]), k.number(c[13]), k.number(c[14])}, {}});
    if (!h.hit) continue;
    const Vector3<FT> w{k.number(c[15]), k.number(c[16]), k.number(c[17])};
    const SurfacePoint<FT> s{h.point, h.normal, h.error};
    auto self_hit = [&](const Point3<FT>& o) { return watertight(k, Ray3<FT>{o, w, {}}, tri).hit; };
    const mpq_class lambda = minimal_safe_offset(k, s, w, self_hit, 40);
    if (lambda <= 0) continue;  // no offset needed: the ratio is undefined
    const Point3<FT> eb = bump_origin(k, s, w, BumpOptions<FT>{BumpPolicy::error_bound, k.number(0.0)});
    const mpq_class off = std::max({abs(k.to_rational(eb.x) - k.to_rational(h.point.x)), abs(k.to_rational(eb.y) - k.to_rational(h.point.y)),
                                    abs(k.to_rational(eb.z) - k.to_rational(h.point.z))});
    ratios.push_back(mpq_class(off / lambda).get_d());
  }
  std::sort(ratios.begin(), ratios.end());
  if (ratios.empty()) return {0, 0};
  return {ratios[ratios.size() / 2], ratios[ratios.size() * 9 / 10]};
}

// The smallest gap (in float ulps at the coordinate, 2^j) with no occluder-skipped case.
template <class K>
int smallest_gap(const K& k, BumpPolicy p, long long n) {
  for (int j = 0; j <= 23; ++j) {
    Rng rng(31);
    double c[raycases::spawn_case_size];
    bool clean = true;
    for (long long i = 0; i < n && clean; ++i) {
      raycases::generate_spawn(rng, 1 + static_cast<int>(i % 2), c);
      c[18] = j;
      const auto ref = raycases::spawn_reference(c);
      if (!ref.valid || !ref.occluder_hit) continue;
      const auto r = raycases::run_spawn(k, c, p, p == BumpPolicy::relative ? 0x1p-20 : 1e-4);
      if (r.valid && !r.occluder_hit) clean = false;
    }
    if (clean) return j;
  }
  return -1;
}

long long flag(int argc, char** argv, const char* name, long long dflt) {
  const std::string prefix = std::string("--") + name + "=";
  for (int i = 1; i < argc; ++i)
    if (std::strncmp(argv[i], prefix.c_str(), prefix.size()) == 0) return std::atoll(argv[i] + prefix.size());
  return dflt;
}

// A comma-separated list flag (--name=a,b,c); `all` when absent.
std::string list_flag(int argc, char** argv, const char* name) {
  const std::string prefix = std::string("--") + name + "=";
  for (int i = 1; i < argc; ++i)
    if (std::strncmp(argv[i], prefix.c_str(), prefix.size()) == 0) return std::string(",") + (argv[i] + prefix.size()) + ",";
  return "all";
}
bool selected(const std::string& list, std::string_view item) {
  return list == "all" || list.find("," + std::string(item) + ",") != std::string::npos;
}

int measure(int argc, char** argv) {
  const long long rays = flag(argc, argv, "rays", 1000000), spawns = flag(argc, argv, "spawns", 200000);
  const long long offsets = flag(argc, argv, "offsets", 2000), gaps = flag(argc, argv, "gaps", 2000);
  // --sections=leaks,spawns,offsets,gaps; --methods=moller-trumbore,watertight,exact;
  // --policies=none,...,ulp; --kernels=float,double,filtered (long runs of one row).
  const std::string sections = list_flag(argc, argv, "sections"), methods = list_flag(argc, argv, "methods");
  const std::string policies = list_flag(argc, argv, "policies"), kernels = list_flag(argc, argv, "kernels");
  if (selected(sections, "leaks")) {
    std::printf("### Leaks (closed convex meshes, rays exactly through shared vertices and edge midpoints, scales 2^-26..2^26)\n\n");
    std::printf("| method | kernel | rays | edge-leak | double-hit | rays/s |\n|---|---|---:|---:|---:|---:|\n");
    auto leak_row = [&](const char* kname, RayMethod m, const LeakCount& r) {
      std::printf("| %s | %s | %lld | %lld | %lld | %.0f |\n", std::string(to_string(m)).c_str(), kname, r.rays, r.leaks, r.doubles, r.rays / r.seconds);
      std::fflush(stdout);
    };
    for (RayMethod m : {RayMethod::moller_trumbore, RayMethod::watertight, RayMethod::exact}) {
      if (!selected(methods, to_string(m))) continue;
      const long long n = m == RayMethod::moller_trumbore ? std::min(rays, 1000000LL) : rays;
      if (selected(kernels, "float")) leak_row("float", m, count_leaks(FloatKernel{}, m, n));
      if (selected(kernels, "double")) leak_row("double", m, count_leaks(DoubleKernel{}, m, n));
      if (m != RayMethod::moller_trumbore && selected(kernels, "filtered")) leak_row("filtered", m, count_leaks(FilteredKernel{}, m, n / 4));
    }
  }
  if (selected(sections, "spawns")) {
    std::printf("\n### Self-hits per bumping policy (pbrt Reintersect, coordinates 2^-27..2^27; absolute/normal eps 1e-4, relative 2^-20)\n\n");
    std::printf("| policy | kernel | spawned | self-hit | rate | median offset (ulps of max coord) |\n|---|---|---:|---:|---:|---:|\n");
    for (BumpPolicy p : all_bump_policies) {
      if (!selected(policies, to_string(p))) continue;
      auto row = [&](const char* kname, const SpawnStats& s) {
        std::printf("| %s | %s | %lld | %lld | %.4g%% | %.3g |\n", std::string(to_string(p)).c_str(), kname, s.spawned, s.self_hits,
                    100.0 * static_cast<double>(s.self_hits) / static_cast<double>(std::max(1LL, s.spawned)), median(s.offset_ulps));
        std::fflush(stdout);
      };
      if (selected(kernels, "float")) row("float", spawn_stats(FloatKernel{}, p, spawns));
      if (selected(kernels, "double")) row("double", spawn_stats(DoubleKernel{}, p, spawns));
    }
  }
  if (selected(sections, "offsets")) {
    std::printf("\n### error-bound offset / exact minimal safe offset (bisection, %lld spawns)\n\n", offsets);
    std::printf("| kernel | median ratio | 90th percentile |\n|---|---:|---:|\n");
    const auto rf = minimal_offset_ratio(FloatKernel{}, offsets), rd = minimal_offset_ratio(DoubleKernel{}, offsets);
    std::printf("| float | %.3g | %.3g |\n| double | %.3g | %.3g |\n", rf.first, rf.second, rd.first, rd.second);
  }
  if (selected(sections, "gaps")) {
    std::printf("\n### Smallest occluder gap resolved (2^j float ulps at the coordinate; none skipped over %lld cases)\n\n", gaps);
    std::printf("| policy | float | double |\n|---|---:|---:|\n");
    for (BumpPolicy p : all_bump_policies) {
      const int gf = smallest_gap(FloatKernel{}, p, gaps), gd = smallest_gap(DoubleKernel{}, p, gaps);
      auto cell = [](int j) { return j < 0 ? std::string("> 2^23") : "2^" + std::to_string(j); };
      std::printf("| %s | %s | %s |\n", std::string(to_string(p)).c_str(), cell(gf).c_str(), cell(gd).c_str());
      std::fflush(stdout);
    }
  }
  return 0;
}

// --- costs -------------------------------------------------------------------------------------

struct TriangleCases {
  std::vector<std::array<double, 15>> cases;  // origin, direction, triangle
  TriangleCases() {
    Rng rng(3);
    for (int i = 0; i < 4096; ++i) {
      std::array<double, 15> c;
      gen::uniform_coordinates(rng, c.data(), 15);
      // Aim half of the rays at the triangle's centroid, so that half of them hit.
      if (i % 2)
        for (int a = 0; a < 3; ++a) c[3 + a] = (c[6 + a] + c[9 + a] + c[12 + a]) / 3 - c[a];
      cases.push_back(c);
    }
  }
};
const TriangleCases& triangle_cases() {
  static const TriangleCases t;
  return t;
}

template <class FT>
struct PreparedCase {
  PreparedRay<FT> ray;
  Triangle3<FT> tri;
};
template <class K, RayMethod M>
std::vector<PreparedCase<typename K::FT>> prepared_cases(const K& k) {
  using FT = typename K::FT;
  std::vector<PreparedCase<FT>> in;
  for (const auto& c : triangle_cases().cases) {
    auto P = [&](int i) { return Point3<FT>{k.number(c[i]), k.number(c[i + 1]), k.number(c[i + 2])}; };
    const Ray3<FT> ray{P(0), {k.number(c[3]), k.number(c[4]), k.number(c[5])}, {}};
    in.push_back({prepare_ray(k, ray, {M}), {P(6), P(9), P(12)}});
  }
  return in;
}

template <class K, RayMethod M>
void BM_RayTriangle(benchmark::State& state) {
  const K k;
  const auto in = prepared_cases<K, M>(k);
  std::size_t hits = 0;
  double depth = 0;
  // The answer is the hit and its t: both are used, so that an inlined test cannot drop
  // the computation of t (and the weights with it) that an out-of-line one performs.
  for (auto _ : state)
    for (const auto& p : in) {
      const auto h = ray_triangle(k, p.ray, p.tri);
      hits += h.hit;
      if (h.hit) depth += k.to_double(h.t);
    }
  benchmark::DoNotOptimize(hits);
  benchmark::DoNotOptimize(depth);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * in.size()));
}

// One pass of the 4096 ray/triangle tests, in seconds.
template <class K>
double time_pass(const K& k, const std::vector<PreparedCase<typename K::FT>>& in) {
  const auto start = std::chrono::steady_clock::now();
  std::size_t hits = 0;
  double depth = 0;
  for (const auto& p : in) {
    const auto h = ray_triangle(k, p.ray, p.tri);
    hits += h.hit;
    if (h.hit) depth += k.to_double(h.t);
  }
  benchmark::DoNotOptimize(hits);
  benchmark::DoNotOptimize(depth);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The cost ratio B / A per test, paired: each round times one pass of A and one of B back
// to back (alternating which goes first), and the median of the per-round ratios is
// reported with its quartiles. On a shared machine whose speed drifts between states,
// this is far steadier than a ratio of two separately timed medians.
template <class KA, RayMethod MA, class KB, RayMethod MB>
void paired_ratio_row(const char* label, int rounds) {
  const KA ka;
  const KB kb;
  const auto a = prepared_cases<KA, MA>(ka);
  const auto b = prepared_cases<KB, MB>(kb);
  std::vector<double> ratios;
  for (int r = 0; r < rounds + 5; ++r) {
    double ta, tb;
    if (r % 2) ta = time_pass(ka, a), tb = time_pass(kb, b);
    else tb = time_pass(kb, b), ta = time_pass(ka, a);
    if (r >= 5) ratios.push_back(tb / ta);  // the first rounds warm caches and predictors
  }
  std::sort(ratios.begin(), ratios.end());
  const auto q = [&](double f) { return ratios[static_cast<std::size_t>(f * static_cast<double>(ratios.size() - 1))]; };
  std::printf("| %s | %.2fx | %.2fx - %.2fx |\n", label, q(0.5), q(0.25), q(0.75));
  std::fflush(stdout);
}

int paired_costs(int rounds) {
  std::printf("### Costs per ray/triangle test, paired (%d rounds of 4096 tests; median and quartiles of the per-round ratio)\n\n", rounds);
  std::printf("| comparison | median | quartiles |\n|---|---:|---:|\n");
  paired_ratio_row<DoubleKernel, RayMethod::moller_trumbore, DoubleKernel, RayMethod::watertight>(
      "watertight / moller-trumbore, double", rounds);
  paired_ratio_row<FloatKernel, RayMethod::moller_trumbore, FloatKernel, RayMethod::watertight>(
      "watertight / moller-trumbore, float", rounds);
  paired_ratio_row<FilteredKernel, RayMethod::moller_trumbore, FilteredKernel, RayMethod::watertight>(
      "watertight / moller-trumbore, filtered", rounds);
  paired_ratio_row<DoubleKernel, RayMethod::moller_trumbore, DoubleKernel, RayMethod::exact>("exact / moller-trumbore, double",
                                                                                               rounds);
  paired_ratio_row<DoubleKernel, RayMethod::watertight, FilteredKernel, RayMethod::watertight>("filtered / double, watertight",
                                                                                                 rounds);
  return 0;
}
BENCHMARK(BM_RayTriangle<DoubleKernel, RayMethod::moller_trumbore>)->Name("ray_triangle/moller-trumbore/double");
BENCHMARK(BM_RayTriangle<DoubleKernel, RayMethod::watertight>)->Name("ray_triangle/watertight/double");
BENCHMARK(BM_RayTriangle<DoubleKernel, RayMethod::exact>)->Name("ray_triangle/exact/double");
BENCHMARK(BM_RayTriangle<FloatKernel, RayMethod::moller_trumbore>)->Name("ray_triangle/moller-trumbore/float");
BENCHMARK(BM_RayTriangle<FloatKernel, RayMethod::watertight>)->Name("ray_triangle/watertight/float");
BENCHMARK(BM_RayTriangle<FilteredKernel, RayMethod::moller_trumbore>)->Name("ray_triangle/moller-trumbore/filtered");
BENCHMARK(BM_RayTriangle<FilteredKernel, RayMethod::watertight>)->Name("ray_triangle/watertight/filtered");
BENCHMARK(BM_RayTriangle<FilteredKernel, RayMethod::exact>)->Name("ray_triangle/exact/filtered");

// The first-hit scene: an icosphere of 20,480 triangles and a torus around it.
meshes::Mesh bench_mesh() {
  auto m = meshes::icosphere(5);
  auto t = meshes::torus(96, 48, 2.0, 0.35);
  const std::size_t base = m.points.size();
  for (auto p : t.points) m.points.push_back(p);
  for (auto f : t.faces) {
    for (auto& i : f) i += base;
    m.faces.push_back(f);
  }
  return m;
}
std::vector<std::array<float, 6>> bench_rays() {
  Rng rng(12);
  std::vector<std::array<float, 6>> rays;
  for (int i = 0; i < 8192; ++i) {
    std::array<float, 6> r;
    for (int a = 0; a < 3; ++a) r[a] = static_cast<float>(gen::uniform_coordinate(rng) * 4);
    for (int a = 0; a < 3; ++a) r[3 + a] = static_cast<float>(gen::uniform_coordinate(rng) * 0.5) - r[a] / 4;
    rays.push_back(r);
  }
  return rays;
}

// The timed loop of every sightline first-hit entry: first_hit per ray (scene and rays are
// built before it).
template <class K>
void first_hits(benchmark::State& state, const RayScene<K>& scene, const std::vector<std::array<float, 6>>& in) {
  using FT = typename K::FT;
  std::vector<Ray3<FT>> rays;
  for (const auto& r : in) rays.push_back({{r[0], r[1], r[2]}, {r[3], r[4], r[5]}, {}});
  std::size_t hits = 0;
  for (auto _ : state)
    for (const auto& r : rays) hits += scene.first_hit(r).hit;
  benchmark::DoNotOptimize(hits);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * rays.size()));
  state.counters["hits"] = static_cast<double>(hits) / static_cast<double>(state.iterations());
}

template <class K>
void BM_BvhFirstHit(benchmark::State& state) {
  const K k;
  first_hits(state, scene_of(k, bench_mesh(), RayMethod::watertight), bench_rays());
}
BENCHMARK(BM_BvhFirstHit<DoubleKernel>)->Name("bvh_first_hit/watertight/double")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BvhFirstHit<FilteredKernel>)->Name("bvh_first_hit/watertight/filtered")->Unit(benchmark::kMillisecond);
// Exact decisions on the input doubles (geom/kernel/implicit_ray.hpp): the exact kernel's hits.
BENCHMARK(BM_BvhFirstHit<ImplicitKernel>)->Name("bvh_first_hit/watertight/implicit")->Unit(benchmark::kMillisecond);

// --- scenes of 10^4 to 10^6 triangles, camera rays, build times ------------------------------
//
// bvh_first_hit/<method>/<kernel>/<scene>/<rays> and bvh_build/<who>/<scene>: the same float
// coordinates and rays for sightline and Embree 3 (robust), scenes fanned into triangles.
// Scenes: icosphere-N (20 4^N triangles), terrain-N (a height field of 2 N^2 triangles),
// torus-box (a torus inside a box, around an icosphere), objects-N (N small icospheres at
// random places and sizes). Rays: random (origins and directions as bench_rays, spread over
// the scene) or camera (a 128 x 64 pinhole grid looking at the scene: coherent rays).

meshes::Mesh fan(const meshes::Mesh& m) {
  meshes::Mesh out;
  out.points = m.points;
  for (const auto& f : m.faces)
    for (std::size_t i = 1; i + 1 < f.size(); ++i) out.faces.push_back({f[0], f[i], f[i + 1]});
  meshes::round_to_float(out);
  return out;
}
void append(meshes::Mesh& m, const meshes::Mesh& x) {
  const std::size_t base = m.points.size();
  for (auto p : x.points) m.points.push_back(p);
  for (auto f : x.faces) {
    for (auto& i : f) i += base;
    m.faces.push_back(f);
  }
}
meshes::Mesh terrain(int n) {
  meshes::Mesh m;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const double x = -1.5 + 3.0 * i / n, y = -1.5 + 3.0 * j / n;
      m.points.push_back({x, y, 0.25 * std::sin(3 * x) * std::cos(2 * y) + 0.1 * std::sin(11 * x + 7 * y)});
    }
  auto id = [&](int i, int j) { return static_cast<std::size_t>(i * (n + 1) + j); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      m.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}
meshes::Mesh scene_mesh(const std::string& name) {
  if (name.rfind("icosphere-", 0) == 0) return fan(meshes::icosphere(std::stoi(name.substr(10))));
  if (name.rfind("terrain-", 0) == 0) return fan(terrain(std::stoi(name.substr(8))));
  if (name == "torus-box") {
    auto m = meshes::icosphere(4);
    append(m, meshes::torus(192, 96, 2.0, 0.35));
    append(m, meshes::box({-3, -3, -1.2}, {3, 3, 1.2}));
    return fan(m);
  }
  if (name.rfind("objects-", 0) == 0) {
    const int n = std::stoi(name.substr(8));
    Rng rng(5);
    meshes::Mesh m;
    for (int i = 0; i < n; ++i) {
      auto o = meshes::icosphere(2);
      const double r = 0.01 + 0.05 * rng.uniform(0, 1), c[3] = {rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5)};
      for (auto& p : o.points)
        for (int a = 0; a < 3; ++a) p[a] = c[a] + r * p[a];
      append(m, o);
    }
    return fan(m);
  }
  return fan(bench_mesh());
}
std::vector<std::array<float, 6>> scene_rays(const std::string& kind) {
  if (kind != "camera") return bench_rays();
  std::vector<std::array<float, 6>> rays;
  const float eye[3] = {0.3f, -4.0f, 1.7f};
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 128; ++x) {
      const float u = (x + 0.5f) / 128 - 0.5f, v = (y + 0.5f) / 64 - 0.5f;
      const float d[3] = {-0.3f + 1.2f * u, 4.0f, -1.7f + 0.6f * v};
      rays.push_back({eye[0], eye[1], eye[2], d[0], d[1], d[2]});
    }
  return rays;
}

template <class K>
RayScene<K> float_scene(const K& k, const meshes::Mesh& m) {
  std::vector<SceneTriangle<typename K::FT>> tris;
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    auto P = [&](std::size_t i) { return Point3<typename K::FT>{k.number(m.points[i][0]), k.number(m.points[i][1]), k.number(m.points[i][2])}; };
    tris.push_back({{P(m.faces[f][0]), P(m.faces[f][1]), P(m.faces[f][2])}, f});
  }
  return RayScene<K>(k, std::move(tris), {RayMethod::watertight, Traversal::bvh});
}

template <class K>
void BM_SceneFirstHit(benchmark::State& state, std::string scene_name, std::string ray_kind) {
  const K k;
  const auto scene = float_scene(k, scene_mesh(scene_name));
  first_hits(state, scene, scene_rays(ray_kind));
  state.counters["triangles"] = static_cast<double>(scene.triangles().size());
}

template <class K>
void BM_SceneBuild(benchmark::State& state, std::string scene_name) {
  const K k;
  using FT = typename K::FT;
  const auto m = scene_mesh(scene_name);
  std::vector<Triangle3<FT>> tris;
  for (const auto& f : m.faces) {
    auto P = [&](std::size_t i) { return Point3<FT>{k.number(m.points[i][0]), k.number(m.points[i][1]), k.number(m.points[i][2])}; };
    tris.push_back({P(f[0]), P(f[1]), P(f[2])});
  }
  std::size_t nodes = 0;
  for (auto _ : state) {
    const Bvh<K> bvh(k, tris);
    nodes += bvh.node_count();
  }
  benchmark::DoNotOptimize(nodes);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * tris.size()));
  state.counters["triangles"] = static_cast<double>(tris.size());
}

const char* const kScenes[] = {"icosphere-5", "icosphere-7", "terrain-71", "terrain-708", "torus-box", "objects-1000"};

#if defined(SIGHTLINE_HAVE_EMBREE)
RTCScene embree_scene(RTCDevice device, const meshes::Mesh& m) {
  RTCScene scene = rtcNewScene(device);
  rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), m.points.size()));
  for (std::size_t i = 0; i < m.points.size(); ++i)
    for (int a = 0; a < 3; ++a) v[3 * i + a] = static_cast<float>(m.points[i][a]);
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), m.faces.size()));
  for (std::size_t f = 0; f < m.faces.size(); ++f)
    for (int a = 0; a < 3; ++a) idx[3 * f + a] = static_cast<unsigned>(m.faces[f][a]);
  rtcCommitGeometry(geom);
  rtcAttachGeometry(scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(scene);
  return scene;
}

// The timed loop of every Embree first-hit entry: rtcIntersect1 per ray.
void embree_first_hits(benchmark::State& state, RTCScene scene, const std::vector<std::array<float, 6>>& rays) {
  RTCIntersectContext ctx;
  std::size_t hits = 0;
  for (auto _ : state) {
    for (const auto& r : rays) {
      rtcInitIntersectContext(&ctx);
      RTCRayHit rh{};
      rh.ray.org_x = r[0], rh.ray.org_y = r[1], rh.ray.org_z = r[2];
      rh.ray.dir_x = r[3], rh.ray.dir_y = r[4], rh.ray.dir_z = r[5];
      rh.ray.tnear = 0, rh.ray.tfar = INFINITY, rh.ray.mask = ~0u, rh.ray.flags = 0;
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rtcIntersect1(scene, &ctx, &rh);
      hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
    }
  }
  benchmark::DoNotOptimize(hits);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * rays.size()));
  state.counters["hits"] = static_cast<double>(hits) / static_cast<double>(state.iterations());
}

void BM_EmbreeFirstHit(benchmark::State& state) {
  RTCDevice device = rtcNewDevice(nullptr);
  RTCScene scene = embree_scene(device, bench_mesh());
  embree_first_hits(state, scene, bench_rays());
  rtcReleaseScene(scene);
  rtcReleaseDevice(device);
}
BENCHMARK(BM_EmbreeFirstHit)->Name("bvh_first_hit/embree3-robust/float")->Unit(benchmark::kMillisecond);

void BM_EmbreeSceneFirstHit(benchmark::State& state, std::string scene_name, std::string ray_kind) {
  const auto m = scene_mesh(scene_name);
  RTCDevice device = rtcNewDevice("threads=1");
  RTCScene scene = embree_scene(device, m);
  embree_first_hits(state, scene, scene_rays(ray_kind));
  state.counters["triangles"] = static_cast<double>(m.faces.size());
  rtcReleaseScene(scene);
  rtcReleaseDevice(device);
}

// Embree's build on one thread (threads=1), as sightline's builder is single-threaded.
void BM_EmbreeSceneBuild(benchmark::State& state, std::string scene_name) {
  const auto m = scene_mesh(scene_name);
  RTCDevice device = rtcNewDevice("threads=1");
  for (auto _ : state) {
    RTCScene scene = embree_scene(device, m);
    rtcReleaseScene(scene);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * m.faces.size()));
  state.counters["triangles"] = static_cast<double>(m.faces.size());
  rtcReleaseDevice(device);
}
#endif

// The scene entries, registered beside the fixed ones above.
const bool scene_benchmarks_registered = [] {
  for (const char* sc : kScenes) {
    const std::string name = sc;
    for (const char* rk : {"random", "camera"}) {
      const std::string rays = rk;
      benchmark::RegisterBenchmark(("bvh_first_hit/watertight/double/" + name + "/" + rays).c_str(),
                                   [=](benchmark::State& st) { BM_SceneFirstHit<DoubleKernel>(st, name, rays); })
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("bvh_first_hit/watertight/filtered/" + name + "/" + rays).c_str(),
                                   [=](benchmark::State& st) { BM_SceneFirstHit<FilteredKernel>(st, name, rays); })
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("bvh_first_hit/watertight/implicit/" + name + "/" + rays).c_str(),
                                   [=](benchmark::State& st) { BM_SceneFirstHit<ImplicitKernel>(st, name, rays); })
          ->Unit(benchmark::kMillisecond);
#if defined(SIGHTLINE_HAVE_EMBREE)
      benchmark::RegisterBenchmark(("bvh_first_hit/embree3-robust/float/" + name + "/" + rays).c_str(),
                                   [=](benchmark::State& st) { BM_EmbreeSceneFirstHit(st, name, rays); })
          ->Unit(benchmark::kMillisecond);
#endif
    }
    benchmark::RegisterBenchmark(("bvh_build/sightline/double/" + name).c_str(),
                                 [=](benchmark::State& st) { BM_SceneBuild<DoubleKernel>(st, name); })
        ->Unit(benchmark::kMillisecond);
#if defined(SIGHTLINE_HAVE_EMBREE)
    benchmark::RegisterBenchmark(("bvh_build/embree3-robust/float/" + name).c_str(),
                                 [=](benchmark::State& st) { BM_EmbreeSceneBuild(st, name); })
        ->Unit(benchmark::kMillisecond);
#endif
  }
  return true;
}();

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--sightline_measure") == 0) return measure(argc, argv);
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--sightline_costs") == 0) return paired_costs(static_cast<int>(flag(argc, argv, "rounds", 401)));
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
