// Shrinking a failing case to a minimal counterexample: coordinates with as few significant
// bits and as small exponents as possible, still float-representable, still failing with
// the same tag under the same kernel.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include <sightline/fuzz/engine/op.hpp>

namespace sightline {

// The complexity the shrinker minimises: per coordinate, its significant bits plus an
// eighth of its binary exponent's magnitude (zero costs nothing).
double case_complexity(const std::vector<double>& c);

// Greedy shrinking; stops at a local minimum, after `max_evaluations` kernel runs, or after
// `max_seconds` (0: no limit), returning the smallest failing case found so far.
std::vector<double> shrink_case(const Op& op, const KernelSpec& kernel, std::uint32_t tag_mask, std::vector<double> c,
                                int max_evaluations = 3000, double max_seconds = 0);
// The same with any judge of a case (an external subject asked again): `judge(c)` returns
// the case's tag mask.
std::vector<double> shrink_case(const std::function<std::uint32_t(const double*)>& judge, std::uint32_t tag_mask,
                                std::vector<double> c, int max_evaluations = 3000, double max_seconds = 0);

}  // namespace sightline
