// fuzz/engine/campaign.cpp: campaigns are deterministic, shardable and find what they must.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <stdexcept>

#include <sightline/fuzz/engine/campaign.hpp>
#include <sightline/fuzz/engine/eval.hpp>
#include <sightline/fuzz/engine/shrink.hpp>
#include <sightline/predicates/error.hpp>

#include "../../sanitizers.hpp"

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

// Cases per op, by the op's declared cost (Op::case_cost): a predicate case costs
// microseconds, a construction tens of them, a whole scene (BSP trees, depth sorts)
// milliseconds.
std::uint64_t cases_for(const Op& op, std::uint64_t predicate, std::uint64_t construction, std::uint64_t scene) {
  switch (op.case_cost()) {
    case Op::Cost::predicate: return predicate;
    case Op::Cost::construction: return construction;
    case Op::Cost::scene: return scene;
  }
  return scene;
}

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
    // Heuristics (the painter's sort) misorder even in exact arithmetic: measured, not a bug.
    if (!op->exact_under_exact_kernels()) continue;
    const char* kernels = op->answers_are_predicates() ? "exact,cgal-epeck,cgal-epick" : "exact,cgal-epeck";
    auto cfg = config(op->name(), kernels, test::sanitized_share<std::uint64_t>(cases_for(*op, 6000, 300, 60), 2));
    const CampaignResult r = run_campaign(cfg);
    for (std::size_t k = 0; k < r.kernel_names.size(); ++k)
      for (const auto& c : r.counts[k]) EXPECT_EQ(c.failing, 0u) << op->name() << " " << r.kernel_names[k];
  }
}

TEST(Campaign, EveryOpShowsFloatFailuresOnDegenerateInputs) {
  for (const auto& op : ops()) {
    // Construction ops compare against exact constructions (costly): fewer cases suffice.
    const CampaignResult r = run_campaign(config(op->name(), "float", cases_for(*op, 30000, 3000, 150)));
    std::uint64_t failing = 0;
    for (const auto& c : r.counts[0]) failing += c.failing;
    if (op->exact_in_every_kernel()) {
      EXPECT_EQ(failing, 0u) << op->name();
    } else if (op->float_fails_on_its_families()) {
      // Ops whose families float decides (float_fails_on_its_families false, first_hit)
      // are measured here, neither required nor forbidden to fail.
      EXPECT_GT(failing, 0u) << op->name();
    }
  }
}

// The metadata the tests above rely on is declared by the ops, consistently.
TEST(Campaign, OpMetadataIsConsistent) {
  std::size_t predicates = 0, scenes = 0, heuristics = 0;
  for (const auto& op : ops()) {
    SCOPED_TRACE(op->name());
    predicates += op->case_cost() == Op::Cost::predicate;
    scenes += op->case_cost() == Op::Cost::scene;
    heuristics += !op->exact_under_exact_kernels();
    // Predicate answers are signs: their reference is the kernel's exact-predicate
    // counterpart, and they cost a predicate's time.
    EXPECT_EQ(op->answers_are_predicates(), op->case_cost() == Op::Cost::predicate);
    if (op->exact_in_every_kernel()) {
      EXPECT_FALSE(op->float_fails_on_its_families());
    }
    if (!op->exact_under_exact_kernels()) {
      EXPECT_FALSE(op->exact_in_every_kernel());
    }
  }
  EXPECT_GT(predicates, 0u);
  EXPECT_GT(scenes, 0u);
  EXPECT_GT(heuristics, 0u);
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
  merged.merge_shard(run_campaign(s1));
  EXPECT_EQ(merged.cases_run, a.cases_run);
  EXPECT_EQ(merged.summary_json()["counts"], a.summary_json()["counts"]);
}

