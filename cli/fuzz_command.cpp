#include "fuzz_command.hpp"

#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <thread>

#include <sightline/fuzz/engine/campaign.hpp>
#include <sightline/fuzz/engine/kernel_spec.hpp>
#include <sightline/fuzz/engine/subject.hpp>
#include <sightline/predicates/error.hpp>

#include "table.hpp"

namespace sightline {

std::atomic<bool>& stop_requested() {
  static std::atomic<bool> flag{false};
  return flag;
}

namespace {
extern "C" void on_interrupt(int) { stop_requested().store(true); }

std::pair<unsigned, unsigned> parse_shard(const std::string& s) {
  const auto slash = s.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    std::size_t used = 0;
    const unsigned long i = std::stoul(s.substr(0, slash), &used);
    if (used != slash) throw std::invalid_argument("junk");
    const std::string rest = s.substr(slash + 1);
    const unsigned long n = std::stoul(rest, &used);
    if (used != rest.size() || n == 0 || i >= n || n > 1000000) throw std::invalid_argument("range");
    return {static_cast<unsigned>(i), static_cast<unsigned>(n)};
  } catch (const std::exception&) {
    throw Error(ErrorCode::bad_argument, "--shard \"" + s + "\": expected i/n with 0 <= i < n");
  }
}

std::vector<std::size_t> parse_families(const Op& op, const std::string& list) {
  std::vector<std::size_t> out;
  if (list.empty()) return out;
  const auto names = op.families();
  std::size_t start = 0;
  for (;;) {
    const auto comma = list.find(',', start);
    const std::string item = list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const auto it = std::find(names.begin(), names.end(), item);
    if (it == names.end()) {
      std::string known;
      for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
      throw Error(ErrorCode::bad_argument, "unknown input family \"" + item + "\" for " + op.name() + "; families are " + known);
    }
    out.push_back(static_cast<std::size_t>(it - names.begin()));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  if (!f || !(f << text)) throw Error(ErrorCode::io_error, "cannot write " + path);
}

}  // namespace

void install_interrupt_handler() { std::signal(SIGINT, on_interrupt); }

void prepare_output_directory(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) throw Error(ErrorCode::io_error, dir + " exists and is not a directory");
  fs::create_directories(dir, ec);
  if (ec) throw Error(ErrorCode::io_error, "cannot create directory " + dir + ": " + ec.message());
  const std::string probe = (fs::path(dir) / ".sightline-write-test").string();
  {
    std::ofstream f(probe);
    if (!f || !(f << "ok")) throw Error(ErrorCode::io_error, "directory " + dir + " is not writable");
  }
  fs::remove(probe, ec);
}

int run_fuzz(const FuzzOptions& o) {
  const Op& op = find_op(o.op);
  CampaignConfig cfg;
  cfg.op = &op;
  // With subjects, kernels run only when asked for (next to the subjects, on the same cases).
  if (o.subjects.empty() || o.kernels_given) cfg.kernels = parse_kernel_list(o.kernels);
  if (o.subject_names.size() > o.subjects.size())
    throw Error(ErrorCode::bad_argument, "--subject-name given " + std::to_string(o.subject_names.size()) + " times for " +
                                             std::to_string(o.subjects.size()) + " --subject");
  std::vector<std::unique_ptr<Subject>> subjects;
  for (std::size_t i = 0; i < o.subjects.size(); ++i) {
    SubjectOptions so;
    so.command = o.subjects[i];
    so.name = i < o.subject_names.size() ? o.subject_names[i] : o.subjects[i];
    so.timeout_ms = o.timeout_ms;
    subjects.push_back(std::make_unique<Subject>(so));
    cfg.subjects.push_back(subjects.back().get());
  }
  cfg.families = parse_families(op, o.families);
  cfg.cases = o.cases;
  cfg.seed = o.seed;
  cfg.jobs = o.jobs == 0 ? std::max(1u, std::thread::hardware_concurrency()) : o.jobs;
  std::tie(cfg.shard, cfg.shards) = parse_shard(o.shard);
  cfg.keep_failures = o.keep;
  cfg.shrink = o.shrink;
  cfg.stop = &stop_requested();
  if (!o.out.empty()) prepare_output_directory(o.out);
  ProgressBar bar("fuzz " + op.name());
  cfg.progress = [&](std::uint64_t done, std::uint64_t total) { bar.update(done, total); };
  const CampaignResult r = run_campaign(cfg);
  bar.finish();
  print_rate_table(std::cout, r);
  if (r.interrupted) std::cout << "interrupted: the counts above cover the " << r.cases_run << " cases run\n";
  if (!r.minimal.empty()) {
    std::cout << "minimal counterexamples (replay with sightline eval):\n";
    for (const auto& m : r.minimal) {
      nlohmann::json req = op.case_request(m.input.data());
      if (!m.subject) req["kernel"] = r.kernel_names[m.kernel];
      std::cout << "  " << r.kernel_names[m.kernel] << " " << r.tag_names[m.tag] << ": " << req.dump() << "\n";
    }
  }
  if (!o.out.empty()) {
    namespace fs = std::filesystem;
    std::string failures, minimal;
    for (const auto& f : r.failures) failures += failure_json(op, r, f).dump() + "\n";
    for (const auto& m : r.minimal) minimal += failure_json(op, r, m).dump() + "\n";
    write_text((fs::path(o.out) / "failures.jsonl").string(), failures);
    write_text((fs::path(o.out) / "minimal.jsonl").string(), minimal);
    write_text((fs::path(o.out) / "summary.json").string(), r.summary_json().dump(2) + "\n");
    std::cout << "wrote " << r.failures.size() << " failure records to " << (fs::path(o.out) / "failures.jsonl").string() << "\n";
  }
  return 0;
}

int run_fuzz_merge(const std::vector<std::string>& dirs, const std::string& out) {
  if (dirs.empty()) throw Error(ErrorCode::bad_argument, "fuzz merge needs at least one directory");
  std::optional<CampaignResult> merged;
  for (const auto& d : dirs) {
    const std::string path = (std::filesystem::path(d) / "summary.json").string();
    std::ifstream f(path);
    if (!f) throw Error(ErrorCode::io_error, "cannot read " + path);
    nlohmann::json j = nlohmann::json::parse(f, nullptr, false);
    if (j.is_discarded()) throw Error(ErrorCode::invalid_json, path + " is not valid JSON");
    CampaignResult r = CampaignResult::from_summary_json(j);
    if (!merged) merged = std::move(r);
    else merged->merge_shard(r);
  }
  print_rate_table(std::cout, *merged);
  if (!out.empty()) {
    prepare_output_directory(out);
    write_text((std::filesystem::path(out) / "summary.json").string(), merged->summary_json().dump(2) + "\n");
  }
  return 0;
}

}  // namespace sightline
