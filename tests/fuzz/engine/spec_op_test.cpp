// Every op of the registry is a spec (fuzz/engine/spec_op.hpp) and judges an eval answer,
// the JSON any subject returns, with the same judge as the campaign's own kernels: on
// generated cases of every family, judging eval's answers (sightline eval's JSON lines,
// judged as a subject's replies against Op::reference_answer) gives the tags that
// differential() gives.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include <sightline/fuzz/engine/campaign.hpp>
#include <sightline/fuzz/engine/eval.hpp>
#include <sightline/fuzz/engine/op.hpp>
#include <sightline/fuzz/engine/subject.hpp>
#include <sightline/fuzz/tags.hpp>
#include <sightline/predicates/error.hpp>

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

// Whether the op is a spec yet (the others throw internal).
bool judges_answers(const Op& op, const double* c) {
  try {
    op.judge_answer(c, nlohmann::json::object(), nlohmann::json{{"error", "degenerate"}});
    return true;
  } catch (const Error& e) {
    return e.code() != ErrorCode::internal;
  }
}

int cases_per_family(const Op& op) {
  switch (op.case_cost()) {
    case Op::Cost::predicate: return 300;
    case Op::Cost::construction: return 60;
    case Op::Cost::scene: return 6;
  }
  return 0;
}

TEST(SpecOp, JudgingEvalAnswersGivesTheCampaignsTagsOnEveryFamily) {
  int ops_judged = 0, ops_tagged = 0;
  for (const auto& op : ops()) {
    SCOPED_TRACE(op->name());
    std::vector<double> c(op->case_size());
    if (!judges_answers(*op, c.data())) continue;
    ++ops_judged;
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
  EXPECT_GT(2 * ops_tagged, ops_judged);
}

TEST(SpecOp, AnAnswerOfTheWrongShapeIsABadArgument) {
  for (const auto& op : ops()) {
    std::vector<double> c(op->case_size());
    if (!judges_answers(*op, c.data())) continue;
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
    if (!judges_answers(*op, c.data())) continue;
    Rng rng(7);
    op->generate(0, rng, c.data());
    const auto exact = op->reference_answer(c.data());
    if (exact.contains("error") && exact["error"].is_string()) continue;
    EXPECT_NE(op->judge_answer(c.data(), nlohmann::json{{"error", "non_finite_result"}}, exact), 0u) << op->name();
  }
}

}  // namespace
}  // namespace sightline
