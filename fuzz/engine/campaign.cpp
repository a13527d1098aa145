#include <sightline/fuzz/engine/campaign.hpp>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <queue>
#include <thread>

#include <sightline/fuzz/engine/shrink.hpp>
#include <sightline/fuzz/tags.hpp>
#include <sightline/predicates/error.hpp>

namespace sightline {

namespace {

// Cases are handed to workers in batches of up to kChunk. A worker's batch size adapts to
// the op's cost (from one case per input family, so that the first batch already sees
// every family; doubling while a batch takes under 20 ms, halving above 200 ms), so a time
// budget is kept for cheap predicates and for ops whose cases take milliseconds alike.
// Which cases run does not depend on batching: case g is always drawn from
// Rng::for_case(seed, stream, g).
constexpr std::uint64_t kChunk = 2048;

std::uint64_t op_stream(const std::string& name) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (unsigned char c : name) h = (h ^ c) * 1099511628211ull;
  return h;
}

// Keeps the `limit` failures with the smallest case index for each (kernel, tag).
struct FailureKeeper {
  std::size_t limit;
  struct ByIndex {
    bool operator()(const FailureRecord& a, const FailureRecord& b) const { return a.index < b.index; }
  };
  std::map<std::pair<std::size_t, std::size_t>, std::priority_queue<FailureRecord, std::vector<FailureRecord>, ByIndex>> kept;
  // Whether a failure of this (kernel, tag) at this case index would be kept: checked before
  // copying the case, so that the common rejected failure costs no allocation.
  bool wants(std::size_t kernel, std::size_t tag, std::uint64_t index) const {
    if (limit == 0) return false;
    const auto it = kept.find({kernel, tag});
    return it == kept.end() || it->second.size() < limit || index < it->second.top().index;
  }
  void offer(FailureRecord&& f) {
    auto& q = kept[{f.kernel, f.tag}];
    if (q.size() < limit) q.push(std::move(f));
    else if (limit > 0 && f.index < q.top().index) {
      q.pop();
      q.push(std::move(f));
    }
  }
  void absorb(FailureKeeper& other) {
    for (auto& [key, q] : other.kept)
      while (!q.empty()) {
        offer(FailureRecord(q.top()));
        q.pop();
      }
  }
  std::vector<FailureRecord> sorted() {
    std::vector<FailureRecord> v;
    for (auto& [key, q] : kept)
      while (!q.empty()) {
        v.push_back(q.top());
        q.pop();
      }
    std::sort(v.begin(), v.end(), [](const FailureRecord& a, const FailureRecord& b) {
      return std::tie(a.kernel, a.tag, a.index) < std::tie(b.kernel, b.tag, b.index);
    });
    return v;
  }
};

}  // namespace

std::uint64_t CampaignResult::tag_total(std::size_t kernel, std::size_t tag) const {
  std::uint64_t n = 0;
  for (const auto& c : counts[kernel]) n += c.tags[tag];
  return n;
}

