// Sectors, portals and potentially visible sets as ops of the differential oracle:
// sectors, pvs and portal_render (docs/portals.md).
#pragma once

#include <vector>

#include <sightline/fuzz/engine/op.hpp>

namespace sightline {

void add_portal_ops(std::vector<OpPtr>& ops);

}  // namespace sightline
