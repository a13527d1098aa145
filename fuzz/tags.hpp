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

inline constexpr TagInfo all[] = {sign_flip, false_zero, false_nonzero, non_finite};

}  // namespace sightline::tags
