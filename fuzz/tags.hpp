// Failure-mode tags: stable identifiers shared by the tests, `sightline fuzz`,
// `sightline report` and docs/failure-modes.md.
#pragma once

#include <string_view>

namespace sightline::tags {

struct TagInfo {
  std::string_view id;
  std::string_view meaning;
  std::string_view avoid;
};

// Predicates.
inline constexpr TagInfo sign_flip{"sign-flip", "the kernel returned the opposite of the exact sign",
                                   "decide with an exact or filtered predicate (the `filtered` kernel)"};
inline constexpr TagInfo false_zero{"false-zero", "the kernel returned zero (degenerate) where the exact sign is not zero",
                                    "decide with an exact or filtered predicate; never compare a rounded value with an epsilon"};
inline constexpr TagInfo false_nonzero{"false-nonzero",
                                       "the kernel returned a sign where the input is exactly degenerate (collinear, coplanar)",
                                       "decide with an exact or filtered predicate; degenerate inputs need exact zero tests"};
inline constexpr TagInfo non_finite{"non-finite",
                                    "the kernel's evaluation overflowed to NaN (inf - inf), or the input did not fit its number type, so it had no answer",
                                    "use a kernel with a certified range that falls back (filtered), or rescale the input"};

// Rays and visibility.
inline constexpr TagInfo edge_leak{"edge-leak",
                                   "a ray through a closed mesh crossed it fewer times than the exact ray does (it slipped through a shared edge or vertex), or a segment through the mesh was reported visible",
                                   "use the watertight test (exact edge-function signs on the sheared coordinates) or the exact orient3d method"};
inline constexpr TagInfo double_hit{"double-hit",
                                    "a ray crossed a closed mesh more times than the exact ray does: a shared edge or vertex was counted by several triangles",
                                    "use a test with a tie-break rule on zero edge functions (watertight, exact); closed bounds u >= 0, v >= 0, u + v <= 1 count edges twice even in exact arithmetic"};
inline constexpr TagInfo self_hit{"self-hit",
                                  "a ray spawned from a surface point hit that same surface again (shadow acne)",
                                  "bump the origin by the hit point's own rounding error bound along the normal, rounded away (the error-bound policy)"};
inline constexpr TagInfo occluder_skipped{"occluder-skipped",
                                          "the bumped origin of a spawned ray jumped over geometry that the exact ray hits (light leak)",
                                          "offset by the error bound of the point rather than by a fixed epsilon; the offset must scale with the rounding, not with the scene"};
inline constexpr TagInfo wrong_first_hit{"wrong-first-hit",
                                         "the ray query returned a different nearest primitive (or hit where the exact ray misses, or the reverse)",
                                         "decide hits with exact predicates (filtered kernel, watertight or exact method); near-ties in t need exact depth comparisons"};

inline constexpr TagInfo all[] = {sign_flip, false_zero, false_nonzero, non_finite, edge_leak, double_hit, self_hit, occluder_skipped, wrong_first_hit};

}  // namespace sightline::tags
