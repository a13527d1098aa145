// Sectors, portals and potentially visible sets as ops of the differential oracle:
// sectors and pvs (docs/portals.md).
#pragma once

#include <vector>

#include <sightline/fuzz/engine/op.hpp>

namespace sightline {

void add_portal_ops(std::vector<OpPtr>& ops);

}  // namespace sightline
