// render --aa SCHEME: the exactly visible regions (cli/visible_regions.hpp) rasterized to a
// PNG with one of the coverage schemes of geom/coverage/ (issue 18):
//   exact      each pixel = Σ_regions colour × exact area of the region in the pixel
//              + (1 − Σ area) × background (geom/coverage/coverage_raster.hpp): no OVER,
//              so a flat-coloured mesh has no seam at any shared edge;
//   ssaa:N     N = m² samples on the ordered m × m grid (m = 1 .. 16), each sample shows the
//              region covering it (the fill rule gives a sample on a shared edge to one region);
//   msaa:N     the standard N-sample pattern (N = 1, 2, 4, 8, 16): one shade per region and
//              pixel, written to its covered samples. Regions are flat-coloured, so the
//              picture is SSAA's with this pattern;
//   abuffer    Carpenter's 4 × 8 fragment masks, resolved front to back (geom/coverage/abuffer.hpp);
//   csaa       16 coverage samples, 4 colour slots (geom/coverage/csaa.hpp), fragments
//              submitted back to front, as a painter's-order renderer would draw them.
// The regions' rational vertices are taken into the --kernel's numbers (exactly under
// exact and cgal-epeck: the areas are exact rationals; rounded to nearest in the others)
// and every coverage decision and area is computed there.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include <sightline/fuzz/engine/kernel_spec.hpp>

#include "png.hpp"
#include "visible_regions.hpp"

namespace sightline {

struct AaScheme {
  enum class Kind { exact, ssaa, msaa, abuffer, csaa };
  Kind kind = Kind::exact;
  int samples = 0;  // per pixel (ssaa, msaa; 32 for abuffer, 16 for csaa; 0 for exact)
  std::string text;
};

// "exact", "ssaa:N", "msaa:N", "abuffer" or "csaa"; Error(bad_argument) naming what is wrong.
AaScheme parse_aa(const std::string& text);

// One region to draw: its rings (outer counter-clockwise, holes clockwise, as
// visible_regions gives them), its fill (RGB in [0, 1]).
struct AaRegion {
  std::vector<ScreenRing> rings;
  std::array<double, 3> fill;
};

struct AaStats {
  std::size_t pixel_visits = 0;  // region-pixel pairs examined
  std::size_t fragments = 0;     // region-pixel pairs with coverage
  std::size_t inexact_vertices = 0;  // vertices the kernel's numbers could not hold exactly
  std::size_t csaa_evictions = 0, csaa_dropped = 0;
};

// The regions (front to back, not overlapping) on a white background, width × height pixels.
RgbImage rasterize_regions(const std::vector<AaRegion>& regions, int width, int height, const AaScheme& scheme, const KernelSpec& kernel,
                           AaStats& stats);

}  // namespace sightline
