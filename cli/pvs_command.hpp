// `sightline pvs SCENE [--from X,Y,Z | --sector N] [--stabbing-lines] [-o top.svg]`: the conservative PVS of an
// indoor scene's sectors (geom/portal/pvs.hpp), printed, and a top view of the scene with
// each kept portal sequence's shrinking frustum (the chapter's Figure 36.19), as SVG.
#pragma once

#include <array>
#include <optional>
#include <ostream>
#include <string>

namespace sightline {

struct PvsCommandOptions {
  std::string scene;  // .obj (an indoor scene file) or .json (the portal ops' keys)
  std::string out;    // the top view (.svg); "" for none
  std::optional<std::array<double, 3>> from;
  std::optional<long long> sector;
  std::string kernel = "exact";  // the clipped portals are constructions: exact never drops a visible sector
  bool stabbing_lines = false;   // also Teller's stabbing-line test per kept sequence (a tighter set)
  int width = 800, height = 800;
};

// Prints the PVS of the source (the sectors holding --from, or --sector), or of every
// sector when no source is given; writes the top view when `out` is set (it needs a
// source). Throws sightline::Error.
int run_pvs_command(const PvsCommandOptions& options, std::ostream& text);

}  // namespace sightline
