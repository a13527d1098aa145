// `sightline depth`: the resolvable step of depth encodings and formats over a distance
// range, printed and plotted (docs/depth.md).
#pragma once

#include <string>
#include <vector>

namespace sightline {

struct DepthCommandOptions {
  std::string near_, far_;       // distances, as eval numbers ("0.1", "1/10")
  std::string encodings;         // comma-separated; empty: all
  std::string formats;           // comma-separated; empty: all but exact (which resolves everything)
  std::string compute = "exact";
  std::string at;                // comma-separated distances; empty: log spaced from near to far
  std::string step;              // a separation: also print the smallest near plane resolving it at each distance
  std::string zfight;            // a relative separation: also print each curve's z-fighting rate for pairs that far apart
  std::string out;               // the log-log plot (SVG); the representable-points picture goes beside it
  int points = 9;                // printed distances (log spaced)
};

// Prints the table to `out_text`; writes the pictures when options.out is set. Throws
// sightline::Error for bad options (exit status 2).
int run_depth(const DepthCommandOptions& options, std::string& out_text);

}  // namespace sightline
