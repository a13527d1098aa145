#include <sightline/fuzz/engine/scene_io.hpp>

#include <filesystem>
#include <string>
#include <system_error>

#include <sightline/fuzz/engine/faces.hpp>
#include <sightline/geom/kernel/exact_kernel.hpp>

using nlohmann::json;

namespace sightline::io {

std::size_t SceneInput::vertex_count() const {
  std::size_t n = 0;
  for (const auto& p : polygons) n += p.size();
  return n;
}

FaceKind append_face(SceneInput& s, const PolygonSoup& soup, std::size_t face) {
  const auto& f = soup.faces[face];
  std::vector<std::array<double, 3>> pts;
  pts.reserve(f.size());
  for (std::size_t i : f) pts.push_back(soup.points[i]);
  auto polygon = [&](const std::vector<std::size_t>& idx) {
    std::vector<std::vector<mpq_class>> poly;
    poly.reserve(idx.size());
    for (std::size_t i : idx) poly.push_back({mpq_class(pts[i][0]), mpq_class(pts[i][1]), mpq_class(pts[i][2])});
    return poly;
  };
  // A planar concave face becomes its triangles (faces.hpp), in place; every other face
  // is kept as it is (a non-planar or degenerate one is then rejected by the op, naming it).
  const FaceSplit split = split_face(ExactKernel{}, pts);
  if (split.kind == FaceKind::concave) {
    for (const auto& piece : split.pieces) s.polygons.push_back(polygon(piece));
    return split.kind;
  }
  std::vector<std::size_t> all(pts.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  s.polygons.push_back(polygon(all));
  return split.kind;
}

SceneInput scene_from_soup(const PolygonSoup& soup) {
  SceneInput s;
  s.polygons.reserve(soup.faces.size());
  for (std::size_t f = 0; f < soup.faces.size(); ++f) append_face(s, soup, f);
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

namespace {

SceneInput parse_scene_object(Args& a, std::size_t max_polygons) {
  const std::string w = a.name("");
  const std::string base = w.substr(0, w.size() - 1);  // the reader's path, without the trailing "."
  const int forms = int(a.has("triangles")) + int(a.has("polygons")) + int(a.has("mesh"));
  if (forms != 1) throw Error(ErrorCode::bad_argument, base + ": give exactly one of \"triangles\", \"polygons\" or \"mesh\"");
  SceneInput s;
  if (a.has("mesh")) {
    const json& m = a.input("mesh");
    if (!m.is_string()) throw Error(ErrorCode::bad_argument, a.name("mesh") + ": expected a file name");
    const std::string path = m.get<std::string>();
    a.files().check(path, a.name("mesh"));
    std::error_code ec;
    const auto bytes = std::filesystem::file_size(path, ec);
    if (!ec && bytes > limits::mesh_file_bytes)
      throw Error(ErrorCode::limit_exceeded, a.name("mesh") + ": " + std::to_string(bytes) + " bytes, at most " +
                                                 std::to_string(limits::mesh_file_bytes) + " (docs/eval.md, Limits)");
    s = scene_from_soup(read_polygon_soup_file(path));
  } else {
    const bool triangles = a.has("triangles");
    const std::string key = a.name(triangles ? "triangles" : "polygons");
    const json& list = a.input(triangles ? "triangles" : "polygons");
    if (!list.is_array()) throw Error(ErrorCode::bad_argument, key + ": expected an array");
    limits::check(list.size(), max_polygons, key, "polygons");
    std::size_t vertices = 0;
    for (const auto& poly : list) vertices += poly.is_array() ? poly.size() : 0;
    limits::check(vertices, limits::scene_vertices, key, "vertices");
    for (std::size_t i = 0; i < list.size(); ++i)
      s.polygons.push_back(parse_polygon(list[i], triangles ? 3 : 0, key + "[" + std::to_string(i) + "]"));
  }
  limits::check(s.polygons.size(), max_polygons, base, "polygons");
  limits::check(s.vertex_count(), limits::scene_vertices, base, "vertices");
  return s;
}

}  // namespace

SceneInput parse_scene(const json& v, std::string_view what, std::size_t max_polygons, const FileAccess& files) {
  const std::string w(what);
  if (!v.is_object()) throw Error(ErrorCode::bad_argument, w + ": expected an object with \"triangles\", \"polygons\" or \"mesh\"");
  Args a(v, w, &files);
  SceneInput s = parse_scene_object(a, max_polygons);
  a.finish();
  return s;
}

SceneInput parse_scene(Args& request, std::string_view key, std::size_t max_polygons) {
  if (!request.input(key).is_object())
    throw Error(ErrorCode::bad_argument, request.name(key) + ": expected an object with \"triangles\", \"polygons\" or \"mesh\"");
  return parse_scene_object(request.object(key), max_polygons);
}

}  // namespace sightline::io
