// Differential campaigns: generate cases for an op, run them under each kernel, compare
// with the exact reference, count tags per (kernel, family), keep failures and shrink one
// counterexample per (kernel, tag). Deterministic for a seed and shard: case g is drawn
// from Rng::for_case(seed, op, g), whatever the number of jobs.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <sightline/fuzz/engine/op.hpp>
#include <sightline/fuzz/engine/subject.hpp>

namespace sightline {

struct CampaignConfig {
  const Op* op = nullptr;
  std::vector<KernelSpec> kernels;
  // Subjects judged like kernels, on the same cases: their rows follow the kernels' rows,
  // named by the subject, and the subject tags (subject-crash, subject-timeout,
  // subject-bad-answer) follow the op's tags. Owned by the caller; the campaign uses each
  // from one worker at a time.
  std::vector<AnswerSource*> subjects;
  std::vector<std::size_t> families;  // indices into op->families(); empty means all
  std::uint64_t cases = 100000;       // total over all shards
  std::uint64_t seed = 1;
  unsigned jobs = 1;
  unsigned shard = 0, shards = 1;
  double time_budget_seconds = 0;  // 0: run all cases
  std::size_t keep_failures = 100;  // failure records kept per (kernel, tag), smallest case index first
  bool shrink = true;
  // Wall-clock limit for shrinking each kept failure (0: none). With a time budget and no
  // explicit limit, all shrinks share a quarter of the budget (at least 1 ms each).
  double shrink_seconds = 0;
  const std::atomic<bool>* stop = nullptr;        // set (e.g. by SIGINT) to stop cleanly
  std::function<void(std::uint64_t done, std::uint64_t total)> progress;  // called from the calling thread
};

struct TagCounts {
  std::uint64_t cases = 0;
  std::vector<std::uint64_t> tags;  // per tag
  std::uint64_t failing = 0;        // cases with at least one tag
};

struct FailureRecord {
  std::uint64_t index = 0;  // global case index
  std::size_t kernel = 0;   // index into kernel_names
  std::size_t family = 0;   // index into family_names
  std::size_t tag = 0;      // index into tag_names
  std::vector<double> input;
  bool subject = false;   // the row is a subject's, not a kernel's
  nlohmann::json answer;  // the subject's answer (its row has no kernel to run again)
  std::string detail;     // what went wrong with a subject program (its exit status, stderr)
};

struct CampaignResult {
  std::string op;
  std::uint64_t seed = 0;
  unsigned shard = 0, shards = 1;
  std::uint64_t cases_planned = 0;        // the campaign's --cases, over all its shards
  std::vector<unsigned> shards_included;  // the shard indices whose cases these counts cover
  std::vector<std::string> kernel_names, family_names, tag_names;
  std::vector<std::vector<TagCounts>> counts;  // [kernel][family]
  std::vector<FailureRecord> failures;         // kept records
  std::vector<FailureRecord> minimal;          // one shrunk counterexample per (kernel, tag) seen
  std::uint64_t cases_run = 0;
  bool interrupted = false;
  double seconds = 0;

  std::uint64_t tag_total(std::size_t kernel, std::size_t tag) const;
  nlohmann::json summary_json() const;  // everything but the failure records
  static CampaignResult from_summary_json(const nlohmann::json& j);
  // Adds another shard of the same campaign (same op, seed, planned cases, shard count,
  // kernels, families and tags; no shard included twice); keeps the simpler minimal
  // counterexample. Throws Error(bad_argument) naming the mismatch otherwise, since adding
  // such counts would count cases twice or mix campaigns.
  void merge_shard(const CampaignResult& other);
  // Adds the rows of kernels that this result does not have, from a run of the same op
  // (the report runs slow kernels on a smaller budget): same tags, disjoint kernels.
  void add_kernel_rows(const CampaignResult& other);
};

CampaignResult run_campaign(const CampaignConfig& config);

// The tags of a subject's reply to case c: the op's judge on its answer against `exact` (the
// reference's outcome), or one of the subject tags, whose bits follow the op's tags.
std::uint32_t judge_reply(const Op& op, const double* c, const SubjectReply& reply, const nlohmann::json& exact);

// One failure record as a JSON line: op, kernel, family, tag, case index, the op's input
// (hex floats), `request` (the complete eval request line that replays it under its
// kernel), the kernel's outcome and the exact outcome.
nlohmann::json failure_json(const Op& op, const CampaignResult& r, const FailureRecord& f);

}  // namespace sightline
