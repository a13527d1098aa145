// Sectors and the PVS of every sector of a 10 × 10 grid of rooms (4 × 4 × 3, one 1 × 1
// window in the middle of every inner wall), per kernel, against the brute-force exact
// sampling of room-to-room visibility (fuzz/portal_oracle.hpp, 2 samples per pair of
// windows) that judges the pvs op; and portal rendering of that grid (portal_render/grid10/
// <kernel>: eight viewers along the diagonal, each looking across the grid, polygon clip
// regions; /rectangle the screen-rectangle regions). BM_PvsEverySector<FilteredKernel, true>
// adds Teller's stabbing-line LP to every sequence. Quote ratios from one run, not seconds
// (docs/portals.md).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <string>

#include <sightline/fuzz/indoor_scenes.hpp>
#include <sightline/fuzz/portal_oracle.hpp>
#include <sightline/geom/kernel/kernels.hpp>
#include <sightline/geom/portal/portal_render.hpp>
#include <sightline/geom/portal/pvs.hpp>
#include <sightline/geom/portal/sectors.hpp>

namespace sightline {
namespace {

gen::RoomGrid grid(int n) {
  gen::RoomGrid g;
  g.nx = g.ny = n, g.w = g.d = 4, g.h = 3;
  for (std::size_t i = 0; i < gen::inner_walls(g).size(); ++i) g.openings.push_back({1.5, 2.5, 1, 2});
  return g;
}

template <class K, bool StabbingLines = false>
void BM_PvsEverySector(benchmark::State& state) {
  const K k;
  PvsOptions options;
  options.stabbing_lines = StabbingLines;
  const gen::RoomGrid g = grid(int(state.range(0)));
  const auto walls = gen::to_scene(k, gen::room_grid_walls(g));
  const Box3<typename K::FT> box{{k.number(0.0), k.number(0.0), k.number(0.0)}, {k.number(g.nx * g.w), k.number(g.ny * g.d), k.number(g.h)}};
  std::size_t in_sets = 0, sequences = 0, refuted = 0;
  for (auto _ : state) {
    const Sectors<K> s(k, walls, box);
    in_sets = 0, sequences = 0, refuted = 0;
    for (std::size_t src = 0; src < s.sectors().size(); ++src) {
      const PvsResult r = potentially_visible_sectors(k, s, src, options);
      sequences += r.sequences;
      refuted += r.stabbing_rejected;
      for (bool v : r.visible) in_sets += v;
    }
    benchmark::DoNotOptimize(in_sets);
  }
  state.counters["pvs_entries"] = double(in_sets);
  state.counters["sequences"] = double(sequences);
  if (StabbingLines) state.counters["lp_refuted"] = double(refuted);
}

void BM_SampledRoomVisibility(benchmark::State& state) {
  const gen::RoomGrid g = grid(int(state.range(0)));
  std::size_t seen = 0;
  for (auto _ : state) {
    const auto v = oracle::sampled_room_visibility(g, 2, 1);
    seen = 0;
    for (const auto& row : v.seen)
      for (bool b : row) seen += b;
    benchmark::DoNotOptimize(seen);
  }
  state.counters["pairs_seen"] = double(seen);
}

// Eight viewers in the rooms (i, i) of the diagonal, off the room's centre, looking north-east
// with a 90-degree field of view (4:3), up +z: each sees through a few dozen windows.
template <class K>
std::vector<PortalCamera<typename K::FT>> diagonal_viewers(const K& k) {
  std::vector<PortalCamera<typename K::FT>> out;
  const double r = std::sqrt(0.5);
  for (int i = 0; i < 8; ++i) {
    auto n = [&](double x) { return k.number(x); };
    const double e = 4.0 * i + 1.25;
    out.push_back({{n(e), n(e + 0.5), n(1.5)}, {n(r), n(-r), n(0)}, {n(0), n(0), n(1)}, {n(r), n(r), n(0)}, n(4.0 / 3), n(1), n(1.0 / 128)});
  }
  return out;
}

template <class K>
void BM_PortalRender(benchmark::State& state, ClipRegion region) {
  const K k;
  const gen::RoomGrid g = grid(10);
  const Sectors<K> s = gen::room_grid_sectors(k, g);
  const auto cams = diagonal_viewers(k);
  PortalRenderOptions o;
  o.region = region;
  std::size_t drawn = 0, visits = 0, depth = 0;
  for (auto _ : state) {
    drawn = 0, visits = 0, depth = 0;
    for (const auto& cam : cams) {
      const auto r = portal_render(k, s, cam, o);
      drawn += r.drawn_pairs().size(), visits += r.visits.size(), depth = std::max(depth, r.depth);
    }
    benchmark::DoNotOptimize(drawn);
  }
  state.counters["drawn_pairs"] = double(drawn);
  state.counters["visits"] = double(visits);
  state.counters["depth"] = double(depth);
}

template <class K>
void register_portal_render(const char* kernel) {
  benchmark::RegisterBenchmark((std::string("portal_render/grid10/") + kernel).c_str(), BM_PortalRender<K>, ClipRegion::polygon)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark((std::string("portal_render/grid10/") + kernel + "/rectangle").c_str(), BM_PortalRender<K>, ClipRegion::rectangle)
      ->Unit(benchmark::kMillisecond);
}

BENCHMARK_TEMPLATE(BM_PvsEverySector, DoubleKernel)->Arg(10)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_TEMPLATE(BM_PvsEverySector, FilteredKernel)->Arg(10)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_TEMPLATE(BM_PvsEverySector, ExactKernel)->Arg(10)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_TEMPLATE(BM_PvsEverySector, FilteredKernel, true)->Arg(10)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_SampledRoomVisibility)->Arg(10)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace sightline

int main(int argc, char** argv) {
  // After the PVS benchmarks: double and filtered (the ratio quoted), then exact and float.
  sightline::register_portal_render<sightline::DoubleKernel>("double");
  sightline::register_portal_render<sightline::FilteredKernel>("filtered");
  sightline::register_portal_render<sightline::ExactKernel>("exact");
  sightline::register_portal_render<sightline::FloatKernel>("float");
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
