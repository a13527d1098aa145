// Clipping and culling as ops of the differential oracle (issue 5): clip2d, clip_crack,
// clip_near, clip_frustum, cull_frustum and backface.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <sightline/fuzz/engine/op.hpp>

namespace sightline {

void add_clip_ops(std::vector<OpPtr>& ops);

// What the cull_frustum libFuzzer target asserts on a case (cull_frustum's layout): the
// exact kernel's answer against an independent reference computed another way, in
// rationals: an object is culled iff, for some plane n.x + d = 0, every point of it has
// n.x + d < 0 — all three triangle vertices, all eight box corners (not the p-vertex), or
// the sphere's signed distance n.c + d + r |n| (|n| bracketed between rationals until the
// sign is certain, not squared away). Invalid cases (a zero normal, min > max, a negative
// radius) must be rejected. Returns a description of a violation.
std::optional<std::string> cull_frustum_reference_violation(const double* c);
// The reference's verdict: culled or not, nullopt for an invalid case.
std::optional<bool> cull_frustum_reference(const double* c);

}  // namespace sightline
