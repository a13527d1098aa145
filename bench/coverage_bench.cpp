// Whole-picture coverage (issue 18's speed target): exact coverage of a 1024² picture of
// 10⁴ visible regions (geom/coverage/coverage_raster.hpp, composited by area) against 16×
// SSAA of the same picture (geom/coverage/sample_raster.hpp with the 4 × 4 grid, resolved
// by sample count), in the same kernel and the same run. Target: exact ≤ 10× SSAA 16.
// The regions are a triangulated 71 × 71 grid over the picture (10,082 triangles, interior
// vertices jittered by up to a third of a cell, so every edge is shared and slanted), one
// colour (three channels) each. After the runs the program prints the ratio per kernel.
//
//   coverage_bench [--benchmark_min_time=...]
#include <benchmark/benchmark.h>

#include <array>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <sightline/fuzz/rng.hpp>
#include <sightline/geom/coverage/coverage_raster.hpp>
#include <sightline/geom/coverage/sample_raster.hpp>
#include <sightline/geom/kernel/kernels.hpp>

namespace {

using namespace sightline;

constexpr int kSize = 1024, kCells = 71;

template <class K>
std::vector<CoverageRegion<typename K::FT, 3>> grid_regions(const K& k) {
  Rng rng(18);
  const double s = double(kSize) / kCells;
  std::vector<std::vector<Point2<typename K::FT>>> v(kCells + 1);
  for (int i = 0; i <= kCells; ++i)
    for (int j = 0; j <= kCells; ++j) {
      const bool inner = i > 0 && i < kCells && j > 0 && j < kCells;
      v[i].push_back({k.number(i * s + (inner ? rng.uniform(-s / 3, s / 3) : 0)), k.number(j * s + (inner ? rng.uniform(-s / 3, s / 3) : 0))});
    }
  std::vector<CoverageRegion<typename K::FT, 3>> out;
  auto colour = [&] { return std::array<typename K::FT, 3>{k.number(rng.uniform(0, 1)), k.number(rng.uniform(0, 1)), k.number(rng.uniform(0, 1))}; };
  for (int i = 0; i < kCells; ++i)
    for (int j = 0; j < kCells; ++j) {
      const auto &a = v[i][j], &b = v[i + 1][j], &c = v[i + 1][j + 1], &d = v[i][j + 1];
      out.push_back({{{a, b, c}}, colour()});
      out.push_back({{{a, c, d}}, colour()});
    }
  return out;
}

template <class K>
void BM_ExactCoverage(benchmark::State& state) {
  const K k;
  const auto regions = grid_regions(k);
  const std::array<typename K::FT, 3> white{k.one(), k.one(), k.one()};
  for (auto _ : state) {
    auto pic = rasterize_coverage(k, regions, kSize, kSize, white);
    benchmark::DoNotOptimize(pic.colour.data());
    state.counters["fragments"] = double(pic.fragments);
  }
  state.counters["regions"] = double(regions.size());
}

// 16× SSAA: each region's 4 × 4-grid masks, each pixel the count-weighted sum of colours.
template <class K>
void BM_Ssaa16(benchmark::State& state) {
  using FT = typename K::FT;
  const K k;
  const auto regions = grid_regions(k);
  const SamplePattern grid = sample_patterns::grid(4);
  const auto integers = coverage_integers(k, kSize);
  std::vector<FT> share;  // share[n] = n / 16
  for (int n = 0; n <= 16; ++n) share.push_back(FT(integers[n] / integers[16]));
  for (auto _ : state) {
    std::vector<std::array<FT, 3>> colour(std::size_t(kSize) * kSize, {k.zero(), k.zero(), k.zero()});
    std::vector<int> covered(colour.size(), 0);
    std::size_t fragments = 0;
    for (const auto& r : regions)
      for_each_region_sample_mask(k, r.rings, kSize, kSize, grid, integers, [&](int x, int y, const SampleMaskBits& m) {
        const std::size_t p = std::size_t(y) * kSize + x;
        const int n = int(m.count());
        for (int c = 0; c < 3; ++c) colour[p][c] = FT(colour[p][c] + FT(r.colour[c] * share[n]));
        covered[p] += n;
        ++fragments;
      });
    for (std::size_t p = 0; p < colour.size(); ++p)
      if (covered[p] < 16)
        for (int c = 0; c < 3; ++c) colour[p][c] = FT(colour[p][c] + share[16 - covered[p]]);
    benchmark::DoNotOptimize(colour.data());
    state.counters["fragments"] = double(fragments);
  }
  state.counters["regions"] = double(regions.size());
}

BENCHMARK(BM_ExactCoverage<FilteredKernel>)->Name("BM_ExactCoverage/filtered")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Ssaa16<FilteredKernel>)->Name("BM_Ssaa16/filtered")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ExactCoverage<DoubleKernel>)->Name("BM_ExactCoverage/double")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Ssaa16<DoubleKernel>)->Name("BM_Ssaa16/double")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ExactCoverage<ExactKernel>)->Name("BM_ExactCoverage/exact")->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_Ssaa16<ExactKernel>)->Name("BM_Ssaa16/exact")->Unit(benchmark::kMillisecond)->Iterations(1);

// The console output, and each run's CPU time kept for the ratio printed at the end.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, double> cpu;
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const auto& r : runs)
      if (r.run_type == Run::RT_Iteration) {
        const std::string name = r.benchmark_name();  // "BM_X/kernel", maybe with "/iterations:1"
        cpu[name.substr(0, name.find('/', name.find('/') + 1))] = r.GetAdjustedCPUTime();
      }
  }
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  std::printf("\nexact coverage / 16x SSAA, CPU time, same run (target <= 10):\n");
  for (const char* kernel : {"filtered", "double", "exact"}) {
    const auto e = reporter.cpu.find(std::string("BM_ExactCoverage/") + kernel), s = reporter.cpu.find(std::string("BM_Ssaa16/") + kernel);
    if (e != reporter.cpu.end() && s != reporter.cpu.end()) std::printf("  %-9s %.2f\n", kernel, e->second / s->second);
  }
  return 0;
}