// fuzz merge adds disjoint shards of one campaign; anything else would count cases twice or
// mix campaigns, and is refused with an error naming the mismatch.
TEST(Campaign, MergeRefusesWhatIsNotDisjointShardsOfOneCampaign) {
  auto base = config("orient2d", "double", 4000);
  base.shards = 2;
  auto other_shard = base;
  other_shard.shard = 1;
  const CampaignResult s0 = run_campaign(base), s1 = run_campaign(other_shard);
  auto expect_refused = [](CampaignResult into, const CampaignResult& from, const std::string& says) {
    try {
      into.merge_shard(from);
      ADD_FAILURE() << "merged although " << says;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::bad_argument);
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  expect_refused(s0, s0, "included twice");
  CampaignResult both = s0;
  both.merge_shard(s1);
  expect_refused(both, s1, "included twice");
  auto seed = other_shard;
  seed.seed = 12;
  expect_refused(s0, run_campaign(seed), "seeds differ");
  auto full = base;
  full.shards = 1;
  expect_refused(run_campaign(full), s1, "shard counts differ");
  auto fewer = other_shard;
  fewer.cases = 2000;
  expect_refused(s0, run_campaign(fewer), "planned case counts differ");
  auto kernels = other_shard;
  kernels.kernels = parse_kernel_list("float");
  expect_refused(s0, run_campaign(kernels), "kernels differ");
  // What merged survives the round trip through summary.json and still refuses overlaps.
  const CampaignResult back = CampaignResult::from_summary_json(both.summary_json());
  EXPECT_EQ(back.shards_included, (std::vector<unsigned>{0, 1}));
  expect_refused(back, s0, "included twice");
}

// A failure record's `request` is a complete eval request: replayed through eval it gives
// the outcome the record shows.
TEST(Campaign, FailureRecordsCarryARequestThatEvalReplays) {
  const Op& op = find_op("orient2d");
  const CampaignResult r = run_campaign(config("orient2d", "double", 100000));
  ASSERT_FALSE(r.failures.empty());
  for (std::size_t i = 0; i < std::min<std::size_t>(r.failures.size(), 5); ++i) {
    const nlohmann::json rec = failure_json(op, r, r.failures[i]);
    const nlohmann::json answer = eval_line(rec.at("request").dump());
    ASSERT_TRUE(answer.at("ok").get<bool>()) << answer.dump();
    EXPECT_EQ(answer.at("sign"), rec.at("outcome").at("sign")) << rec.dump();
    EXPECT_NE(answer.at("sign"), rec.at("exact_outcome").at("sign")) << rec.dump();
  }
}

// With shrinking off, each (kernel, tag) still gets its first failure as a counterexample.
TEST(Campaign, NoShrinkKeepsTheFirstFailureAsTheCounterexample) {
  auto cfg = config("orient2d", "double", 100000);
  cfg.shrink = false;
  const CampaignResult r = run_campaign(cfg);
  ASSERT_FALSE(r.failures.empty());
  ASSERT_FALSE(r.minimal.empty());
  for (const auto& m : r.minimal) {
    const auto first = std::find_if(r.failures.begin(), r.failures.end(),
                                    [&](const FailureRecord& f) { return f.kernel == m.kernel && f.tag == m.tag; });
    ASSERT_NE(first, r.failures.end());
    EXPECT_EQ(m.index, first->index);
    EXPECT_EQ(m.input, first->input);
  }
}

// A subject is judged like a kernel: a callable computing orient2d with double's formula
// (independently written here) gets exactly the double kernel's counts on the same cases,
// and what it does wrong as a program is tagged, not fatal.
nlohmann::json naive_orient2d(const nlohmann::json& request) {
  double v[6];
  for (int i = 0; i < 6; ++i) {
    const auto& x = request.at("points").at(i / 2).at(i % 2);
    v[i] = x.is_string() ? std::strtod(x.get<std::string>().c_str(), nullptr) : x.get<double>();
  }
  const double det = (v[2] - v[0]) * (v[5] - v[1]) - (v[3] - v[1]) * (v[4] - v[0]);
  return {{"ok", true}, {"sign", (det > 0) - (det < 0)}};
}

TEST(Campaign, ASubjectIsJudgedLikeAKernel) {
  CallableSubject naive("naive", naive_orient2d);
  auto cfg = config("orient2d", "double", 60000);
  cfg.subjects = {&naive};
  cfg.jobs = 2;
  const CampaignResult r = run_campaign(cfg);
  ASSERT_EQ(r.kernel_names, (std::vector<std::string>{"double", "naive"}));
  ASSERT_EQ(r.tag_names.back(), "subject-bad-answer");
  EXPECT_GT(r.tag_total(0, tag_index(r, "sign-flip")), 0u);
  for (std::size_t f = 0; f < r.family_names.size(); ++f) {
    EXPECT_EQ(r.counts[1][f].cases, r.counts[0][f].cases);
    EXPECT_EQ(r.counts[1][f].tags, r.counts[0][f].tags) << r.family_names[f];
  }
  for (const auto& m : r.minimal) {
    if (m.kernel != 1) continue;
    EXPECT_TRUE(m.subject);
    // The shrunk counterexample still fails for the subject, by an independent judgement.
    const nlohmann::json got = naive_orient2d(find_op("orient2d").case_request(m.input.data()));
    const nlohmann::json exact = find_op("orient2d").outcome(parse_kernel("exact"), m.input.data());
    EXPECT_NE(got.at("sign"), exact.at("sign"));
  }
}

TEST(Campaign, WhatASubjectDoesWrongAsAProgramIsTagged) {
  std::atomic<int> calls{0};
  CallableSubject unruly("unruly", [&](const nlohmann::json& request) -> nlohmann::json {
    const int n = calls++;
    if (n % 7 == 3) throw std::runtime_error("boom");
    if (n % 7 == 5) return {{"ok", true}};                                   // no "sign"
    if (n % 7 == 6) return {{"ok", false}, {"error", {{"code", "degenerate"}}}};  // a typed refusal
    return naive_orient2d(request);
  });
  auto cfg = config("orient2d", "double", 700);
  cfg.kernels.clear();
  cfg.subjects = {&unruly};
  cfg.shrink = false;
  const CampaignResult r = run_campaign(cfg);
  EXPECT_EQ(r.tag_total(0, tag_index(r, "subject-crash")), 100u);
  EXPECT_EQ(r.tag_total(0, tag_index(r, "subject-bad-answer")), 100u);
  EXPECT_GT(r.tag_total(0, tag_index(r, "non-finite")), 0u);  // the refusal: the subject had no answer
  const auto crash = std::find_if(r.failures.begin(), r.failures.end(), [&](const FailureRecord& f) { return r.tag_names[f.tag] == "subject-crash"; });
  ASSERT_NE(crash, r.failures.end());
  EXPECT_NE(crash->detail.find("boom"), std::string::npos);
  const nlohmann::json rec = failure_json(find_op("orient2d"), r, *crash);
  EXPECT_EQ(rec.at("kernel"), "unruly");
  EXPECT_FALSE(rec.at("request").contains("kernel"));
}

// The Python subject of docs/subjects.md, through a real pipe, agrees with the double kernel.
TEST(Campaign, TheDocumentedPythonSubjectAgreesWithDouble) {
  SubjectOptions o;
  o.command = std::string("python3 ") + SIGHTLINE_SOURCE_DIR + "/examples/subjects/orient2d_subject.py";
  o.name = "python";
  Subject python(o);
  auto cfg = config("orient2d", "double", 20000);
  cfg.subjects = {&python};
  cfg.shrink = false;
  const CampaignResult r = run_campaign(cfg);
  for (std::size_t f = 0; f < r.family_names.size(); ++f) EXPECT_EQ(r.counts[1][f].tags, r.counts[0][f].tags) << r.family_names[f];
  EXPECT_EQ(python.starts(), 1u);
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