namespace {

using Clock = std::chrono::steady_clock;
using Counts = std::vector<std::vector<TagCounts>>;  // [kernel][family]

Counts zero_counts(std::size_t kernels, std::size_t families, std::size_t tags) {
  return Counts(kernels, std::vector<TagCounts>(families, TagCounts{0, std::vector<std::uint64_t>(tags, 0), 0}));
}

void check_config(const CampaignConfig& cfg) {
  if (cfg.op == nullptr) throw Error(ErrorCode::bad_argument, "campaign without an op");
  if (cfg.kernels.empty() && cfg.subjects.empty()) throw Error(ErrorCode::bad_argument, "campaign without kernels or subjects");
  std::vector<std::string> names;
  for (const auto& k : cfg.kernels) names.push_back(k.name());
  for (const auto* s : cfg.subjects) {
    if (s == nullptr) throw Error(ErrorCode::bad_argument, "campaign with a null subject");
    if (std::find(names.begin(), names.end(), s->name()) != names.end())
      throw Error(ErrorCode::bad_argument, "subject name \"" + s->name() + "\" is already a kernel's or another subject's row; give it --subject-name");
    names.push_back(s->name());
  }
  for (const auto& k : cfg.kernels)
    if (!cfg.op->supports_kernel(k)) throw_unsupported_kernel(cfg.op->name(), k);
  if (cfg.shards == 0 || cfg.shard >= cfg.shards)
    throw Error(ErrorCode::bad_argument, "shard " + std::to_string(cfg.shard) + "/" + std::to_string(cfg.shards) + " is not valid");
}

// The op's families the campaign draws from (all when the configuration names none).
std::vector<std::size_t> campaign_families(const CampaignConfig& cfg) {
  std::vector<std::size_t> families = cfg.families;
  if (families.empty())
    for (std::size_t i = 0; i < cfg.op->families().size(); ++i) families.push_back(i);
  return families;
}

// A result with the campaign's names and all counts zero.
CampaignResult empty_result(const CampaignConfig& cfg, const std::vector<std::size_t>& families) {
  const Op& op = *cfg.op;
  const auto all_families = op.families();
  CampaignResult r;
  r.op = op.name();
  r.seed = cfg.seed;
  r.shard = cfg.shard;
  r.shards = cfg.shards;
  r.cases_planned = cfg.cases;
  r.shards_included = {cfg.shard};
  for (const auto& k : cfg.kernels) r.kernel_names.push_back(k.name());
  for (const auto* s : cfg.subjects) r.kernel_names.push_back(s->name());
  for (auto f : families) r.family_names.push_back(all_families.at(f));
  r.tag_names = op.tags();
  if (!cfg.subjects.empty())
    for (const auto& t : {tags::subject_crash, tags::subject_timeout, tags::subject_bad_answer}) r.tag_names.emplace_back(t.id);
  r.counts = zero_counts(r.kernel_names.size(), families.size(), r.tag_names.size());
  return r;
}

// What the workers share: the case counter, the clock, and the totals they merge into.
struct Shared {
  Shared(const CampaignConfig& c, const std::vector<std::size_t>& f, CampaignResult& r) : cfg(c), families(f), result(r) {}

  const CampaignConfig& cfg;
  const std::vector<std::size_t>& families;
  CampaignResult& result;
  // This shard's cases are the global indices g = shard + shards * j, j in [0, per_shard).
  std::uint64_t per_shard = cfg.cases / cfg.shards + (cfg.shard < cfg.cases % cfg.shards ? 1 : 0);
  std::uint64_t stream = op_stream(cfg.op->name());
  Clock::time_point start = Clock::now();
  std::atomic<std::uint64_t> next_case{0}, done{0};
  std::atomic<bool> out_of_time{false};
  std::mutex merge_mutex;
  FailureKeeper keeper{cfg.keep_failures, {}};
  std::exception_ptr error;
  std::vector<std::mutex> subject_mutexes = std::vector<std::mutex>(cfg.subjects.size());

  double elapsed() const { return std::chrono::duration<double>(Clock::now() - start).count(); }
};

// One worker: takes batches of cases until they run out, the budget is spent or a stop is
// requested, tallying locally; then merges its tallies into the shared result.
class Worker {
 public:
  explicit Worker(Shared& sh)
      : sh_(sh),
        op_(*sh.cfg.op),
        size_(op_.case_size()),
        nf_(sh.families.size()),
        local_(zero_counts(sh.result.kernel_names.size(), nf_, sh.result.tag_names.size())),
        keeper_{sh.cfg.keep_failures, {}},
        buf_(kChunk * size_),
        fam_(kChunk),
        index_(kChunk),
        masks_(kChunk),
        batch_(std::clamp<std::uint64_t>(nf_, 1, kChunk)) {}

  void run() {
    for (;;) {
      if (should_stop()) break;
      const std::uint64_t j0 = sh_.next_case.fetch_add(batch_);
      if (j0 >= sh_.per_shard) break;
      const std::uint64_t n = std::min<std::uint64_t>(batch_, sh_.per_shard - j0);
      const double batch_start = sh_.elapsed();
      generate(j0, n);
      for (std::size_t k = 0; k < sh_.cfg.kernels.size(); ++k) judge(k, n);
      for (std::size_t s = 0; s < sh_.cfg.subjects.size(); ++s) judge_subject(s, n);
      sh_.done += n;
      adapt(sh_.elapsed() - batch_start);
    }
    merge();
  }

