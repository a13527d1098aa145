// BSP trees, Newell's depth sort and the painter's sorts as ops of the differential
// oracle: bsp_build, bsp_order, depth_sort, painter and bsp_visible (docs/bsp.md).
#pragma once

#include <vector>

#include <sightline/fuzz/engine/op.hpp>

namespace sightline {

void add_bsp_ops(std::vector<OpPtr>& ops);

}  // namespace sightline
