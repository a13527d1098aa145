// One shape for every op of the differential oracle: an op is written as a *spec* (a plain
// struct: what it is, how its cases are made, how it runs under a kernel, how an answer is
// judged against the exact one, how a case is drawn) and SpecOp<Spec> turns it into the
// engine's Op. The adapter owns what every op needs alike: kernel dispatch, the exact
// reference (cached per thread for ops costlier than a predicate), kernel errors as tags,
// tag bits from the spec's constexpr table, the libFuzzer invariants and the JSON judge.
//
// A spec provides (docs/engine.md, "Writing an op"):
//   std::string name() const; std::string summary() const; spec::Metadata metadata() const;
//   static constexpr auto tags = spec::tag_table(tags::..., ...);   // bits in this order
//   std::vector<std::string> families() const;
//   static constexpr std::size_t case_size;
//   void generate(std::size_t family, Rng&, double* out) const;
//   nlohmann::json request(const double* c) const;   // the eval request, without "op"
//       // (or naming another op whose eval replays the case: bump's are error-bound spawns)
//   nlohmann::json example() const;                  // a documented request, without "op"
//   nlohmann::json eval(io::Args&, const KernelSpec&) const;  // spec::evaluate dispatches
//   using Answer = ...;                               // what run() returns: eval's answer
//   template <Kernel K> Answer run(const K&, const double* c) const;  // may throw Error
//   nlohmann::json answer_json(const Answer&) const;  // the answer as eval writes it
//   Answer parse_answer(const nlohmann::json&) const; // and back (external subjects)
//   std::uint32_t judge(const double* c, const Answer& got, const Answer& exact) const;
// and optionally:
//   std::uint32_t error_mask(const Error&) const;     // default: the non-finite tag; the
//                                                     // spec may choose by e.code()
//   Answer reference(const double* c) const;          // the exact answer, computed by the
//       // spec itself (a brute-force scan, a count by exact predicates on a stabler line)
//       // instead of run() under the reference kernel; throws Error where no answer is
//       // judged (a malformed replayed case, a case the reference cannot decide)
//   std::uint32_t exact_guarantee(const double* c) const;  // the tags that exact kernels
//       // must never show on c (libFuzzer aborts); default: every tag
//   std::optional<std::string> invariant_violation(const double* c) const;  // libFuzzer
//   bool supports_kernel(const KernelSpec&) const;    // default: Op's (every kernel but implicit)
//   static constexpr bool implicit_points = true;     // run() compiles under ImplicitKernel
//   std::string picture(const double* c, const std::optional<Answer>& got,
//                       const std::optional<Answer>& exact, const std::string& kernel,
//                       int w, int h) const;
//   std::optional<std::uint32_t> refusal_mask(const double* c, ErrorCode code,
//                       const Answer& exact) const;  // an external subject's refusal
//                       // (an answer with an error) the op judges itself; nullopt: as
//                       // error_mask judges a kernel's error
//
// The judge works on answers, the values eval returns: the campaign's fast path hands it
// the answers of run() directly, and judge_answer() parses the JSON an external subject
// returns into the same Answer first, so both are judged by one function.
#pragma once

#include <array>
#include <concepts>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include <sightline/fuzz/engine/json_io.hpp>
#include <sightline/fuzz/engine/op.hpp>
#include <sightline/fuzz/engine/with_kernel.hpp>
#include <sightline/fuzz/hexfloat.hpp>
#include <sightline/fuzz/tags.hpp>
#include <sightline/predicates/error.hpp>