 private:
  bool should_stop() {
    const CampaignConfig& cfg = sh_.cfg;
    if ((cfg.stop && cfg.stop->load()) || sh_.out_of_time.load()) return true;
    // The first batch always runs (a loaded machine may start the workers late), so that
    // every kernel and family of a timed campaign sees cases.
    if (cfg.time_budget_seconds > 0 && sh_.next_case.load() > 0 && sh_.elapsed() > cfg.time_budget_seconds) {
      sh_.out_of_time = true;
      return true;
    }
    return false;
  }

  void generate(std::uint64_t j0, std::uint64_t n) {
    for (std::uint64_t i = 0; i < n; ++i) {
      const std::uint64_t g = sh_.cfg.shard + sh_.cfg.shards * (j0 + i);
      index_[i] = g;
      fam_[i] = static_cast<std::size_t>(g % nf_);
      Rng rng = Rng::for_case(sh_.cfg.seed, sh_.stream, g);
      op_.generate(sh_.families[fam_[i]], rng, buf_.data() + i * size_);
    }
  }

  // Runs the batch under kernel k and counts its tags.
  void judge(std::size_t k, std::uint64_t n) {
    op_.differential(sh_.cfg.kernels[k], buf_.data(), n, masks_.data());
    tally(k, n, nullptr);
  }

  // Sends the batch to subject s (its row follows the kernels') and judges its replies
  // against the reference's outcomes.
  void judge_subject(std::size_t s, std::uint64_t n) {
    std::vector<nlohmann::json> requests(n), exact(n);
    for (std::uint64_t i = 0; i < n; ++i) {
      requests[i] = op_.case_request(buf_.data() + i * size_);
      exact[i] = op_.reference_answer(buf_.data() + i * size_);
    }
    std::vector<SubjectReply> replies;
    {
      std::lock_guard lock(sh_.subject_mutexes[s]);
      replies = sh_.cfg.subjects[s]->answer(requests);
    }
    for (std::uint64_t i = 0; i < n; ++i) masks_[i] = judge_reply(op_, buf_.data() + i * size_, replies[i], exact[i]);
    tally(sh_.cfg.kernels.size() + s, n, &replies);
  }

  // Counts the batch's tags in row `row`; keeps the failures the keeper wants (with the
  // subject's reply when the row is a subject's).
  void tally(std::size_t row, std::uint64_t n, const std::vector<SubjectReply>* replies) {
    for (std::uint64_t i = 0; i < n; ++i) {
      auto& cell = local_[row][fam_[i]];
      ++cell.cases;
      cell.failing += masks_[i] != 0;
      for (std::uint32_t m = masks_[i], t = 0; m != 0; m >>= 1, ++t) {
        if ((m & 1u) == 0) continue;
        ++cell.tags[t];
        if (!keeper_.wants(row, t, index_[i])) continue;
        FailureRecord f{index_[i], row, fam_[i], t, std::vector<double>(buf_.begin() + i * size_, buf_.begin() + (i + 1) * size_), false, nullptr, {}};
        if (replies) f.subject = true, f.answer = (*replies)[i].answer, f.detail = (*replies)[i].detail;
        keeper_.offer(std::move(f));
      }
    }
  }

  void adapt(double took) {
    if (took < 0.02 && batch_ < kChunk) batch_ = std::min(2 * batch_, kChunk);
    else if (took > 0.2 && batch_ > 1) batch_ /= 2;
  }

  void merge() {
    std::lock_guard lock(sh_.merge_mutex);
    auto& counts = sh_.result.counts;
    for (std::size_t k = 0; k < counts.size(); ++k)
      for (std::size_t f = 0; f < nf_; ++f) {
        counts[k][f].cases += local_[k][f].cases;
        counts[k][f].failing += local_[k][f].failing;
        for (std::size_t t = 0; t < counts[k][f].tags.size(); ++t) counts[k][f].tags[t] += local_[k][f].tags[t];
      }
    sh_.keeper.absorb(keeper_);
  }

