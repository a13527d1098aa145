// Sectors and the PVS of every sector of a 10 × 10 grid of rooms (4 × 4 × 3, one 1 × 1
// window in the middle of every inner wall), per kernel, against the brute-force exact
// sampling of room-to-room visibility (fuzz/portal_oracle.hpp, 2 samples per pair of
// windows) that judges the pvs op. Quote ratios from one run, not seconds (docs/portals.md).
#include <benchmark/benchmark.h>

#include <sightline/fuzz/indoor_scenes.hpp>
#include <sightline/fuzz/portal_oracle.hpp>
#include <sightline/geom/kernel/kernels.hpp>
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

template <class K>
void BM_PvsEverySector(benchmark::State& state) {
  const K k;
  const gen::RoomGrid g = grid(int(state.range(0)));
  const auto walls = gen::to_scene(k, gen::room_grid_walls(g));
  const Box3<typename K::FT> box{{k.number(0.0), k.number(0.0), k.number(0.0)}, {k.number(g.nx * g.w), k.number(g.ny * g.d), k.number(g.h)}};
  std::size_t in_sets = 0, sequences = 0;
  for (auto _ : state) {
    const Sectors<K> s(k, walls, box);
    in_sets = 0, sequences = 0;
    for (std::size_t src = 0; src < s.sectors().size(); ++src) {
      const PvsResult r = potentially_visible_sectors(k, s, src);
      sequences += r.sequences;
      for (bool v : r.visible) in_sets += v;
    }
    benchmark::DoNotOptimize(in_sets);
  }
  state.counters["pvs_entries"] = double(in_sets);
  state.counters["sequences"] = double(sequences);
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

BENCHMARK_TEMPLATE(BM_PvsEverySector, DoubleKernel)->Arg(10)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_TEMPLATE(BM_PvsEverySector, FilteredKernel)->Arg(10)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_TEMPLATE(BM_PvsEverySector, ExactKernel)->Arg(10)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_SampledRoomVisibility)->Arg(10)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace sightline

BENCHMARK_MAIN();