namespace sightline::spec {

// The failure tags an op can return, in bit order. A tag is named by its identifier
// (tags::lost_area), never by its position: bit() finds it at compile time, and naming a
// tag the table does not hold is a compile error.
template <std::size_t N>
struct TagTable {
  std::array<tags::TagInfo, N> list;
  static constexpr std::size_t size() { return N; }
  constexpr bool contains(const tags::TagInfo& t) const {
    for (const auto& x : list)
      if (x.id == t.id) return true;
    return false;
  }
  consteval std::uint32_t bit(const tags::TagInfo& t) const {
    for (std::size_t i = 0; i < N; ++i)
      if (list[i].id == t.id) return 1u << i;
    throw std::logic_error("tag not in the op's table");
  }
  std::vector<std::string> ids() const {
    std::vector<std::string> v;
    for (const auto& x : list) v.emplace_back(x.id);
    return v;
  }
};
template <class... T>
constexpr TagTable<sizeof...(T)> tag_table(const T&... t) {
  static_assert(sizeof...(T) <= 32, "a tag mask holds at most 32 tags");
  return {{t...}};
}

// Which kernel's answer counts as the exact one next to a kernel's.
enum class Reference {
  exact,             // the exact kernel: answers with constructions (clipped polygons, hits)
  kernel_reference,  // KernelSpec::reference(): predicates, which `filtered` decides exactly
};

// What campaigns, the report and tests may rely on (Op's metadata, docs/engine.md).
struct Metadata {
  const char* section = "";
  Op::Cost cost = Op::Cost::construction;
  bool answers_are_predicates = false;
  bool exact_under_exact_kernels = true;
  bool exact_in_every_kernel = false;
  bool float_fails_on_its_families = true;  // read only when !exact_in_every_kernel
  Reference reference = Reference::exact;
  // Tags (bits of the table) that one eval answer cannot show (Op::tags_unseen_in_one_answer).
  std::uint32_t unseen_in_one_answer = 0;
};

// A point or a list of points of a case as hex-float strings (bit-exact requests).
inline nlohmann::json hex_point(const double* c, std::size_t dim) {
  nlohmann::json p = nlohmann::json::array();
  for (std::size_t i = 0; i < dim; ++i) p.push_back(hexfloat(c[i]));
  return p;
}
inline nlohmann::json hex_points(const double* c, std::size_t count, std::size_t dim) {
  nlohmann::json a = nlohmann::json::array();
  for (std::size_t i = 0; i < count; ++i) a.push_back(hex_point(c + i * dim, dim));
  return a;
}

// Runs f, returning nullopt when it threw a sightline::Error (the kernel had no answer).
template <class F>
auto attempt(F&& f) -> std::optional<decltype(f())> {
  try {
    return f();
  } catch (const Error&) {
    return std::nullopt;
  }
}

// Eval under kernel k: f(k, conv) builds the answer from the arguments converted by
// `conv`; an inexact conversion is recorded as "inexact_input".
template <class K, class F>
nlohmann::json evaluate_in(const K& k, F& f) {
  io::Converter<K> conv{k};
  nlohmann::json answer = f(k, conv);
  if (conv.inexact) answer["inexact_input"] = true;
  return answer;
}

// Eval under the kernel a KernelSpec names (evaluate_in).
template <class F>
nlohmann::json evaluate(const KernelSpec& kernel, F&& f) {
  return with_kernel(kernel, [&](const auto& k) { return evaluate_in(k, f); });
}

// evaluate, and the implicit kernel too (for ops whose bodies support implicit points).
template <class F>
nlohmann::json evaluate_or_implicit(const KernelSpec& kernel, F&& f) {
  return with_kernel_or_implicit(kernel, [&](const auto& k) { return evaluate_in(k, f); });
}

// The error code an answer names ({"error": "non_finite_result"}); internal when unknown.
inline ErrorCode error_code_named(std::string_view name) {
  for (int c = 0; c <= static_cast<int>(ErrorCode::internal); ++c)
    if (to_string(static_cast<ErrorCode>(c)) == name) return static_cast<ErrorCode>(c);
  return ErrorCode::internal;
}

// Whether an answer says its subject had none: {"error": CODE}, a string (an answer's own
// "error" member, first_hit's error bound, is not a code).
inline bool is_error_answer(const nlohmann::json& answer) {
  return answer.is_object() && answer.contains("error") && answer["error"].is_string();
}

// A required member of an answer, for parse_answer (Error(bad_argument) when absent).
inline const nlohmann::json& answer_member(const nlohmann::json& answer, std::string_view key) {
  if (!answer.is_object() || !answer.contains(key))
    throw Error(ErrorCode::bad_argument, "answer: missing \"" + std::string(key) + "\"");
  return answer.at(std::string(key));
}

}  // namespace sightline::spec

namespace sightline {

template <class Spec>
class SpecOp final : public Op {
 public:
  using Answer = typename Spec::Answer;
  static constexpr auto& kTags = Spec::tags;
  // Whether the spec computes its exact answers itself (Spec::reference(c)).
  static constexpr bool kOwnReference = requires(const Spec& s, const double* c) {
    { s.reference(c) } -> std::convertible_to<Answer>;
  };

  explicit SpecOp(Spec spec = {}) : spec_(std::move(spec)), meta_(spec_.metadata()) {}