  Shared& sh_;
  const Op& op_;
  std::size_t size_, nf_;
  Counts local_;
  FailureKeeper keeper_;
  std::vector<double> buf_;
  std::vector<std::size_t> fam_;
  std::vector<std::uint64_t> index_;
  std::vector<std::uint32_t> masks_;
  std::uint64_t batch_;
};

void work(Shared& sh) {
  try {
    Worker(sh).run();
  } catch (...) {
    std::lock_guard lock(sh.merge_mutex);
    sh.error = std::current_exception();
  }
}

// Runs cfg.jobs workers. With a progress callback all of them are threads and the calling
// thread reports progress every 100 ms until they finish (woken at once when they do: a
// short campaign does not wait out the period); else the calling thread is one of them.
void run_workers(Shared& sh) {
  const CampaignConfig& cfg = sh.cfg;
  const unsigned jobs = std::max(1u, cfg.jobs);
  unsigned finished = 0;  // guarded by finished_mutex
  std::mutex finished_mutex;
  std::condition_variable all_finished;
  auto run_worker = [&] {
    work(sh);
    std::lock_guard lock(finished_mutex);
    if (++finished == jobs) all_finished.notify_all();
  };
  std::vector<std::thread> threads;
  if (cfg.progress) {
    for (unsigned j = 0; j < jobs; ++j) threads.emplace_back(run_worker);
    for (;;) {
      cfg.progress(sh.done.load(), sh.per_shard);
      std::unique_lock lock(finished_mutex);
      if (all_finished.wait_for(lock, std::chrono::milliseconds(100), [&] { return finished == jobs; })) break;
    }
    for (auto& t : threads) t.join();
    cfg.progress(sh.done.load(), sh.per_shard);
  } else {
    for (unsigned j = 1; j < jobs; ++j) threads.emplace_back(run_worker);
    run_worker();
    for (auto& t : threads) t.join();
  }
}

// One counterexample per (kernel, tag): the kept failure with the smallest index, shrunk
// unless shrinking is off (then kept as found, so minimal.jsonl is never empty when
// failures.jsonl is not). With a time budget, the shrinks share a quarter of it: each gets
// an equal part of what the ones before it left (at least 1 ms).
void pick_counterexamples(CampaignResult& r, Shared& sh) {
  const CampaignConfig& cfg = sh.cfg;
  std::map<std::pair<std::size_t, std::size_t>, bool> seen;
  for (const auto& f : r.failures) seen[{f.kernel, f.tag}] = false;
  const double share = cfg.time_budget_seconds / 4;
  const double shrink_start = sh.elapsed();
  std::size_t left = seen.size();
  for (const auto& f : r.failures) {  // sorted by (kernel, tag, index): the first of each key
    if (seen[{f.kernel, f.tag}]) continue;
    seen[{f.kernel, f.tag}] = true;
    const double limit = cfg.shrink_seconds > 0 ? cfg.shrink_seconds
                         : cfg.time_budget_seconds > 0 ? std::max(0.001, (share - (sh.elapsed() - shrink_start)) / static_cast<double>(left))
                                                       : 0.0;
    --left;
    FailureRecord m = f;
    if (cfg.shrink && f.kernel < cfg.kernels.size()) {
      m.input = shrink_case(*cfg.op, cfg.kernels[f.kernel], 1u << f.tag, f.input, 3000, limit);
    } else if (cfg.shrink) {  // a subject: the shrinker asks it again for every candidate
      AnswerSource& subject = *cfg.subjects[f.kernel - cfg.kernels.size()];
      SubjectReply last;
      auto judge = [&](const double* c) -> std::uint32_t {
        // A candidate that no request can express (an op whose case holds an index, such as
        // a leak case's mesh kind) is invalid input: not a failure, so the shrinker drops it.
        nlohmann::json request;
        try {
          request = cfg.op->case_request(c);
        } catch (const Error&) {
          return 0;
        }
        std::lock_guard lock(sh.subject_mutexes[f.kernel - cfg.kernels.size()]);
        last = subject.answer({request}).at(0);
        return judge_reply(*cfg.op, c, last, cfg.op->reference_answer(c));
      };
      m.input = shrink_case(judge, 1u << f.tag, f.input, 300, limit);
      judge(m.input.data());  // the subject's answer to the shrunk case, for the record
      m.answer = last.answer, m.detail = last.detail;
    }
    r.minimal.push_back(std::move(m));
  }
}

}  // namespace

