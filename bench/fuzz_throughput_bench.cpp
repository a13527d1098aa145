// Differential-campaign throughput: orient2d cases per second per core, for `double`
// against the exact answer (the filtered kernel), on one thread, generation included.
// Target (issue: differential fuzzing): at least 2 million cases per second per core.
#include <benchmark/benchmark.h>

#include <sightline/fuzz/engine/campaign.hpp>

namespace {

void run(benchmark::State& state, const char* op, const char* kernel, const char* families) {
  sightline::CampaignConfig cfg;
  cfg.op = &sightline::find_op(op);
  cfg.kernels = sightline::parse_kernel_list(kernel);
  cfg.cases = 1 << 20;
  cfg.jobs = 1;
  cfg.shrink = false;
  cfg.keep_failures = 0;
  if (std::string(families) == "random") cfg.families = {0};
  std::uint64_t cases = 0;
  for (auto _ : state) {
    const auto r = sightline::run_campaign(cfg);
    cases += r.cases_run;
    benchmark::DoNotOptimize(r.counts);
  }
  state.counters["cases_per_second"] = benchmark::Counter(static_cast<double>(cases), benchmark::Counter::kIsRate);
}

void BM_Orient2dDoubleVsExact_AllFamilies(benchmark::State& s) { run(s, "orient2d", "double", "all"); }
void BM_Orient2dDoubleVsExact_Random(benchmark::State& s) { run(s, "orient2d", "double", "random"); }
void BM_Orient3dDoubleVsExact_AllFamilies(benchmark::State& s) { run(s, "orient3d", "double", "all"); }
BENCHMARK(BM_Orient2dDoubleVsExact_AllFamilies)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Orient2dDoubleVsExact_Random)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Orient3dDoubleVsExact_AllFamilies)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
