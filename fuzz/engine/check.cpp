#include <sightline/fuzz/engine/check.hpp>

#include <algorithm>

#include <sightline/predicates/error.hpp>

namespace sightline::fuzz {

namespace {

std::vector<std::size_t> family_indices(const Op& op, const std::vector<std::string>& names) {
  const auto all = op.families();
  std::vector<std::size_t> out;
  for (const auto& n : names) {
    const auto it = std::find(all.begin(), all.end(), n);
    if (it == all.end()) throw Error(ErrorCode::bad_argument, "unknown input family \"" + n + "\" for " + op.name());
    out.push_back(static_cast<std::size_t>(it - all.begin()));
  }
  return out;
}

}  // namespace

CheckResult check(const std::string& op_name, const Implementation& implementation, const CheckOptions& options) {
  const Op& op = find_op(op_name);
  if (options.cases == 0) throw Error(ErrorCode::bad_argument, "check needs at least one case");
  CallableSubject subject(options.name, implementation);
  CampaignConfig cfg;
  cfg.op = &op;
  cfg.subjects = {&subject};
  cfg.families = family_indices(op, options.families);
  cfg.cases = options.cases;
  cfg.seed = options.seed;
  cfg.shrink = options.shrink;
  cfg.keep_failures = options.keep;
  CheckResult out;
  out.campaign = run_campaign(cfg);
  const CampaignResult& r = out.campaign;
  for (const auto& cell : r.counts.at(0)) {
    out.cases += cell.cases;
    out.failing += cell.failing;
    for (std::size_t t = 0; t < r.tag_names.size(); ++t)
      if (cell.tags[t] > 0) out.tags[r.tag_names[t]] += cell.tags[t];
  }
  const KernelSpec ref = op.reference(KernelSpec{KernelFamily::exact, 0});
  for (const auto& m : r.minimal)
    out.minimal.push_back({r.tag_names[m.tag], op.case_request(m.input.data()), m.answer, op.outcome(ref, m.input.data()), m.detail});
  return out;
}

}  // namespace sightline::fuzz
