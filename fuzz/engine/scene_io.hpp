// Scenes in the eval protocol and from mesh files (docs/design.md, "Scenes and files"):
//   {"triangles": [[p, q, r], ...]}, {"polygons": [[p, ...], ...]} or {"mesh": "file"}.
// Coordinates are held exactly (as the protocol reads them) until a kernel converts them.
// Mesh files (OFF, OBJ, STL, PLY) are read with CGAL's IO::read_polygon_soup, never by a
// hand-written parser (OFF and OBJ text is checked first, only to name a problem's line).
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <gmpxx.h>
#include <nlohmann/json.hpp>

#include <sightline/fuzz/engine/faces.hpp>
#include <sightline/fuzz/engine/json_io.hpp>
#include <sightline/fuzz/engine/limits.hpp>
#include <sightline/fuzz/engine/request.hpp>
#include <sightline/geom/scene.hpp>

namespace sightline::io {

// A polygon soup read from a file: points and faces (indices into points).
struct PolygonSoup {
  std::vector<std::array<double, 3>> points;
  std::vector<std::vector<std::size_t>> faces;
};

// Reads OFF, OBJ, STL or PLY (by extension). Throws Error(io_error) when the file cannot
// be read or parsed (for malformed OFF and OBJ text: what and on which line; a directory
// is said to be one), Error(degenerate) when it holds no face, Error(non_finite) for NaN or
// infinite coordinates, Error(bad_argument) for a face with fewer than three vertices or
// an index out of range.
PolygonSoup read_polygon_soup_file(const std::string& path);
// The check read_polygon_soup_file makes of OBJ text before CGAL reads it: Error(io_error)
// naming the line of a malformed vertex or face (a face index out of range, say),
// Error(non_finite) for a coordinate that is not finite, Error(wrong_arity) for a face of
// fewer than three vertices. A file that cannot be opened passes (the readers say so).
void check_obj_text(const std::string& path);

// Exact input polygons (each at least three vertices, each vertex three coordinates).
struct SceneInput {
  std::vector<std::vector<std::vector<mpq_class>>> polygons;
  std::size_t vertex_count() const;
};

// The soup's faces as polygons, in file order, except that a planar concave face is
// replaced, in place, by the triangles of its constrained Delaunay triangulation
// (fuzz/engine/faces.hpp, decided exactly): polygon indices then count those triangles.
SceneInput scene_from_soup(const PolygonSoup& soup);
// Appends face `face` of the soup to `s` as scene_from_soup does (a planar concave face as
// its triangles, any other face as it is) and returns what kind of face it is.
FaceKind append_face(SceneInput& s, const PolygonSoup& soup, std::size_t face);
// Parses a scene object; throws Error(bad_argument | wrong_arity | non_finite | io_error |
// degenerate) naming the offending polygon, Error(limit_exceeded) beyond `max_polygons`
// polygons, limits::scene_vertices vertices or (a mesh file) limits::mesh_file_bytes. A
// {"mesh": PATH} is opened only when `files` allows it (FileAccess::check); an unknown key
// in the scene object is Error(bad_argument).
SceneInput parse_scene(const nlohmann::json& v, std::string_view what = "scene", std::size_t max_polygons = limits::scene_polygons,
                       const FileAccess& files = {});
// The scene that is the member `key` of a request (its file access is the request's).
SceneInput parse_scene(Args& request, std::string_view key, std::size_t max_polygons);

// The scene in kernel k's numbers (the converter records inexact conversions).
template <class K>
Scene<typename K::FT> to_kernel(Converter<K>& convert, const SceneInput& in) {
  Scene<typename K::FT> s;
  s.polygons.reserve(in.polygons.size());
  for (const auto& poly : in.polygons) {
    Polygon3<typename K::FT> p;
    p.reserve(poly.size());
    for (const auto& c : poly) p.push_back(convert.point3(c));
    s.polygons.push_back(std::move(p));
  }
  return s;
}

}  // namespace sightline::io