std::uint32_t judge_reply(const Op& op, const double* c, const SubjectReply& reply, const nlohmann::json& exact) {
  const std::size_t base = op.tags().size();
  switch (reply.outcome) {
    case SubjectOutcome::crash: return 1u << base;
    case SubjectOutcome::timeout: return 1u << (base + 1);
    case SubjectOutcome::bad_answer: return 1u << (base + 2);
    case SubjectOutcome::answered: break;
  }
  const nlohmann::json& a = reply.answer;
  try {
    const auto ok = a.find("ok");
    if (ok == a.end() || !ok->is_boolean()) throw Error(ErrorCode::bad_argument, "answer without a boolean \"ok\"");
    if (ok->get<bool>()) return op.judge_answer(c, a, exact);
    const auto e = a.find("error");
    if (e == a.end() || !e->is_object() || !e->contains("code") || !(*e)["code"].is_string())
      throw Error(ErrorCode::bad_argument, "an answer with \"ok\": false needs \"error\": {\"code\": ...}");
    return op.judge_answer(c, nlohmann::json{{"error", (*e)["code"]}}, exact);
  } catch (const Error& e) {
    if (e.code() == ErrorCode::internal) throw;  // a bug in sightline: not the subject's fault
    return 1u << (base + 2);
  }
}

CampaignResult run_campaign(const CampaignConfig& cfg) {
  check_config(cfg);
  const std::vector<std::size_t> families = campaign_families(cfg);
  CampaignResult r = empty_result(cfg, families);
  Shared sh(cfg, families, r);
  run_workers(sh);
  if (sh.error) std::rethrow_exception(sh.error);
  r.cases_run = sh.done.load();
  r.interrupted = (cfg.stop && cfg.stop->load()) || (r.cases_run < sh.per_shard && cfg.time_budget_seconds <= 0);
  r.failures = sh.keeper.sorted();
  pick_counterexamples(r, sh);
  r.seconds = sh.elapsed();
  return r;
}

nlohmann::json CampaignResult::summary_json() const {
  nlohmann::json j;
  j["op"] = op;
  j["seed"] = seed;
  j["shard"] = std::to_string(shard) + "/" + std::to_string(shards);
  j["shards_included"] = shards_included;
  j["cases_planned"] = cases_planned;
  j["kernels"] = kernel_names;
  j["families"] = family_names;
  j["tags"] = tag_names;
  j["cases_run"] = cases_run;
  j["interrupted"] = interrupted;
  j["seconds"] = seconds;
  nlohmann::json counts_j = nlohmann::json::array();
  for (std::size_t k = 0; k < counts.size(); ++k)
    for (std::size_t f = 0; f < counts[k].size(); ++f)
      counts_j.push_back({{"kernel", kernel_names[k]}, {"family", family_names[f]}, {"cases", counts[k][f].cases}, {"failing", counts[k][f].failing}, {"tags", counts[k][f].tags}});
  j["counts"] = counts_j;
  nlohmann::json minimal_j = nlohmann::json::array();
  for (const auto& m : minimal)
    minimal_j.push_back({{"kernel", kernel_names[m.kernel]}, {"family", family_names[m.family]}, {"tag", tag_names[m.tag]},
                         {"index", m.index}, {"input", m.input}});
  j["minimal"] = minimal_j;
  return j;
}

