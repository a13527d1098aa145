// Rounding doubles to the float grid, for test meshes and cases that every kernel must see
// identically (float-representable coordinates).
//
// Out of line on purpose: GCC 12.2 (Debian 12) miscompiles inlined double -> float ->
// double round trips in its SLP vectorizer (-O2 and -O3): in
// `for (auto& p : points) for (double& c : p) c = double(float(c));` over
// std::array<double, 3> it kept only the third conversion. A call the vectorizer cannot
// see into is never merged, so the conversion happens for every coordinate without
// imposing -fno-tree-slp-vectorize on anyone. tests/fuzz/meshes_test.cpp
// (Meshes.CoordinatesAreFloats) fails on a build where meshes::round_to_float drops them.
#pragma once

namespace sightline {

// x rounded to the nearest float (ties to even), as a double.
[[gnu::noinline]] inline double to_float_grid(double x) { return static_cast<double>(static_cast<float>(x)); }

// Whether x is a float, exactly.
inline bool is_float(double x) { return to_float_grid(x) == x; }

}  // namespace sightline
