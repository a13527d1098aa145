// Partial coverage as ops of the differential oracle (issue 18): pixel_coverage, the exact
// area of a polygon inside one pixel (geom/coverage/pixel_coverage.hpp).
#pragma once

#include <vector>

#include <sightline/fuzz/engine/op.hpp>

namespace sightline {

void add_coverage_ops(std::vector<OpPtr>& ops);

}  // namespace sightline