namespace {
std::size_t index_of(std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  if (it != names.end()) return static_cast<std::size_t>(it - names.begin());
  names.push_back(name);
  return names.size() - 1;
}

// "shard": "i/n" names the run's own shard; "shards_included" the shards a merged summary
// covers (all of them distinct, each < n).
void read_shards(const nlohmann::json& j, CampaignResult& r) {
  const std::string s = j.at("shard").get<std::string>();
  const auto slash = s.find('/');
  std::size_t used_i = 0, used_n = 0;
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    r.shard = static_cast<unsigned>(std::stoul(s.substr(0, slash), &used_i));
    r.shards = static_cast<unsigned>(std::stoul(s.substr(slash + 1), &used_n));
  } catch (const std::exception&) {
    throw Error(ErrorCode::bad_argument, "malformed campaign summary: shard \"" + s + "\" is not i/n");
  }
  if (used_i != slash || used_n != s.size() - slash - 1 || r.shards == 0 || r.shard >= r.shards)
    throw Error(ErrorCode::bad_argument, "malformed campaign summary: shard \"" + s + "\" is not i/n with i < n");
  r.shards_included = j.at("shards_included").get<std::vector<unsigned>>();
  std::vector<unsigned> sorted = r.shards_included;
  std::sort(sorted.begin(), sorted.end());
  if (sorted.empty() || sorted.back() >= r.shards || std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
    throw Error(ErrorCode::bad_argument, "malformed campaign summary: shards_included must be distinct shard indices below " + std::to_string(r.shards));
}

}  // namespace

CampaignResult CampaignResult::from_summary_json(const nlohmann::json& j) {
  CampaignResult r;
  try {
    r.op = j.at("op").get<std::string>();
    r.seed = j.at("seed").get<std::uint64_t>();
    read_shards(j, r);
    r.cases_planned = j.at("cases_planned").get<std::uint64_t>();
    r.kernel_names = j.at("kernels").get<std::vector<std::string>>();
    r.family_names = j.at("families").get<std::vector<std::string>>();
    r.tag_names = j.at("tags").get<std::vector<std::string>>();
    r.cases_run = j.at("cases_run").get<std::uint64_t>();
    r.interrupted = j.at("interrupted").get<bool>();
    r.seconds = j.at("seconds").get<double>();
    r.counts.assign(r.kernel_names.size(),
                    std::vector<TagCounts>(r.family_names.size(), TagCounts{0, std::vector<std::uint64_t>(r.tag_names.size(), 0), 0}));
    for (const auto& c : j.at("counts")) {
      const std::size_t k = index_of(r.kernel_names, c.at("kernel").get<std::string>());
      const std::size_t f = index_of(r.family_names, c.at("family").get<std::string>());
      if (k >= r.counts.size() || f >= r.counts[k].size()) throw Error(ErrorCode::bad_argument, "counts name an unlisted kernel or family");
      r.counts[k][f].cases = c.at("cases").get<std::uint64_t>();
      r.counts[k][f].failing = c.at("failing").get<std::uint64_t>();
      r.counts[k][f].tags = c.at("tags").get<std::vector<std::uint64_t>>();
      if (r.counts[k][f].tags.size() != r.tag_names.size()) throw Error(ErrorCode::bad_argument, "tag counts do not match the tag list");
    }
    for (const auto& m : j.at("minimal")) {
      FailureRecord f;
      f.kernel = index_of(r.kernel_names, m.at("kernel").get<std::string>());
      f.family = index_of(r.family_names, m.at("family").get<std::string>());
      f.tag = index_of(r.tag_names, m.at("tag").get<std::string>());
      f.index = m.at("index").get<std::uint64_t>();
      f.input = m.at("input").get<std::vector<double>>();
      r.minimal.push_back(std::move(f));
    }
  } catch (const nlohmann::json::exception& e) {
    throw Error(ErrorCode::bad_argument, std::string("malformed campaign summary: ") + e.what());
  }
  return r;
}

namespace {

std::string list_names(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) {
    if (!out.empty()) out += ',';
    out += n;
  }
  return out;
}

