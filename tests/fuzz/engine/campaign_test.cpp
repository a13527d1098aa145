// fuzz/engine/campaign.cpp: campaigns are deterministic, shardable and find what they must.
#include <gtest/gtest.h>

#include <sightline/fuzz/engine/campaign.hpp>
#include <sightline/fuzz/engine/shrink.hpp>
#include <sightline/predicates/error.hpp>

namespace sightline {
namespace {

CampaignConfig config(const std::string& op, const std::string& kernels, std::uint64_t cases) {
  CampaignConfig c;
  c.op = &find_op(op);
  c.kernels = parse_kernel_list(kernels);
  c.cases = cases;
  c.seed = 11;
  return c;
}

// Ops whose cases build and judge whole scenes (BSP trees, depth sorts) cost milliseconds a
// case: fewer cases. Their outcomes are constructions, so only kernels with exact
// constructions must agree; and the painter's sort is a heuristic that misorders under
// exact kernels too (what its op measures).
bool scene_op(const Op& op) { return op.section() == "BSP trees and depth sort"; }

std::size_t tag_index(const CampaignResult& r, const std::string& tag) {
  return static_cast<std::size_t>(std::find(r.tag_names.begin(), r.tag_names.end(), tag) - r.tag_names.begin());
}

TEST(Campaign, DoubleFlipsOrient2dSignsAndFilteredNever) {
  auto cfg = config("orient2d", "double,filtered", 300000);
  cfg.jobs = 2;
  const CampaignResult r = run_campaign(cfg);
  ASSERT_EQ(r.cases_run, 300000u);
  const std::size_t flip = tag_index(r, "sign-flip"), nonzero = tag_index(r, "false-nonzero");
  EXPECT_GT(r.tag_total(0, flip), 0u) << "double must show sign flips on near-degenerate inputs";
  EXPECT_GT(r.tag_total(0, nonzero), 0u) << "double must call exactly collinear points non-collinear";
  for (std::size_t t = 0; t < r.tag_names.size(); ++t) EXPECT_EQ(r.tag_total(1, t), 0u) << r.tag_names[t];
  // Random inputs: the double kernel is right (the filter would have decided).
  for (std::size_t t = 0; t < r.tag_names.size(); ++t) EXPECT_EQ(r.counts[0][0].tags[t], 0u);
}

// Ops built on constructions (hit points, offsets) round them under cgal-epick as filtered
// does, so only the kernels with exact constructions must agree there; their cases also
// cost more, so fewer of them run.
TEST(Campaign, EveryOpExactKernelsAgree) {
  for (const auto& op : ops()) {
    // painter is a heuristic: it misorders samples even in exact arithmetic (measured, not a bug).
    if (op->name() == "painter") continue;
    const bool predicates = op->section() == "Predicates";
    const char* kernels = predicates ? "exact,cgal-epeck,cgal-epick" : "exact,cgal-epeck";
    auto cfg = config(op->name(), kernels, predicates ? 6000 : scene_op(*op) ? 60 : 300);
    const CampaignResult r = run_campaign(cfg);
    for (std::size_t k = 0; k < r.kernel_names.size(); ++k)
      for (const auto& c : r.counts[k]) EXPECT_EQ(c.failing, 0u) << op->name() << " " << r.kernel_names[k];
  }
}

TEST(Campaign, EveryOpShowsFloatFailuresOnDegenerateInputs) {
  for (const auto& op : ops()) {
    // Construction ops compare against exact constructions (costly): fewer cases suffice.
    const std::uint64_t n = op->section() == "Predicates" ? 30000 : scene_op(*op) ? 150 : 3000;
    const CampaignResult r = run_campaign(config(op->name(), "float", n));
    std::uint64_t failing = 0;
    for (const auto& c : r.counts[0]) failing += c.failing;
    if (op->exact_in_every_kernel()) EXPECT_EQ(failing, 0u) << op->name();
    // first_hit is not exact in every kernel (rounded depths can swap two surfaces closer
    // than their error bound), but its families, rays through shared features of closed
    // meshes, have no such pair: watertight decides them exactly, and 0 of 30,000 fail in
    // float (docs/rays.md). Its rate is measured here, neither required nor forbidden.
    else if (op->name() != "first_hit") EXPECT_GT(failing, 0u) << op->name();
  }
}

TEST(Campaign, DeterministicAcrossJobsAndShards) {
  auto one = config("orient3d", "double,float", 40000);
  one.jobs = 1;
  auto two = one;
  two.jobs = 2;
  const CampaignResult a = run_campaign(one), b = run_campaign(two);
  EXPECT_EQ(a.summary_json()["counts"], b.summary_json()["counts"]);
  auto s0 = one, s1 = one;
  s0.shards = s1.shards = 2;
  s1.shard = 1;
  CampaignResult merged = run_campaign(s0);
  merged.merge(run_campaign(s1));
  EXPECT_EQ(merged.cases_run, a.cases_run);
  EXPECT_EQ(merged.summary_json()["counts"], a.summary_json()["counts"]);
}

TEST(Campaign, SummaryRoundTripsThroughJson) {
  const CampaignResult r = run_campaign(config("dot_sign", "float,double", 20000));
  const CampaignResult back = CampaignResult::from_summary_json(r.summary_json());
  EXPECT_EQ(back.summary_json(), r.summary_json());
  EXPECT_THROW(CampaignResult::from_summary_json(nlohmann::json{{"op", 1}}), Error);
}

TEST(Campaign, MinimalCounterexamplesStillFail) {
  const Op& op = find_op("orient2d");
  const CampaignResult r = run_campaign(config("orient2d", "double", 100000));
  ASSERT_FALSE(r.minimal.empty());
  for (const auto& m : r.minimal) {
    std::uint32_t mask = 0;
    op.differential(parse_kernel(r.kernel_names[m.kernel]), m.input.data(), 1, &mask);
    EXPECT_NE(mask & (1u << m.tag), 0u) << r.tag_names[m.tag];
    const auto original = std::find_if(r.failures.begin(), r.failures.end(),
                                       [&](const FailureRecord& f) { return f.kernel == m.kernel && f.tag == m.tag; });
    ASSERT_NE(original, r.failures.end());
    EXPECT_LE(case_complexity(m.input), case_complexity(original->input));
  }
}

TEST(Campaign, BadConfigurationsAreErrors) {
  auto cfg = config("orient2d", "double", 10);
  cfg.shard = 2;
  cfg.shards = 2;
  EXPECT_THROW(run_campaign(cfg), Error);
  EXPECT_THROW(parse_kernel_list("double,,float"), Error);
  EXPECT_THROW(find_op("no-such-op"), Error);
}

TEST(Campaign, StopFlagStopsCleanly) {
  std::atomic<bool> stop{true};
  auto cfg = config("orient2d", "double", 1000000);
  cfg.stop = &stop;
  const CampaignResult r = run_campaign(cfg);
  EXPECT_TRUE(r.interrupted);
  EXPECT_LT(r.cases_run, 1000000u);
}

}  // namespace
}  // namespace sightline
