#include "indoor_input.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <sightline/fuzz/engine/limits.hpp>
#include <sightline/fuzz/engine/request.hpp>
#include <sightline/predicates/error.hpp>

using nlohmann::json;

namespace sightline {

namespace {

IndoorInput read_json_input(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(ErrorCode::io_error, "scene \"" + path + "\": cannot be opened for reading");
  std::stringstream text;
  text << in.rdbuf();
  json j;
  try {
    j = json::parse(text.str());
  } catch (const json::parse_error& e) {
    throw Error(ErrorCode::io_error, "scene \"" + path + "\": not JSON (" + e.what() + ")");
  }
  const io::FileAccess files{{}, true};  // a file named on the command line may name a mesh anywhere
  io::Args a(j, "", &files);
  if (a.has("op")) a.consume("op");
  IndoorInput out;
  out.scene.walls = io::parse_scene(a, "scene", limits::scene_polygons);
  out.scene.wall_groups.assign(out.scene.walls.polygons.size(), "");
  if (const json* m = a.optional_input("mirrors")) {
    if (!m->is_array()) throw Error(ErrorCode::bad_argument, "mirrors: expected an array of wall indices");
    for (const json& i : *m) {
      if (!i.is_number_unsigned() || i.get<std::size_t>() >= out.scene.walls.polygons.size())
        throw Error(ErrorCode::bad_argument, "mirrors: " + i.dump() + " is not the index of a wall (" +
                                                 std::to_string(out.scene.walls.polygons.size()) + " walls)");
      out.scene.mirrors.push_back(i.get<std::size_t>());
    }
    std::sort(out.scene.mirrors.begin(), out.scene.mirrors.end());
    out.scene.mirrors.erase(std::unique(out.scene.mirrors.begin(), out.scene.mirrors.end()), out.scene.mirrors.end());
  }
  if (a.has("details")) out.scene.details = io::parse_scene(a, "details", limits::scene_polygons);
  if (const json* b = a.optional_input("bounds")) {
    const auto pts = io::parse_points(*b, 2, 3, "bounds");
    out.bounds = {pts[0], pts[1]};
  }
  a.finish();
  return out;
}

}  // namespace

IndoorInput read_indoor_input(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  IndoorInput in;
  if (ext == ".obj") in.scene = io::read_indoor_scene(path);
  else if (ext == ".json") in = read_json_input(path);
  else throw Error(ErrorCode::io_error, "scene \"" + path + "\": an indoor scene is an OBJ file (.obj) or the portal ops' keys in JSON (.json)");
  if (in.bounds[0].empty()) {
    if (in.scene.walls.polygons.empty()) throw Error(ErrorCode::bad_argument, "scene \"" + path + "\": no walls, so no box; give \"bounds\"");
    in.bounds = {in.scene.walls.polygons[0][0], in.scene.walls.polygons[0][0]};
    for (const auto& poly : in.scene.walls.polygons)
      for (const auto& p : poly)
        for (int a = 0; a < 3; ++a) in.bounds[0][a] = std::min(in.bounds[0][a], p[a]), in.bounds[1][a] = std::max(in.bounds[1][a], p[a]);
  }
  return in;
}

}  // namespace sightline
