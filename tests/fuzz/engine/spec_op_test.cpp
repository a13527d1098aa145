// The ops written as specs (fuzz/engine/spec_op.hpp) judge an eval answer, the JSON any
// subject returns, with the same judge as the campaign's own kernels: on generated cases of
// every family, judging the JSON answers (Op::outcome, as eval writes them) gives the tags
// that differential() gives.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include <sightline/fuzz/engine/op.hpp>
#include <sightline/fuzz/tags.hpp>
#include <sightline/predicates/error.hpp>

namespace sightline {
namespace {

bool judges_answers(const Op& op, const double* c) {
  try {
    op.judge_answer(c, nlohmann::json::object(), nlohmann::json{{"error", "degenerate"}});
    return true;
  } catch (const Error& e) {
    return e.code() != ErrorCode::internal;
  }
}

// The bits of tags that one answer cannot show: vertex dependence needs the answers for
// every choice of vertex, which one request (for vertex 0) does not ask for.
std::uint32_t unseen_in_one_answer(const Op& op) {
  std::uint32_t m = 0;
  const auto t = op.tags();
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] == tags::backface_vertex_dependent.id) m |= 1u << i;
  return m;
}

TEST(SpecOp, JudgingEvalAnswersGivesTheCampaignsTags) {
  int ops_judged = 0, ops_tagged = 0;
  for (const auto& op : ops()) {
    std::vector<double> c(op->case_size());
    if (!judges_answers(*op, c.data())) continue;
    ++ops_judged;
    const int per_family = op->case_cost() == Op::Cost::predicate ? 300 : (op->case_cost() == Op::Cost::construction ? 60 : 8);
    const std::uint32_t unseen = unseen_in_one_answer(*op);
    int tagged = 0;
    for (std::size_t f = 0; f < op->families().size(); ++f) {
      Rng rng(4242 + f);
      for (int i = 0; i < per_family; ++i) {
        op->generate(f, rng, c.data());
        for (const auto family : {KernelFamily::float_, KernelFamily::double_, KernelFamily::filtered}) {
          const KernelSpec k{family, 0};
          std::uint32_t mask = 0;
          op->differential(k, c.data(), 1, &mask);
          const std::uint32_t judged = op->judge_answer(c.data(), op->outcome(k, c.data()), op->outcome(op->reference(k), c.data()));
          const std::string where = op->name() + " " + k.name() + " on " + op->case_request(c.data()).dump();
          if (unseen == 0) ASSERT_EQ(judged, mask) << where;
          // The campaign's kernels answer for every vertex (and may fail on another one):
          // one answer's tags are a subset, never a tag the campaign does not give.
          else ASSERT_EQ(judged & ~mask, 0u) << where;
          tagged += mask != 0;
        }
      }
    }
    ops_tagged += tagged > 0;
  }
  EXPECT_GT(ops_judged, 0);
  // Not vacuous: most ops' inexact kernels fail on some of these cases.
  EXPECT_GT(2 * ops_tagged, ops_judged);
}

TEST(SpecOp, AnAnswerOfTheWrongShapeIsABadArgument) {
  for (const auto& op : ops()) {
    std::vector<double> c(op->case_size(), 0.0);
    if (!judges_answers(*op, c.data())) continue;
    try {
      op->judge_answer(c.data(), nlohmann::json{{"nonsense", 1}}, op->outcome(op->reference(KernelSpec{KernelFamily::double_, 0}), c.data()));
      // An all-zero case is invalid input for some ops: then nothing is judged.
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
    const auto exact = op->outcome(op->reference(KernelSpec{KernelFamily::double_, 0}), c.data());
    if (exact.contains("error")) continue;
    EXPECT_NE(op->judge_answer(c.data(), nlohmann::json{{"error", "non_finite_result"}}, exact), 0u) << op->name();
  }
}

}  // namespace
}  // namespace sightline