// Adds o's counts and minimal counterexamples into r, matching kernels and families by name.
void add_counts(CampaignResult& r, const CampaignResult& o) {
  for (std::size_t k = 0; k < o.kernel_names.size(); ++k) {
    const std::size_t kk = index_of(r.kernel_names, o.kernel_names[k]);
    if (kk >= r.counts.size()) r.counts.resize(kk + 1);
    for (std::size_t f = 0; f < o.family_names.size(); ++f) {
      const std::size_t ff = index_of(r.family_names, o.family_names[f]);
      for (auto& row : r.counts) row.resize(r.family_names.size(), TagCounts{0, std::vector<std::uint64_t>(r.tag_names.size(), 0), 0});
      r.counts[kk][ff].cases += o.counts[k][f].cases;
      r.counts[kk][ff].failing += o.counts[k][f].failing;
      for (std::size_t t = 0; t < r.tag_names.size(); ++t) r.counts[kk][ff].tags[t] += o.counts[k][f].tags[t];
    }
  }
  for (const auto& m : o.minimal) {
    FailureRecord f = m;
    f.kernel = index_of(r.kernel_names, o.kernel_names[m.kernel]);
    f.family = index_of(r.family_names, o.family_names[m.family]);
    auto it = std::find_if(r.minimal.begin(), r.minimal.end(), [&](const FailureRecord& x) { return x.kernel == f.kernel && x.tag == f.tag; });
    if (it == r.minimal.end()) r.minimal.push_back(std::move(f));
    else if (case_complexity(f.input) < case_complexity(it->input)) *it = std::move(f);
  }
  r.interrupted = r.interrupted || o.interrupted;
  r.seconds += o.seconds;
}

void require_same(const std::string& what, const std::string& a, const std::string& b) {
  if (a != b) throw Error(ErrorCode::bad_argument, "cannot merge: the " + what + " differ (" + a + " and " + b + "); only shards of one campaign merge");
}

}  // namespace

void CampaignResult::merge_shard(const CampaignResult& o) {
  require_same("ops", op, o.op);
  require_same("seeds", std::to_string(seed), std::to_string(o.seed));
  require_same("shard counts", std::to_string(shards), std::to_string(o.shards));
  require_same("planned case counts", std::to_string(cases_planned), std::to_string(o.cases_planned));
  require_same("kernels", list_names(kernel_names), list_names(o.kernel_names));
  require_same("families", list_names(family_names), list_names(o.family_names));
  require_same("tags", list_names(tag_names), list_names(o.tag_names));
  for (unsigned s : o.shards_included)
    if (std::find(shards_included.begin(), shards_included.end(), s) != shards_included.end())
      throw Error(ErrorCode::bad_argument, "cannot merge: shard " + std::to_string(s) + "/" + std::to_string(shards) +
                                               " is included twice (its cases would count twice)");
  add_counts(*this, o);
  shards_included.insert(shards_included.end(), o.shards_included.begin(), o.shards_included.end());
  std::sort(shards_included.begin(), shards_included.end());
  cases_run += o.cases_run;
}

void CampaignResult::add_kernel_rows(const CampaignResult& o) {
  require_same("ops", op, o.op);
  require_same("tags", list_names(tag_names), list_names(o.tag_names));
  for (const auto& k : o.kernel_names)
    if (std::find(kernel_names.begin(), kernel_names.end(), k) != kernel_names.end())
      throw Error(ErrorCode::internal, "add_kernel_rows: kernel " + k + " is in both results");
  add_counts(*this, o);
  cases_run = std::max(cases_run, o.cases_run);
}

nlohmann::json failure_json(const Op& op, const CampaignResult& r, const FailureRecord& f) {
  nlohmann::json input = op.case_request(f.input.data());
  nlohmann::json record = {{"op", r.op}, {"kernel", r.kernel_names[f.kernel]}, {"family", r.family_names[f.family]},
                           {"tag", r.tag_names[f.tag]}, {"index", f.index}, {"input", input}};
  if (f.subject) {
    // The subject's row: what it answered (null when it crashed or hung: see detail); the
    // request is what it was sent.
    record["subject"] = true;
    record["request"] = input;
    record["outcome"] = f.answer;
    if (!f.detail.empty()) record["detail"] = f.detail;
    record["exact_outcome"] = op.outcome(op.reference(KernelSpec{KernelFamily::exact, 0}), f.input.data());
    return record;
  }
  const KernelSpec kernel = parse_kernel(r.kernel_names[f.kernel]);
  nlohmann::json request = input;  // case_request names the op; eval also needs the kernel
  request["kernel"] = r.kernel_names[f.kernel];
  record["request"] = request;
  record["outcome"] = op.outcome(kernel, f.input.data());
  record["exact_outcome"] = op.outcome(op.reference(kernel), f.input.data());
  return record;
}

}  // namespace sightline