  std::string name() const override { return spec_.name(); }
  std::string summary() const override { return spec_.summary(); }
  std::string section() const override { return meta_.section; }
  Cost case_cost() const override { return meta_.cost; }
  bool answers_are_predicates() const override { return meta_.answers_are_predicates; }
  bool exact_under_exact_kernels() const override { return meta_.exact_under_exact_kernels; }
  bool exact_in_every_kernel() const override { return meta_.exact_in_every_kernel; }
  bool float_fails_on_its_families() const override {
    return !meta_.exact_in_every_kernel && meta_.float_fails_on_its_families;
  }
  std::uint32_t tags_unseen_in_one_answer() const override { return meta_.unseen_in_one_answer; }
  bool supports_kernel(const KernelSpec& kernel) const override {
    if constexpr (requires { spec_.supports_kernel(kernel); }) return spec_.supports_kernel(kernel);
    else return Op::supports_kernel(kernel);
  }
  KernelSpec reference(const KernelSpec& kernel) const override {
    return meta_.reference == spec::Reference::kernel_reference ? kernel.reference() : KernelSpec{KernelFamily::exact, 0};
  }

  nlohmann::json eval(io::Args& args, const KernelSpec& kernel) const override { return spec_.eval(args, kernel); }
  nlohmann::json example_request() const override { return spec_.example(); }

  std::size_t case_size() const override { return Spec::case_size; }
  std::vector<std::string> families() const override { return spec_.families(); }
  std::vector<std::string> tags() const override { return kTags.ids(); }
  void generate(std::size_t family, Rng& rng, double* out) const override { spec_.generate(family, rng, out); }
  nlohmann::json case_request(const double* c) const override {
    nlohmann::json r = spec_.request(c);
    if (!r.contains("op")) r["op"] = spec_.name();
    return r;
  }

  void differential(const KernelSpec& kernel, const double* cases, std::size_t n, std::uint32_t* masks) const override {
    const KernelSpec ref = reference(kernel);
    dispatch(kernel, [&](const auto& k) {
      for (std::size_t i = 0; i < n; ++i) masks[i] = judge_kernel(k, ref, cases + i * Spec::case_size);
    });
  }

  std::uint32_t judge_answer(const double* c, const nlohmann::json& answer, const nlohmann::json& exact) const override {
    if (spec::is_error_answer(exact)) return 0;  // the case is invalid input
    if (spec::is_error_answer(answer)) {
      const ErrorCode code = spec::error_code_named(answer["error"].get<std::string>());
      if constexpr (requires { spec_.refusal_mask(c, code, std::declval<const Answer&>()); }) {
        if (const auto m = spec_.refusal_mask(c, code, spec_.parse_answer(exact))) return *m;
      }
      return error_mask(Error(code, "answer"));
    }
    return spec_.judge(c, spec_.parse_answer(answer), spec_.parse_answer(exact));
  }

  nlohmann::json reference_answer(const double* c) const override {
    const KernelSpec ref = reference(KernelSpec{KernelFamily::exact, 0});
    try {
      return spec_.answer_json(reference_run(ref, c));
    } catch (const Error& e) {
      return {{"error", std::string(to_string(e.code()))}};
    }
  }

  std::string picture(const double* c, const KernelSpec& kernel, int w, int h) const override {
    if constexpr (requires { spec_.picture(c, std::optional<Answer>{}, std::optional<Answer>{}, std::string{}, w, h); }) {
      const auto exact = spec::attempt([&] { return reference_run(reference(kernel), c); });
      const auto got = spec::attempt([&] { return run(kernel, c); });
      return spec_.picture(c, got, exact, kernel.name(), w, h);
    } else {
      (void)c, (void)kernel, (void)w, (void)h;
      return {};
    }
  }

  std::string answer_picture(const double* c, const nlohmann::json& answer, const std::string& who, int w, int h) const override {
    if constexpr (requires { spec_.picture(c, std::optional<Answer>{}, std::optional<Answer>{}, std::string{}, w, h); }) {
      const auto exact = spec::attempt([&] { return reference_run(reference(KernelSpec{KernelFamily::exact, 0}), c); });
      std::optional<Answer> got;
      if (answer.is_object() && answer.value("ok", false)) got = spec::attempt([&] { return spec_.parse_answer(answer); });
      return spec_.picture(c, got, exact, who, w, h);
    } else {
      (void)c, (void)answer, (void)who, (void)w, (void)h;
      return {};
    }
  }

