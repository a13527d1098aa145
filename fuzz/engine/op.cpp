#include <sightline/fuzz/engine/op.hpp>

#include <cstdlib>
#include <cstdio>

#include <sightline/predicates/error.hpp>

using nlohmann::json;

namespace sightline {

json Op::outcome(const KernelSpec& kernel, const double* c) const {
  json request = case_request(c);
  try {
    io::Args args(request);
    args.consume("op");
    json answer = eval(args, kernel);
    answer.erase("inexact_input");
    return answer;
  } catch (const Error& e) {
    return json{{"error", std::string(to_string(e.code()))}};
  }
}

std::uint32_t Op::judge_answer(const double*, const json&, const json&) const {
  throw Error(ErrorCode::internal, "op " + name() + " judges only its own kernels' answers: it is not written as a spec (docs/engine.md)");
}

int Op::check_invariants(const double* c) const {
  // The generic invariant: the exact kernel and the filtered kernel agree.
  std::uint32_t mask = 0;
  differential(KernelSpec{KernelFamily::filtered, 0}, c, 1, &mask);
  if (mask != 0) {
    std::fprintf(stderr, "sightline invariant violated: %s filtered != exact on %s\n", name().c_str(),
                 case_request(c).dump().c_str());
    std::abort();
  }
  differential(KernelSpec{KernelFamily::cgal_epick, 0}, c, 1, &mask);
  if (mask != 0) {
    std::fprintf(stderr, "sightline invariant violated: %s cgal-epick != filtered on %s\n", name().c_str(),
                 case_request(c).dump().c_str());
    std::abort();
  }
  int disagreements = 0;
  for (const auto k : {KernelFamily::float_, KernelFamily::double_}) {
    differential(KernelSpec{k, 0}, c, 1, &mask);
    disagreements += mask != 0;
  }
  return disagreements;
}

int check_exact_construction_invariants(const Op& op, const double* c) {
  for (const auto k : {KernelFamily::exact, KernelFamily::cgal_epeck}) {
    std::uint32_t mask = 0;
    op.differential(KernelSpec{k, 0}, c, 1, &mask);
    if (mask != 0) {
      std::fprintf(stderr, "sightline invariant violated: %s under an exact kernel on %s\n", op.name().c_str(), op.case_request(c).dump().c_str());
      std::abort();
    }
  }
  int disagreements = 0;
  for (const auto k : {KernelFamily::float_, KernelFamily::double_, KernelFamily::filtered}) {
    std::uint32_t mask = 0;
    op.differential(KernelSpec{k, 0}, c, 1, &mask);
    disagreements += mask != 0;
  }
  return disagreements;
}

}  // namespace sightline
