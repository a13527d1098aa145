// Differential-campaign throughput: orient2d cases per second per core, for `double`
// against the exact answer (the filtered kernel), on one thread, generation included.
// Target (issue: differential fuzzing): at least 2 million cases per second per core.
// Subjects (docs/subjects.md): orient2d cases per second through the C++ subject program
// examples/subjects/orient2d_subject.cpp behind pipes (target: at least 50,000 per second on
// one core), and through sightline::fuzz::check's in-process callable.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string>

#include <sightline/fuzz/engine/campaign.hpp>
#include <sightline/fuzz/engine/subject.hpp>

namespace {

// One thread, no shrinking, no kept failures: cases per second of the campaign as configured.
sightline::CampaignConfig throughput_config(const char* op, std::uint64_t cases) {
  sightline::CampaignConfig cfg;
  cfg.op = &sightline::find_op(op);
  cfg.cases = cases;
  cfg.jobs = 1;
  cfg.shrink = false;
  cfg.keep_failures = 0;
  return cfg;
}

void measure(benchmark::State& state, const sightline::CampaignConfig& cfg) {
  std::uint64_t cases = 0;
  for (auto _ : state) {
    const auto r = sightline::run_campaign(cfg);
    cases += r.cases_run;
    benchmark::DoNotOptimize(r.counts);
  }
  state.counters["cases_per_second"] = benchmark::Counter(static_cast<double>(cases), benchmark::Counter::kIsRate);
}

void run(benchmark::State& state, const char* op, const char* kernel, const char* families) {
  sightline::CampaignConfig cfg = throughput_config(op, 1 << 20);
  cfg.kernels = sightline::parse_kernel_list(kernel);
  if (std::string(families) == "random") cfg.families = {0};
  measure(state, cfg);
}

// The naive double orient2d as a callable subject (the same formula as the C++ subject program).
nlohmann::json naive_orient2d(const nlohmann::json& request) {
  double v[6];
  for (int i = 0; i < 6; ++i) {
    const auto& x = request.at("points").at(i / 2).at(i % 2);
    v[i] = x.is_string() ? std::strtod(x.get_ref<const std::string&>().c_str(), nullptr) : x.get<double>();
  }
  const double det = (v[2] - v[0]) * (v[5] - v[1]) - (v[3] - v[1]) * (v[4] - v[0]);
  return {{"ok", true}, {"sign", (det > 0) - (det < 0)}};
}

void run_subject(benchmark::State& state, sightline::AnswerSource& subject) {
  sightline::CampaignConfig cfg = throughput_config("orient2d", 1 << 17);
  cfg.subjects = {&subject};
  measure(state, cfg);
}

void BM_Orient2dSubject_CppProcess(benchmark::State& s) {
#ifdef SIGHTLINE_ORIENT2D_SUBJECT
  sightline::SubjectOptions o;
  o.command = SIGHTLINE_ORIENT2D_SUBJECT;
  o.name = "cpp";
  sightline::Subject subject(o);
  run_subject(s, subject);
#else
  s.SkipWithError("built without the examples (no orient2d_subject program)");
#endif
}
void BM_Orient2dSubject_Callable(benchmark::State& s) {
  sightline::CallableSubject subject("callable", naive_orient2d);
  run_subject(s, subject);
}
BENCHMARK(BM_Orient2dSubject_CppProcess)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Orient2dSubject_Callable)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Orient2dDoubleVsExact_AllFamilies(benchmark::State& s) { run(s, "orient2d", "double", "all"); }
void BM_Orient2dDoubleVsExact_Random(benchmark::State& s) { run(s, "orient2d", "double", "random"); }
void BM_Orient3dDoubleVsExact_AllFamilies(benchmark::State& s) { run(s, "orient3d", "double", "all"); }
BENCHMARK(BM_Orient2dDoubleVsExact_AllFamilies)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Orient2dDoubleVsExact_Random)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Orient3dDoubleVsExact_AllFamilies)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
