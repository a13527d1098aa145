// BSP trees, Newell's depth sort and the painter's sorts as ops of the differential
// oracle: bsp_build, bsp_order, depth_sort, painter and bsp_visible (docs/bsp.md).
#pragma once

#include <string_view>
#include <vector>

#include <sightline/fuzz/engine/op.hpp>
#include <sightline/predicates/error.hpp>

namespace sightline {

void add_bsp_ops(std::vector<OpPtr>& ops);

// The failure tag (an id of fuzz/tags.hpp) that a kernel's Error stands for in these ops,
// decided by its code alone: no_convergence is nontermination, limit_exceeded is
// fragment-blowup, any other code is rejected-input.
std::string_view bsp_error_tag(const Error& e);

}  // namespace sightline