  // libFuzzer: the spec's own invariant first (an independent reference, where it has
  // one), then the kernels whose answers must equal the reference's (filtered and
  // cgal-epick for predicates; exact and cgal-epeck for constructions, unless the op is a
  // heuristic) on the tags the spec guarantees for the case, then the inexact kernels,
  // counted. A kernel that is its own reference is skipped: comparing it with itself
  // could never fail.
  int check_invariants(const double* c) const override {
    if constexpr (requires { spec_.invariant_violation(c); }) {
      if (const auto v = spec_.invariant_violation(c)) abort_on(c, "the exact kernel", *v);
    }
    std::uint32_t guaranteed = ~0u;
    if constexpr (requires { spec_.exact_guarantee(c); }) guaranteed = spec_.exact_guarantee(c);
    std::vector<KernelFamily> must, counted{KernelFamily::float_, KernelFamily::double_};
    if (meta_.answers_are_predicates) must = {KernelFamily::filtered, KernelFamily::cgal_epick};
    else {
      if (meta_.exact_under_exact_kernels) must = {KernelFamily::exact, KernelFamily::cgal_epeck};
      counted.push_back(KernelFamily::filtered);
    }
    for (const auto k : must) {
      const KernelSpec kernel{k, 0};
      if (!kOwnReference && reference(kernel) == kernel) continue;
      std::uint32_t mask = 0;
      differential(kernel, c, 1, &mask);
      if ((mask & guaranteed) != 0)
        abort_on(c, kernel.name(), "disagrees with " + (kOwnReference ? std::string("the op's reference") : reference(kernel).name()));
    }
    int disagreements = 0;
    for (const auto k : counted) {
      std::uint32_t mask = 0;
      differential(KernelSpec{k, 0}, c, 1, &mask);
      disagreements += mask != 0;
    }
    return disagreements;
  }

  const Spec& spec() const { return spec_; }

 private:
  // with_kernel, or with_kernel_or_implicit for specs whose run() takes implicit points.
  template <class F>
  static decltype(auto) dispatch(const KernelSpec& kernel, F&& f) {
    if constexpr (requires { Spec::implicit_points; }) {
      if constexpr (Spec::implicit_points) return with_kernel_or_implicit(kernel, std::forward<F>(f));
      else return with_kernel(kernel, std::forward<F>(f));
    } else {
      return with_kernel(kernel, std::forward<F>(f));
    }
  }
  Answer run(const KernelSpec& kernel, const double* c) const {
    return dispatch(kernel, [&](const auto& k) { return spec_.run(k, c); });
  }
  // The exact answer: the spec's own reference, or run() under the reference kernel.
  Answer reference_run(const KernelSpec& ref, const double* c) const {
    if constexpr (kOwnReference) {
      (void)ref;
      return spec_.reference(c);
    } else {
      return run(ref, c);
    }
  }

  std::uint32_t error_mask(const Error& e) const {
    if constexpr (requires { spec_.error_mask(e); }) return spec_.error_mask(e);
    else return kTags.bit(tags::non_finite);
  }

  // The reference's answer, or nullopt when it rejects the case (invalid input, which no
  // kernel is blamed for: a shrunk case may no longer be valid).
  std::optional<Answer> exact_answer(const KernelSpec& ref, const double* c) const {
    if (meta_.cost == Cost::predicate) return spec::attempt([&] { return reference_run(ref, c); });
    // A campaign runs every kernel on the same chunk of cases, and the exact answer costs
    // more than most kernels': computed once per thread, op instance, reference and case.
    thread_local std::unordered_map<std::string, std::optional<Answer>> cache;
    std::string key(sizeof(this) + sizeof(ref.family) + sizeof(ref.bits) + Spec::case_size * sizeof(double), '\0');
    const void* self = this;
    char* p = key.data();
    std::memcpy(p, &self, sizeof self), p += sizeof self;
    std::memcpy(p, &ref.family, sizeof ref.family), p += sizeof ref.family;
    std::memcpy(p, &ref.bits, sizeof ref.bits), p += sizeof ref.bits;
    std::memcpy(p, c, Spec::case_size * sizeof(double));
    if (const auto it = cache.find(key); it != cache.end()) return it->second;
    if (cache.size() >= 8192) cache.clear();
    auto r = spec::attempt([&] { return reference_run(ref, c); });
    cache.emplace(std::move(key), r);
    return r;
  }

  template <class K>
  std::uint32_t judge_kernel(const K& k, const KernelSpec& ref, const double* c) const {
    const std::optional<Answer> exact = exact_answer(ref, c);
    if (!exact) return 0;
    std::optional<Answer> got;
    try {
      got.emplace(spec_.run(k, c));
    } catch (const Error& e) {
      return error_mask(e);
    }
    return spec_.judge(c, *got, *exact);
  }

  [[noreturn]] void abort_on(const double* c, const std::string& who, const std::string& what) const {
    std::fprintf(stderr, "sightline invariant violated: %s: %s %s on %s\n", name().c_str(), who.c_str(), what.c_str(),
                 case_request(c).dump().c_str());
    std::abort();
  }

  Spec spec_;
  spec::Metadata meta_;
};

template <class Spec>
OpPtr make_spec_op(Spec spec = {}) {
  return std::make_unique<SpecOp<Spec>>(std::move(spec));
}

}  // namespace sightline
