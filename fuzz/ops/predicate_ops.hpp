// The predicates of the foundation as ops of the differential oracle: orient2d, orient3d,
// side_of_plane, dot_sign and compare_squared_distance.
#pragma once

#include <vector>

#include <sightline/fuzz/engine/op.hpp>

namespace sightline {

void add_predicate_ops(std::vector<OpPtr>& ops);

}  // namespace sightline
