// An op of the differential oracle: one algorithm's (or predicate's) entry point into
// eval, fuzz campaigns, shrinking and the report. The engine knows nothing else about it.
//
// A case is a fixed-length array of float-representable doubles (the op's layout), so the
// engine can generate, store (hex floats), shrink and replay any op's cases generically.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <sightline/fuzz/engine/kernel_spec.hpp>
#include <sightline/fuzz/engine/request.hpp>
#include <sightline/fuzz/rng.hpp>

namespace sightline {

class Op {
 public:
  virtual ~Op() = default;

  virtual std::string name() const = 0;
  virtual std::string summary() const = 0;
  virtual std::string section() const = 0;  // report section, e.g. "Predicates"

  // --- eval ---
  // Answers one request (already checked to be an object with this op's name), reading
  // every argument through `args` (so that unknown keys are errors and the parameters used
  // are echoed, docs/eval.md); throws sightline::Error for bad input and for input beyond
  // the op's documented limits (limit_exceeded).
  virtual nlohmann::json eval(io::Args& args, const KernelSpec& kernel) const = 0;
  // Whether the op's algorithm bodies run under `kernel`. Every kernel but `implicit`
  // (whose points only some bodies support: docs/kernels.md); eval and campaigns
  // refuse the others with throw_unsupported_kernel before running anything.
  virtual bool supports_kernel(const KernelSpec& kernel) const { return kernel.family != KernelFamily::implicit; }
  // A documented example request, without "op" and "kernel".
  virtual nlohmann::json example_request() const = 0;

  // --- differential campaigns ---
  virtual std::size_t case_size() const = 0;           // doubles per case
  virtual std::vector<std::string> families() const = 0;  // input families, e.g. random, degenerate
  virtual std::vector<std::string> tags() const = 0;      // failure tags the comparison can return
  virtual void generate(std::size_t family, Rng& rng, double* out) const = 0;
  // Runs `kernel` on n cases (case_size() doubles each) and compares with its reference
  // (KernelSpec::reference()); masks[i] gets bit t set when tags()[t] applies to case i.
  virtual void differential(const KernelSpec& kernel, const double* cases, std::size_t n, std::uint32_t* masks) const = 0;
  // The eval request (without "kernel") that replays one case, with hex-float coordinates.
  virtual nlohmann::json case_request(const double* c) const = 0;
  // What `kernel` answers on the case, as eval would answer it.
  nlohmann::json outcome(const KernelSpec& kernel, const double* c) const;
  // The tags (bits of tags()) that apply to `answer`, an eval answer to case_request(c)
  // from any subject ({"error": CODE} when it had none), judged against `exact`, the
  // reference's answer: the same judge as differential()'s, on JSON (every op is a spec,
  // fuzz/engine/spec_op.hpp, whose adapter implements it).
  virtual std::uint32_t judge_answer(const double* c, const nlohmann::json& answer, const nlohmann::json& exact) const = 0;
  // The tags (bits of tags()) that one eval answer cannot show, so judge_answer() gives a
  // subset of differential()'s there: backface's vertex dependence needs the answers for
  // every vertex; a BSP tree's wrong-side fragments are not in eval's answer.
  virtual std::uint32_t tags_unseen_in_one_answer() const { return 0; }
  // The answer judge_answer() compares with: the reference's answer ({"error": CODE} when
  // it rejects the case: nothing is judged there), computed without the eval round trip
  // (subjects' throughput). For most ops it is the exact kernel's; ops whose judge needs
  // more (a brute-force scan, a count on a stabler line) compute their own.
  virtual nlohmann::json reference_answer(const double* c) const = 0;
  // The kernel whose answer is shown as the exact one next to `kernel`'s (failure records,
  // the report): `exact` by default, since most ops construct geometry that `filtered`
  // rounds; predicate ops answer with `kernel.reference()` (filtered decides exactly).
  virtual KernelSpec reference(const KernelSpec& kernel) const {
    (void)kernel;
    return KernelSpec{KernelFamily::exact, 0};
  }
  // An SVG picture of a case and of what `kernel` answered (width x height), or empty.
  virtual std::string picture(const double* c, const KernelSpec& kernel, int width, int height) const {
    (void)c, (void)kernel, (void)width, (void)height;
    return {};
  }
  // The same picture for an external subject's answer (an eval answer object), named `who`.
  virtual std::string answer_picture(const double* c, const nlohmann::json& answer, const std::string& who, int width, int height) const {
    (void)c, (void)answer, (void)who, (void)width, (void)height;
    return {};
  }
  // True for ops whose algorithm is designed to show no failure in any kernel (watertight ray
  // casting): the campaign tests then expect none from float instead of some.
  virtual bool exact_in_every_kernel() const { return false; }

  // --- metadata that campaigns and tests rely on (never the name or the section title) ---
  // What one case costs to run and judge: a predicate (microseconds), a construction (ray,
  // clip: tens of microseconds), a whole scene (BSP trees, depth sorts: milliseconds).
  enum class Cost { predicate, construction, scene };
  virtual Cost case_cost() const { return Cost::construction; }
  // True when every answer is a predicate's sign, so kernels with exact predicates and
  // rounded constructions (filtered, cgal-epick) must agree with exact too; false when
  // answers include constructions, which only kernels with exact constructions reproduce.
  virtual bool answers_are_predicates() const { return false; }
  // False for heuristics whose answers are wrong even in exact arithmetic (the painter's
  // sort misorders overlapping polygons): their exact-kernel failures are measured.
  virtual bool exact_under_exact_kernels() const { return true; }
  // Whether float must show failures on the op's families: not for ops exact in every
  // kernel, and not for ops whose families float happens to decide (measured only).
  virtual bool float_fails_on_its_families() const { return !exact_in_every_kernel(); }
  // libFuzzer: the invariants that must hold under exact kernels (a violation is a bug in
  // sightline and aborts). Returns the number of inexact kernels that disagreed (counted).
  virtual int check_invariants(const double* c) const = 0;
};

using OpPtr = std::unique_ptr<Op>;

// All registered ops, in report order. An op family registers itself in registry.cpp.
const std::vector<OpPtr>& ops();
const Op& find_op(const std::string& name);  // throws Error(unknown_op)

}  // namespace sightline
