// Indoor scenes from OBJ files (docs/portals.md, "Indoor scene files"): the faces of every
// group or object whose name starts with "wall" are walls, "mirror" walls marked as
// mirrors, "detail" detail objects (ASCII letters compared without case). The file is read
// by two libraries, each for what it does right: CGAL's polygon-soup reader
// (read_polygon_soup_file, after the OBJ text check that names a bad line) gives the
// vertices, rounded to the nearest double, and the faces; tinyobjloader gives the name of
// the group each face is in. tinyobjloader's own decimal conversion is not the nearest
// double for about a fifth of short decimals, so its coordinates are not used.
//
// The scene maps onto the keys the portal ops read (indoor_request): walls as "scene",
// mirrors as "mirrors" (indices into the walls) and detail objects as "details".
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <sightline/fuzz/engine/scene_io.hpp>

namespace sightline::io {

enum class IndoorRole { wall, mirror, detail };

struct IndoorScene {
  SceneInput walls;                      // walls and mirrors, in file order
  std::vector<std::size_t> mirrors;      // the mirrors' indices in walls, ascending
  SceneInput details;                    // the detail objects' faces, in file order
  std::vector<std::string> wall_groups;  // the group or object name of each wall
};

// The role of a group or object named `name`; Error(bad_argument) naming it when it starts
// with none of wall, mirror or detail (faces before any g or o line have the name "").
IndoorRole indoor_role(const std::string& name);

// Reads an indoor scene. A planar concave face becomes the triangles of its constrained
// Delaunay triangulation in place, as in mesh scenes (fuzz/engine/faces.hpp), so wall
// indices count those triangles. Throws
//   Error(io_error) for a file that cannot be read, is not .obj, or is malformed (naming
//     the file, and the line where the OBJ check or tinyobjloader reports one);
//   Error(non_finite) for a coordinate that is NaN, infinite or overflows;
//   Error(bad_argument) for a group name with no role, or a face that is not planar or
//     crosses itself (naming the group and the face);
//   Error(degenerate) for a face without area, or a scene without walls;
//   Error(wrong_arity) for a face of fewer than three vertices.
IndoorScene read_indoor_scene(const std::string& path);

// {"scene": {"polygons": walls}, "mirrors": [...], "details": {"polygons": ...}}, the last
// two only when the scene has mirrors or details (ops without those keys refuse them).
// Coordinates are written exactly (integers as numbers, other values as rationals).
nlohmann::json indoor_request(const IndoorScene& scene);

}  // namespace sightline::io
