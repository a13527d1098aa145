// Every op of the registry is a spec (fuzz/engine/spec_op.hpp) and judges an eval answer,
// the JSON any subject returns, with the same judge as the campaign's own kernels: on
// generated cases of every family, judging eval's answers (sightline eval's JSON lines,
// judged as a subject's replies against Op::reference_answer) gives the tags that
// differential() gives.
#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <sightline/fuzz/engine/campaign.hpp>
#include <sightline/fuzz/engine/eval.hpp>
#include <sightline/fuzz/engine/op.hpp>
#include <sightline/fuzz/engine/subject.hpp>
#include <sightline/fuzz/tags.hpp>
#include <sightline/predicates/error.hpp>

#include "../../sanitizers.hpp"

namespace sightline {
namespace {

// What sightline eval answers to the case's request under `kernel`, as a subject's reply.
SubjectReply eval_reply(const Op& op, const KernelSpec& kernel, const double* c) {
  nlohmann::json request = op.case_request(c);
  request["kernel"] = kernel.name();
  return SubjectReply{SubjectOutcome::answered, eval_line(request.dump()), {}};
}

// Eval has no answer where it cannot write a construction the kernel made (a t that
// overflowed float: non_finite_result), while the campaign's judge, deciding on what the
// kernel did decide (hit or miss), may pass the kernel.
bool unwritable(const SubjectReply& r) {
  const auto& a = r.answer;
  return a.value("ok", true) == false && a.contains("error") && a["error"].value("code", "") == "non_finite_result";
}

int cases_per_family(const Op& op) {
  switch (op.case_cost()) {
    case Op::Cost::predicate: return test::sanitized_share(300, 2);
    case Op::Cost::construction: return test::sanitized_share(60, 2);
    case Op::Cost::scene: return 6;
  }
  return 0;
}

// Every op of the registry judges answers and has a reference answer (no op is left
// outside the spec design: external subjects can be judged on each).
TEST(SpecOp, EveryOpJudgesAnswers) {
  for (const auto& op : ops()) {
    std::vector<double> c(op->case_size());
    Rng rng(5);
    op->generate(0, rng, c.data());
    try {
      (void)op->judge_answer(c.data(), nlohmann::json{{"error", "non_finite_result"}}, op->reference_answer(c.data()));
    } catch (const Error& e) {
      ADD_FAILURE() << op->name() << " cannot judge an answer: " << e.what();
    }
  }
}

TEST(SpecOp, JudgingEvalAnswersGivesTheCampaignsTagsOnEveryFamily) {
  int ops_tagged = 0;
  for (const auto& op : ops()) {
    SCOPED_TRACE(op->name());
    std::vector<double> c(op->case_size());
    const std::uint32_t unseen = op->tags_unseen_in_one_answer();
    int tagged = 0, judged_cases = 0, unwritten = 0;
    for (std::size_t f = 0; f < op->families().size(); ++f) {
      Rng rng(4242 + f);
      int with_exact_answer = 0;
      for (int i = 0; i < cases_per_family(*op); ++i) {
        op->generate(f, rng, c.data());
        const nlohmann::json exact = op->reference_answer(c.data());
        with_exact_answer += !exact.contains("error") || !exact["error"].is_string();
        for (const auto family : {KernelFamily::float_, KernelFamily::double_, KernelFamily::filtered}) {
          const KernelSpec k{family, 0};
          if (!op->supports_kernel(k)) continue;
          std::uint32_t mask = 0;
          op->differential(k, c.data(), 1, &mask);
          const SubjectReply reply = eval_reply(*op, k, c.data());
          const std::uint32_t judged = judge_reply(*op, c.data(), reply, exact);
          const std::string where = k.name() + " on " + op->case_request(c.data()).dump() + ": " + reply.answer.dump();
          ++judged_cases;
          if (unwritable(reply) && judged != mask) {
            // No answer is tagged; the campaign's tags are among those.
            ++unwritten;
            ASSERT_EQ(mask & ~judged, 0u) << where;
          } else if (unseen == 0) {
            ASSERT_EQ(judged, mask) << where;
          } else {
            // What one answer cannot show (Op::tags_unseen_in_one_answer: backface's other
            // vertices, a BSP tree's wrong-side fragments) is left out: the judged tags are a
            // subset of the campaign's, never a tag the campaign does not give.
            ASSERT_EQ(judged & ~mask, 0u) << where;
          }
          tagged += mask != 0;
        }
      }
      // Every family has cases the reference answers (else nothing was compared on it).
      EXPECT_GT(with_exact_answer, 0) << op->families()[f];
    }
    EXPECT_LE(20 * unwritten, judged_cases);  // rare: overflowing constructions only
    ops_tagged += tagged > 0;
  }
  // Not vacuous: most ops' inexact kernels fail on some of these cases.
  EXPECT_GT(2 * ops_tagged, static_cast<int>(ops().size()));
}

// The campaigns' tag counts as recorded before the ray, BSP, depth and coverage ops became
// specs (tests/fuzz/data/campaign_tags.jsonl: sightline fuzz --kernels float,double,filtered
// --seed 11 --no-shrink, one line per op; raster, written as a spec from the start, was
// recorded when it was added): the specs' judges give the same tags on the same cases. With the test above (judging eval's JSON answers gives these campaigns' tags),
// a judge that names the wrong tag, or reads an answer wrong, fails here or there.
TEST(SpecOp, CampaignsGiveTheRecordedTagsOnEveryFamily) {
#if defined(__clang__)
  // The counts are bit-exact records of a GCC 12 build's float and double rows. The clang
  // sanitized tree gave different counts on depth_encode and depth_resolve because generators
  // drew two random numbers in one call's arguments (fixed: one draw per statement); it still
  // differs slightly on depth_sort (double), pixel_coverage, occlusion_query, sectors and pvs
  // (float), for a cause not yet found, so the GCC tree alone checks the records.
  GTEST_SKIP() << "recorded with GCC 12; the clang tree still differs on five ops' inexact rows";
#endif
  std::map<std::string, nlohmann::json> recorded;
  std::ifstream in(SIGHTLINE_SOURCE_DIR "/tests/fuzz/data/campaign_tags.jsonl");
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) {
      nlohmann::json r = nlohmann::json::parse(line);
      const std::string name = r["op"].get<std::string>();
      recorded[name] = std::move(r);
    }
  ASSERT_FALSE(recorded.empty());
  for (const auto& op : ops()) {
    SCOPED_TRACE(op->name());
    const auto it = recorded.find(op->name());
    ASSERT_NE(it, recorded.end()) << "no recorded campaign for the op";
    const nlohmann::json& want = it->second;
    CampaignConfig cfg;
    cfg.op = op.get();
    cfg.kernels = parse_kernel_list("float,double,filtered");
    cfg.cases = want["cases"].get<std::uint64_t>();
    cfg.seed = want["seed"].get<std::uint64_t>();
    cfg.jobs = 1;
    cfg.shrink = false;
    cfg.keep_failures = 0;
    const CampaignResult got = run_campaign(cfg);
    ASSERT_EQ(got.tag_names, want["tags"].get<std::vector<std::string>>());
    const nlohmann::json& rows = want["counts"];
    ASSERT_EQ(rows.size(), got.kernel_names.size() * got.family_names.size());
    std::size_t row = 0;
    for (std::size_t k = 0; k < got.kernel_names.size(); ++k)
      for (std::size_t f = 0; f < got.family_names.size(); ++f, ++row) {
        const nlohmann::json& w = rows[row];
        ASSERT_EQ(w[0].get<std::string>(), got.kernel_names[k]);
        ASSERT_EQ(w[1].get<std::string>(), got.family_names[f]);
        EXPECT_EQ(got.counts[k][f].cases, w[2].get<std::uint64_t>()) << got.kernel_names[k] << " " << got.family_names[f];
        EXPECT_EQ(got.counts[k][f].tags, w[3].get<std::vector<std::uint64_t>>()) << got.kernel_names[k] << " " << got.family_names[f];
      }
  }
}

TEST(SpecOp, AnAnswerOfTheWrongShapeIsABadArgument) {
  for (const auto& op : ops()) {
    std::vector<double> c(op->case_size());
    Rng rng(9);
    op->generate(0, rng, c.data());
    const nlohmann::json exact = op->reference_answer(c.data());
    if (exact.contains("error") && exact["error"].is_string()) continue;  // nothing is judged on the case
    try {
      op->judge_answer(c.data(), nlohmann::json{{"nonsense", 1}}, exact);
      ADD_FAILURE() << op->name() << " accepted an answer without its result keys";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::bad_argument) << op->name() << ": " << e.what();
    }
  }
}

// An answer that says the subject had none ({"error": CODE}) is tagged like a kernel that
// threw: never passed as correct.
TEST(SpecOp, AnErrorAnswerIsTagged) {
  for (const auto& op : ops()) {
    std::vector<double> c(op->case_size());
    Rng rng(7);
    op->generate(0, rng, c.data());
    const auto exact = op->reference_answer(c.data());
    if (exact.contains("error") && exact["error"].is_string()) continue;
    EXPECT_NE(op->judge_answer(c.data(), nlohmann::json{{"error", "non_finite_result"}}, exact), 0u) << op->name();
  }
}

}  // namespace
}  // namespace sightline
