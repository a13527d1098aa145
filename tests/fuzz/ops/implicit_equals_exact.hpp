// Shared by the op tests of the ops that run under the implicit kernel (bsp_ops_test,
// clip_ops_test, ray_ops_test): on `per_family` generated cases of every family, the implicit kernel
// shows no tag in the differential (judged against the exact kernel's answer) — for a
// heuristic op (the painter, wrong in every kernel) the exact kernel's own tags — its
// outcome (the eval-shaped answer: exact rationals) equals the exact kernel's, and on the
// first `invariant_cases` of each family the libFuzzer invariants hold (check_invariants
// aborts when implicit != exact).
#pragma once

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <sightline/fuzz/engine/op.hpp>
#include <sightline/fuzz/rng.hpp>

namespace sightline::test {

struct ImplicitComparison {
  std::size_t compared = 0;  // cases whose exact outcome is an answer (not an error)
  std::size_t nonempty = 0;  // of those, answers holding a point list ("[[")
};

inline ImplicitComparison expect_implicit_equals_exact(const Op& op, Rng& rng, std::size_t per_family, std::size_t invariant_cases) {
  const KernelSpec implicit{KernelFamily::implicit, 0}, exact{KernelFamily::exact, 0};
  EXPECT_TRUE(op.supports_kernel(implicit)) << op.name();
  ImplicitComparison r;
  for (std::size_t family = 0; family < op.families().size(); ++family)
    for (std::size_t i = 0; i < per_family; ++i) {
      std::vector<double> c(op.case_size());
      op.generate(family, rng, c.data());
      std::uint32_t mask = ~0u, exact_mask = 0u;
      op.differential(implicit, c.data(), 1, &mask);
      if (!op.exact_under_exact_kernels()) op.differential(exact, c.data(), 1, &exact_mask);
      EXPECT_EQ(mask, exact_mask) << op.case_request(c.data()).dump();
      const nlohmann::json a = op.outcome(implicit, c.data()), b = op.outcome(exact, c.data());
      EXPECT_EQ(a, b) << op.case_request(c.data()).dump();
      r.compared += !b.contains("error");
      r.nonempty += b.dump().find("[[") != std::string::npos;
      if (i < invariant_cases) op.check_invariants(c.data());
    }
  return r;
}

}  // namespace sightline::test
