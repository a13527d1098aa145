// Scenes in the eval protocol and from mesh files (docs/design.md, "Scenes and files"):
//   {"triangles": [[p, q, r], ...]}, {"polygons": [[p, ...], ...]} or {"mesh": "file"}.
// Coordinates are held exactly (as the protocol reads them) until a kernel converts them.
// Mesh files (OFF, OBJ, STL, PLY) are read with CGAL's IO::read_polygon_soup, never by a
// hand-written parser.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <gmpxx.h>
#include <nlohmann/json.hpp>

#include <sightline/fuzz/engine/json_io.hpp>
#include <sightline/geom/scene.hpp>

namespace sightline::io {

// A polygon soup read from a file: points and faces (indices into points).
struct PolygonSoup {
  std::vector<std::array<double, 3>> points;
  std::vector<std::vector<std::size_t>> faces;
};

// Reads OFF, OBJ, STL or PLY (by extension). Throws Error(io_error) when the file cannot
// be read or parsed, Error(degenerate) when it holds no face, Error(non_finite) for NaN or
// infinite coordinates, Error(bad_argument) for a face with fewer than three vertices or
// an index out of range.
PolygonSoup read_polygon_soup_file(const std::string& path);

// Exact input polygons (each at least three vertices, each vertex three coordinates).
struct SceneInput {
  std::vector<std::vector<std::vector<mpq_class>>> polygons;
  std::size_t vertex_count() const;
};

SceneInput scene_from_soup(const PolygonSoup& soup);
// Parses a scene object; throws Error(bad_argument | wrong_arity | non_finite | io_error |
// degenerate) naming the offending polygon. `max_polygons` bounds what a request may ask
// (more is Error(limit_exceeded)).
SceneInput parse_scene(const json& v, std::string_view what = "scene", std::size_t max_polygons = 1u << 22);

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
