// render --visible-only: the exactly visible region of each face in screen space.
//
// The input is the projected fragments of a picture in front-to-back order (the reverse of
// a correct painting order) with exact rational screen coordinates. Fragment i's visible
// region is its projection minus the union of the projections of the fragments before it;
// the regions of one face's fragments are merged into the face's region. Every operation
// is an exact Boolean set operation (CGAL's Polygon_set_2 on the
// Exact_predicates_exact_constructions_kernel, in visible_regions.cpp, which alone includes
// CGAL): no two regions overlap, their union is the union of the fragments, and a vertex of
// one region on another region's boundary is a vertex of that region too (no T-junctions:
// neighbours share their boundary vertices exactly).
//
// This is 2D exact computational geometry over rationals, not a kernel-generic algorithm:
// it lives in cli/ (beside the command that uses it) because it needs exact constructions
// of segment intersections whatever kernel ordered the fragments.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include <gmpxx.h>

namespace sightline {

using ScreenPoint = std::array<mpq_class, 2>;
using ScreenRing = std::vector<ScreenPoint>;

// A projected polygon of face `face` (simple; either orientation; repeated consecutive
// points allowed). A polygon with no area is ignored.
struct ScreenPolygon {
  std::size_t face = 0;
  ScreenRing ring;
};

struct VisibleRegionsOptions {
  // Clip each fragment to its face's projection and give each face what of its projection
  // no fragment covers (in front-to-back order of the faces' first fragments): for
  // fragments whose cut points were rounded (an inexact kernel), so that the union of the
  // regions is exactly the union of the faces. `faces[f]` is face f's projection.
  bool clip_to_faces = false;
};

// One face's visible region: closed rings (the last point is not repeated), outer
// boundaries counter-clockwise and holes clockwise in (x, y); read with the even-odd rule.
struct VisibleRegion {
  std::size_t face = 0;
  std::vector<ScreenRing> rings;
};

struct VisibleRegionsResult {
  std::vector<VisibleRegion> regions;  // in front-to-back order of the faces' first fragments; faces with nothing visible omitted
  std::size_t fragments_used = 0;      // fragments with area (simple polygons)
  std::size_t fragments_not_simple = 0;  // projections that are not simple polygons (rounded fragments only), left to the filling
  std::size_t filled_pieces = 0;       // polygons added by clip_to_faces's filling
  std::size_t junction_vertices = 0;   // vertices inserted into neighbours' edges
};

// `faces` is read only with options.clip_to_faces (then every fragment's face must index it).
VisibleRegionsResult visible_regions(const std::vector<ScreenPolygon>& front_to_back, const std::vector<ScreenPolygon>& faces,
                                     const VisibleRegionsOptions& options);

}  // namespace sightline
