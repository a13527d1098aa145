// `sightline render --portals`: portal rendering (geom/portal/portal_render.hpp) of an
// indoor scene from a camera, each drawn wall piece (a wall of a reached sector clipped to
// the sector's region) in pixels. No depth buffer: for convex sectors the pieces are the
// exactly visible parts of the walls (docs/portals.md), so they do not overlap.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include <gmpxx.h>

#include <sightline/fuzz/engine/kernel_spec.hpp>
#include <sightline/fuzz/ops/raster_ops.hpp>

#include "indoor_input.hpp"

namespace sightline {

struct PortalPiece {
  std::size_t sector, face;                   // face: the wall's index in the scene (the detail's, for a detail)
  std::vector<std::array<double, 2>> pixels;  // the drawn part, in picture coordinates (y down)
  bool detail = false;                        // a detail object's piece
  std::size_t reflections = 0;                // mirrors the line of sight passed
  std::size_t visit = 0;                      // the sector visit that drew it
};

struct PortalPicture {
  std::vector<PortalPiece> pieces;  // in drawing order: walls by visit, then details, deepest visit first
  std::size_t sectors = 0, portals = 0, visits = 0, depth = 0;
};

// Pixel (i, j)'s centre is the ray of screen point ((2i + 1 − W) / W tan_x, (H − 2j − 1) / H
// tan_y), as the portal_render op's oracle casts it; a screen point (x, y) is drawn at
// (W (1 + x / tan_x) / 2, H (1 − y / tan_y) / 2). `rectangle`: the screen-rectangle regions,
// else the exact polygons. Throws what Sectors and portal_render throw. (This header leaves
// out portal_render.hpp, whose ScreenPolygon is not cli/visible_regions.hpp's.)
PortalPicture portal_picture(const IndoorInput& in, const raster_camera::Frame& frame, const mpq_class& near_, bool rectangle,
                             const KernelSpec& kernel);

}  // namespace sightline
