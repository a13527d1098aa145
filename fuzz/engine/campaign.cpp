#include <sightline/fuzz/engine/campaign.hpp>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <queue>
#include <thread>

#include <sightline/fuzz/engine/shrink.hpp>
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
  if (cfg.kernels.empty()) throw Error(ErrorCode::bad_argument, "campaign without kernels");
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
  for (const auto& k : cfg.kernels) r.kernel_names.push_back(k.name());
  for (auto f : families) r.family_names.push_back(all_families.at(f));
  r.tag_names = op.tags();
  r.counts = zero_counts(cfg.kernels.size(), families.size(), r.tag_names.size());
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
        local_(zero_counts(sh.cfg.kernels.size(), nf_, sh.result.tag_names.size())),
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

  // Runs the batch under kernel k and counts its tags; keeps the failures the keeper wants.
  void judge(std::size_t k, std::uint64_t n) {
    op_.differential(sh_.cfg.kernels[k], buf_.data(), n, masks_.data());
    for (std::uint64_t i = 0; i < n; ++i) {
      auto& cell = local_[k][fam_[i]];
      ++cell.cases;
      cell.failing += masks_[i] != 0;
      for (std::uint32_t m = masks_[i], t = 0; m != 0; m >>= 1, ++t) {
        if ((m & 1u) == 0) continue;
        ++cell.tags[t];
        if (keeper_.wants(k, t, index_[i]))
          keeper_.offer(FailureRecord{index_[i], k, fam_[i], t, std::vector<double>(buf_.begin() + i * size_, buf_.begin() + (i + 1) * size_)});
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

// One shrunk counterexample per (kernel, tag): the kept failure with the smallest index.
// With a time budget, the shrinks share a quarter of it: each gets an equal part of what
// the ones before it left (at least 1 ms).
void shrink_counterexamples(CampaignResult& r, const Shared& sh) {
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
    m.input = shrink_case(*cfg.op, cfg.kernels[f.kernel], 1u << f.tag, f.input, 3000, limit);
    r.minimal.push_back(std::move(m));
  }
}

}  // namespace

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
  if (cfg.shrink) shrink_counterexamples(r, sh);
  r.seconds = sh.elapsed();
  return r;
}

nlohmann::json CampaignResult::summary_json() const {
  nlohmann::json j;
  j["op"] = op;
  j["seed"] = seed;
  j["shard"] = std::to_string(shard) + "/" + std::to_string(shards);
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
}  // namespace

CampaignResult CampaignResult::from_summary_json(const nlohmann::json& j) {
  CampaignResult r;
  try {
    r.op = j.at("op").get<std::string>();
    r.seed = j.at("seed").get<std::uint64_t>();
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

void CampaignResult::merge(const CampaignResult& o) {
  if (o.op != op) throw Error(ErrorCode::bad_argument, "cannot merge results of op " + o.op + " into " + op);
  if (o.tag_names != tag_names) throw Error(ErrorCode::bad_argument, "cannot merge results with different tags");
  for (std::size_t k = 0; k < o.kernel_names.size(); ++k) {
    const std::size_t kk = index_of(kernel_names, o.kernel_names[k]);
    if (kk >= counts.size()) counts.resize(kk + 1);
    for (std::size_t f = 0; f < o.family_names.size(); ++f) {
      const std::size_t ff = index_of(family_names, o.family_names[f]);
      for (auto& row : counts) row.resize(family_names.size(), TagCounts{0, std::vector<std::uint64_t>(tag_names.size(), 0), 0});
      counts[kk][ff].cases += o.counts[k][f].cases;
      counts[kk][ff].failing += o.counts[k][f].failing;
      for (std::size_t t = 0; t < tag_names.size(); ++t) counts[kk][ff].tags[t] += o.counts[k][f].tags[t];
    }
  }
  for (const auto& m : o.minimal) {
    FailureRecord f = m;
    f.kernel = index_of(kernel_names, o.kernel_names[m.kernel]);
    f.family = index_of(family_names, o.family_names[m.family]);
    auto it = std::find_if(minimal.begin(), minimal.end(), [&](const FailureRecord& x) { return x.kernel == f.kernel && x.tag == f.tag; });
    if (it == minimal.end()) minimal.push_back(std::move(f));
    else if (case_complexity(f.input) < case_complexity(it->input)) *it = std::move(f);
  }
  cases_run += o.cases_run;
  interrupted = interrupted || o.interrupted;
  seconds += o.seconds;
  shards = std::max(shards, o.shards);
}

nlohmann::json failure_json(const Op& op, const CampaignResult& r, const FailureRecord& f) {
  const KernelSpec kernel = parse_kernel(r.kernel_names[f.kernel]);
  nlohmann::json request = op.case_request(f.input.data());
  return {{"op", r.op},
          {"kernel", r.kernel_names[f.kernel]},
          {"family", r.family_names[f.family]},
          {"tag", r.tag_names[f.tag]},
          {"index", f.index},
          {"input", request},
          {"outcome", op.outcome(kernel, f.input.data())},
          {"exact_outcome", op.outcome(op.reference(kernel), f.input.data())}};
}

}  // namespace sightline
