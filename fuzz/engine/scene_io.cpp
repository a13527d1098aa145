#include <sightline/fuzz/engine/scene_io.hpp>

#include <string>

namespace sightline::io {

std::size_t SceneInput::vertex_count() const {
  std::size_t n = 0;
  for (const auto& p : polygons) n += p.size();
  return n;
}

SceneInput scene_from_soup(const PolygonSoup& soup) {
  SceneInput s;
  s.polygons.reserve(soup.faces.size());
  for (const auto& f : soup.faces) {
    std::vector<std::vector<mpq_class>> poly;
    poly.reserve(f.size());
    for (std::size_t i : f) {
      const auto& p = soup.points[i];
      poly.push_back({mpq_class(p[0]), mpq_class(p[1]), mpq_class(p[2])});
    }
    s.polygons.push_back(std::move(poly));
  }
  return s;
}

namespace {

std::vector<std::vector<mpq_class>> parse_polygon(const json& v, std::size_t fixed, const std::string& what) {
  if (!v.is_array()) throw Error(ErrorCode::bad_argument, what + ": expected an array of points");
  if (fixed != 0 && v.size() != fixed)
    throw Error(ErrorCode::wrong_arity, what + ": a triangle has 3 vertices, got " + std::to_string(v.size()));
  if (v.size() < 3) throw Error(ErrorCode::wrong_arity, what + ": a polygon needs at least 3 vertices, got " + std::to_string(v.size()));
  return parse_points(v, v.size(), 3, what);
}

}  // namespace

SceneInput parse_scene(const json& v, std::string_view what, std::size_t max_polygons) {
  const std::string w(what);
  if (!v.is_object()) throw Error(ErrorCode::bad_argument, w + ": expected an object with \"triangles\", \"polygons\" or \"mesh\"");
  const int forms = int(v.contains("triangles")) + int(v.contains("polygons")) + int(v.contains("mesh"));
  if (forms != 1) throw Error(ErrorCode::bad_argument, w + ": give exactly one of \"triangles\", \"polygons\" or \"mesh\"");
  SceneInput s;
  if (v.contains("mesh")) {
    const json& m = v["mesh"];
    if (!m.is_string()) throw Error(ErrorCode::bad_argument, w + ".mesh: expected a file name");
    s = scene_from_soup(read_polygon_soup_file(m.get<std::string>()));
  } else {
    const bool triangles = v.contains("triangles");
    const json& list = triangles ? v["triangles"] : v["polygons"];
    const std::string key = w + (triangles ? ".triangles" : ".polygons");
    if (!list.is_array()) throw Error(ErrorCode::bad_argument, key + ": expected an array");
    if (list.size() > max_polygons)
      throw Error(ErrorCode::limit_exceeded, key + ": " + std::to_string(list.size()) + " polygons, at most " + std::to_string(max_polygons));
    for (std::size_t i = 0; i < list.size(); ++i)
      s.polygons.push_back(parse_polygon(list[i], triangles ? 3 : 0, key + "[" + std::to_string(i) + "]"));
  }
  if (s.polygons.size() > max_polygons)
    throw Error(ErrorCode::limit_exceeded, w + ": " + std::to_string(s.polygons.size()) + " polygons, at most " + std::to_string(max_polygons));
  return s;
}

}  // namespace sightline::io
