// `sightline coverage`: the sampling schemes of CG:PP 36.9.1 measured against exact
// analytic coverage (docs/coverage.md): the error of every scheme on edges of many slopes,
// on fans of triangles that share edges and a vertex (and how often each scheme conflates
// there), the worked Exercise 36.7, and alpha-to-coverage with correlated and independent
// masks. Markdown tables on standard output; everything in exact arithmetic, so the errors
// are the schemes' own.
#pragma once

#include <cstdint>
#include <string>

namespace sightline {

struct CoverageTableOptions {
  std::uint64_t edges = 4000;  // edge cases (random slope and offset through the pixel)
  std::uint64_t fans = 2000;   // fans of six triangles around a vertex in the pixel
  std::uint64_t seed = 1;
};

// The tables as markdown, with the command line that reproduces them.
std::string coverage_tables(const CoverageTableOptions& options);

}  // namespace sightline
