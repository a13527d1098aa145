// Ray casting and bumping as ops of the differential oracle (section "Rays and visibility"):
// ray_triangle, first_hit, visible, depth_complexity, quantitative_invisibility, bump, the
// closed-mesh leak ops leak_<method> and the spawned-ray ops spawn_<policy>.
#pragma once

#include <vector>

#include <sightline/fuzz/engine/op.hpp>

namespace sightline {

void add_ray_ops(std::vector<OpPtr>& ops);

}  // namespace sightline
