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

// BSP trees and depth sorts.
inline constexpr TagInfo misordered_sample{"misordered-sample",
                                           "a sample ray is painted last by a polygon that is not the one it meets first (exact oracle)",
                                           "order by an exact BSP tree or Newell's sort under an exact kernel; a sort by one depth key per polygon is a heuristic"};
inline constexpr TagInfo crack{"crack",
                               "the fragments of a polygon do not cover exactly its area, or a sample that meets a polygon is painted by none",
                               "cut shared edges canonically (geom/clip/cut.hpp) and construct cut points exactly (the exact kernel)"};
inline constexpr TagInfo wrong_side_fragment{"wrong-side-fragment",
                                             "a rounded cut vertex lies strictly on the wrong side of a splitting plane above its fragment",
                                             "construct cut points exactly, or classify with the source polygon's plane and tolerate on-plane cut points"};
inline constexpr TagInfo fragment_blowup{"fragment-blowup",
                                         "the kernel made more fragments than the exact tree or sort, or hit the fragment limit",
                                         "decide sides with exact predicates so rounding does not split polygons that lie on one side"};
inline constexpr TagInfo nontermination{"nontermination",
                                        "the depth sort did not reach an order within its step limit (contradictory rounded decisions)",
                                        "decide every depth-sort test with exact predicates; keep a step limit"};
inline constexpr TagInfo wrong_visibility{"wrong-visibility",
                                          "visible(P, Q) differs from the exact answer",
                                          "search both children when P or Q lies on a splitting plane, and decide with exact predicates"};
inline constexpr TagInfo rejected_input{"rejected-input",
                                        "the kernel rejected valid input (a polygon judged non-planar, non-convex or degenerate by rounded predicates)",
                                        "validate input with exact predicates (the filtered kernel)"};

inline constexpr TagInfo all[] = {sign_flip, false_zero, false_nonzero, non_finite, misordered_sample, crack, wrong_side_fragment,
                                  fragment_blowup, nontermination, wrong_visibility, rejected_input};

}  // namespace sightline::tags
