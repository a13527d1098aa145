// Indoor scenes from OBJ files: CGAL for the numbers and faces, tinyobjloader for the
// groups. The only translation unit that includes tinyobjloader.
#include <sightline/fuzz/engine/indoor_scene.hpp>

#include <tiny_obj_loader.h>

#include <algorithm>
#include <cctype>
#include <filesystem>

#include <sightline/fuzz/engine/json_io.hpp>
#include <sightline/predicates/error.hpp>

using nlohmann::json;

namespace sightline::io {

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// tinyobjloader's messages end with newlines; one line of text is enough.
std::string one_line(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

json polygons_json(const SceneInput& s) {
  json out = json::array();
  for (const auto& poly : s.polygons) {
    json p = json::array();
    for (const auto& v : poly) p.push_back({coordinate(v[0]), coordinate(v[1]), coordinate(v[2])});
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace

IndoorRole indoor_role(const std::string& name) {
  const std::string l = lower(name);
  if (l.rfind("wall", 0) == 0) return IndoorRole::wall;
  if (l.rfind("mirror", 0) == 0) return IndoorRole::mirror;
  if (l.rfind("detail", 0) == 0) return IndoorRole::detail;
  if (name.empty())
    throw Error(ErrorCode::bad_argument,
                "faces before the first g or o line are in no group; put them in a group or object named wall..., mirror... or detail...");
  throw Error(ErrorCode::bad_argument,
              "group \"" + name + "\": an indoor scene's group or object names start with wall, mirror or detail (docs/portals.md)");
}

IndoorScene read_indoor_scene(const std::string& path) {
  const std::string what = "indoor scene \"" + path + "\"";
  if (lower(std::filesystem::path(path).extension().string()) != ".obj")
    throw Error(ErrorCode::io_error, what + ": an indoor scene is an OBJ file (.obj)");
  tinyobj::ObjReaderConfig config;
  config.triangulate = false;  // a wall is the polygon the file gives
  config.vertex_color = false;
  tinyobj::ObjReader reader;
  // The text check names a bad line; tinyobjloader, before CGAL, says when a file has no
  // faces (CGAL only says that it cannot parse it).
  if (!std::filesystem::is_regular_file(path)) read_polygon_soup_file(path);  // throws, saying what the path is
  check_obj_text(path);
  if (!reader.ParseFromFile(path, config)) throw Error(ErrorCode::io_error, what + ": tinyobjloader: " + one_line(reader.Error()));
  bool faces = false;
  for (const tinyobj::shape_t& shape : reader.GetShapes()) faces = faces || !shape.mesh.num_face_vertices.empty();
  if (!faces) throw Error(ErrorCode::degenerate, what + ": no faces, so no walls");
  const PolygonSoup soup = read_polygon_soup_file(path);
  if (reader.GetAttrib().vertices.size() != 3 * soup.points.size())
    throw Error(ErrorCode::io_error, what + ": tinyobjloader read " + std::to_string(reader.GetAttrib().vertices.size() / 3) +
                                         " vertices and CGAL " + std::to_string(soup.points.size()));

  IndoorScene scene;
  std::size_t file_face = 0;
  for (const tinyobj::shape_t& shape : reader.GetShapes()) {
    const auto& mesh = shape.mesh;
    if (mesh.num_face_vertices.empty()) continue;  // lines or points only: not part of the scene
    const IndoorRole role = [&] {
      try {
        return indoor_role(shape.name);
      } catch (const Error& e) {
        throw Error(e.code(), what + ": " + e.what());
      }
    }();
    std::size_t offset = 0;
    for (std::size_t f = 0; f < mesh.num_face_vertices.size(); ++f, ++file_face) {
      const std::size_t n = mesh.num_face_vertices[f];
      // Both readers must see the same face: the faces are CGAL's, the group tinyobjloader's.
      bool same = file_face < soup.faces.size() && soup.faces[file_face].size() == n;
      for (std::size_t i = 0; same && i < n; ++i)
        same = mesh.indices[offset + i].vertex_index >= 0 && std::size_t(mesh.indices[offset + i].vertex_index) == soup.faces[file_face][i];
      offset += n;
      if (!same) throw Error(ErrorCode::io_error, what + ": tinyobjloader and CGAL read face " + std::to_string(file_face) + " differently");
      const std::string face = "group \"" + shape.name + "\", its face " + std::to_string(f) + " (face " + std::to_string(file_face) + " of the file)";
      SceneInput& into = role == IndoorRole::detail ? scene.details : scene.walls;
      const std::size_t before = into.polygons.size();
      switch (append_face(into, soup, file_face)) {
        case FaceKind::non_planar: throw Error(ErrorCode::bad_argument, what + ": " + face + " is not planar");
        case FaceKind::self_intersecting: throw Error(ErrorCode::bad_argument, what + ": " + face + " crosses itself");
        case FaceKind::degenerate: throw Error(ErrorCode::degenerate, what + ": " + face + " has no area (its vertices are collinear)");
        default: break;
      }
      if (role == IndoorRole::detail) continue;
      for (std::size_t w = before; w < into.polygons.size(); ++w) {
        scene.wall_groups.push_back(shape.name);
        if (role == IndoorRole::mirror) scene.mirrors.push_back(w);
      }
    }
  }
  if (file_face != soup.faces.size())
    throw Error(ErrorCode::io_error, what + ": tinyobjloader read " + std::to_string(file_face) + " faces and CGAL " + std::to_string(soup.faces.size()));
  if (scene.walls.polygons.empty())
    throw Error(ErrorCode::degenerate, what + ": no walls (no face in a group or object whose name starts with wall or mirror)");
  return scene;
}

json indoor_request(const IndoorScene& scene) {
  json r = {{"scene", {{"polygons", polygons_json(scene.walls)}}}};
  if (!scene.mirrors.empty()) r["mirrors"] = scene.mirrors;
  if (!scene.details.polygons.empty()) r["details"] = {{"polygons", polygons_json(scene.details)}};
  return r;
}

}  // namespace sightline::io
