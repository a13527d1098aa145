// Clipping and culling as ops of the differential oracle (issue 5): clip2d, clip_crack,
// clip_near, clip_frustum, cull_frustum and backface.
#pragma once

#include <vector>

#include <sightline/fuzz/engine/op.hpp>

namespace sightline {

void add_clip_ops(std::vector<OpPtr>& ops);

}  // namespace sightline
