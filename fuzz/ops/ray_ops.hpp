// Ray casting and bumping as ops of the differential oracle (section "Rays and visibility"):
// ray_triangle, first_hit, visible, depth_complexity, quantitative_invisibility, bump, the
// closed-mesh leak ops leak_<method> and the spawned-ray ops spawn_<policy>.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <sightline/fuzz/engine/op.hpp>

namespace sightline {

void add_ray_ops(std::vector<OpPtr>& ops);

// What the ray_triangle libFuzzer target asserts on a case (ray_triangle's layout: origin,
// direction, triangle, method): the exact kernel's answer against an independent reference,
// Cramer's rule in rationals for o + t d = a + u (b - a) + v (c - a). Where the reference is
// strict (u, v, 1 - u - v and t all non-zero, the ray not parallel to the plane) the method
// must hit exactly when all four are positive, and then at the reference's t; boundary cases
// are the methods' tie-breaks and are not judged. Returns a description of a violation.
std::optional<std::string> ray_triangle_reference_violation(const double* c);
// The reference's verdict on a case (hit or miss), or nullopt where it is not strict.
std::optional<bool> ray_triangle_reference_hit(const double* c);

}  // namespace sightline
