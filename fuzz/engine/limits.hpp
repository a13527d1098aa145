// The input limits of the eval ops (docs/eval.md, "Limits"). Within them every op answers
// in time roughly linear in its input (the quadratic algorithms, Newell's depth sort and
// the BSP build, get smaller limits so that their worst case stays within seconds); beyond
// them a request is refused with Error(limit_exceeded) naming the limit.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include <sightline/predicates/error.hpp>

namespace sightline::limits {

inline constexpr std::size_t polygon_vertices = std::size_t(1) << 16;  // vertices of one clip, cull or backface polygon
inline constexpr std::size_t clip2d_work = std::size_t(1) << 22;       // clip2d: vertex visits of its passes (Clip2dOptions::max_work)
inline constexpr std::size_t clip_crack_boundary = std::size_t(1) << 11;  // clip_crack: boundary vertices
inline constexpr std::size_t attributes = 64;                          // attributes per vertex
inline constexpr std::size_t scene_polygons = std::size_t(1) << 16;    // ray ops and painter: polygons of a scene
inline constexpr std::size_t scene_vertices = std::size_t(1) << 20;    // every scene: vertices over all polygons
inline constexpr std::size_t bsp_polygons = 256;                       // bsp_build, bsp_order, bsp_visible
inline constexpr std::size_t portal_walls = 1024;                       // sectors, pvs, portal_render: walls of a scene
inline constexpr std::size_t portal_visits = std::size_t(1) << 20;     // portal_render: sector visits (PortalRenderOptions::max_visits)
inline constexpr std::size_t depth_sort_polygons = 256;                  // depth_sort (Newell: quadratic)
inline constexpr std::size_t bsp_candidates = 16;                        // bsp "candidates"
inline constexpr std::size_t bsp_fragments = 4096;                     // bsp "max_fragments" (and its default's ceiling)
inline constexpr std::size_t raster_polygons = 4096;                    // raster: triangles of its scene
inline constexpr long long raster_side = 1024;                          // raster: pixels per side of its picture
inline constexpr std::size_t raster_work = std::size_t(1) << 24;        // raster: sample tests (triangles times the pixels they span)
inline constexpr std::size_t fan_ring_vertices = 64;                    // conflation_*: ring vertices (triangles of the fan)
inline constexpr std::uintmax_t mesh_file_bytes = std::uintmax_t(64) << 20;  // a {"mesh": PATH} file

// Throws Error(limit_exceeded) when n > limit: "WHAT: N UNIT, at most LIMIT".
inline void check(std::size_t n, std::size_t limit, std::string_view what, std::string_view unit) {
  if (n > limit)
    throw Error(ErrorCode::limit_exceeded, std::string(what) + ": " + std::to_string(n) + " " + std::string(unit) + ", at most " +
                                               std::to_string(limit) + " (docs/eval.md, Limits)");
}

}  // namespace sightline::limits
