// fuzz/engine/indoor_scene: OBJ groups naming walls, mirrors and detail objects; the
// coordinates as the nearest doubles; the example scene against the grid it describes;
// the request the portal ops read; typed errors for malformed files.
#include <sightline/fuzz/engine/indoor_scene.hpp>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>

#include <sightline/fuzz/engine/eval.hpp>
#include <sightline/fuzz/indoor_scenes.hpp>

namespace sightline {
namespace {

using nlohmann::json;

std::string temp_file(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("sightline_indoor_" + name);
  std::ofstream(path) << text;
  return path.string();
}

struct Failure {
  ErrorCode code;
  std::string message;
};

std::optional<Failure> failure_of(const std::string& path) {
  try {
    io::read_indoor_scene(path);
  } catch (const Error& e) {
    return Failure{e.code(), e.what()};
  }
  return std::nullopt;
}

const char* kSquare = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\n";

TEST(IndoorScene, GroupsAndObjectsGiveTheRoles) {
  const std::string path = temp_file("roles.obj", std::string(kSquare) +
                                                      "o wall_south\nf 1 2 6 5\nf 1 2 3 4\n"
                                                      "g Mirror.001\nf 2 3 4\n"
                                                      "g detail_table\nf 1 3 4\n"
                                                      "usemtl plaster\n"  // a material does not change the role
                                                      "o WALL east\nf 1 2 3\n");
  const io::IndoorScene s = io::read_indoor_scene(path);
  ASSERT_EQ(s.walls.polygons.size(), 4u);
  EXPECT_EQ(s.mirrors, std::vector<std::size_t>{2});
  ASSERT_EQ(s.details.polygons.size(), 1u);
  EXPECT_EQ(s.wall_groups, (std::vector<std::string>{"wall_south", "wall_south", "Mirror.001", "WALL east"}));
  // Faces keep their vertices in file order: wall 0 is 1 2 6 5.
  EXPECT_EQ(s.walls.polygons[0][2], (std::vector<mpq_class>{1, 0, 1}));
  EXPECT_EQ(s.details.polygons[0][1], (std::vector<mpq_class>{1, 1, 0}));
}

// tinyobjloader's own conversion gives 75.246000000000009 for "75.246"; the scene holds
// strtod's (the nearest double), as mesh scenes do.
TEST(IndoorScene, CoordinatesAreTheNearestDoubles) {
  const char* xs[] = {"75.246", "58.31", "19.61", "74.1650", "0.1"};
  std::string text;
  for (const char* x : xs) text += std::string("v ") + x + " 0 0\n";
  text += "v 0 1 0\nv 0 0 1\ng wall\n";
  for (int i = 1; i <= 5; ++i) text += "f " + std::to_string(i) + " 6 7\n";
  const io::IndoorScene s = io::read_indoor_scene(temp_file("decimals.obj", text));
  ASSERT_EQ(s.walls.polygons.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(s.walls.polygons[i][0][0], mpq_class(std::strtod(xs[i], nullptr))) << xs[i];
}

// A concave wall becomes triangles in place; every triangle of a concave mirror is a mirror.
TEST(IndoorScene, ConcaveFacesAreTriangulatedInPlace) {
  const std::string l_shape = "v 0 0 0\nv 2 0 0\nv 2 0 1\nv 1 0 1\nv 1 0 2\nv 0 0 2\nv 5 5 5\n";
  const io::IndoorScene s =
      io::read_indoor_scene(temp_file("concave.obj", l_shape + "o wall\nf 1 2 3 4 5 6\no mirror\nf 1 2 3 4 5 6\no wall2\nf 1 2 3\n"));
  ASSERT_EQ(s.walls.polygons.size(), 9u);  // 4 + 4 + 1
  EXPECT_EQ(s.mirrors, (std::vector<std::size_t>{4, 5, 6, 7}));
  for (std::size_t i = 0; i < 8; ++i) EXPECT_EQ(s.walls.polygons[i].size(), 3u);
  EXPECT_EQ(s.wall_groups[8], "wall2");
}

// The example file is the chapter's grid (fuzz/indoor_scenes.hpp's walls, in its order),
// and the sectors op finds its 9 rooms and 12 windows.
TEST(IndoorScene, ExampleIsTheChaptersGrid) {
  const io::IndoorScene s = io::read_indoor_scene(std::string(SIGHTLINE_SOURCE_DIR) + "/examples/indoor/room_grid.obj");
  gen::RoomGrid g;
  g.nx = g.ny = 3, g.w = g.d = 4, g.h = 3;
  g.openings.assign(gen::inner_walls(g).size(), {1.5, 2.5, 1, 2});
  const auto walls = gen::room_grid_walls(g);
  ASSERT_EQ(s.walls.polygons.size(), walls.size());
  for (std::size_t w = 0; w < walls.size(); ++w) {
    ASSERT_EQ(s.walls.polygons[w].size(), walls[w].size());
    for (std::size_t v = 0; v < walls[w].size(); ++v)
      for (int a = 0; a < 3; ++a) EXPECT_EQ(s.walls.polygons[w][v][a], mpq_class(walls[w][v][a])) << "wall " << w;
  }
  EXPECT_TRUE(s.mirrors.empty());
  EXPECT_TRUE(s.details.polygons.empty());
  json request = io::indoor_request(s);
  EXPECT_FALSE(request.contains("mirrors"));
  EXPECT_FALSE(request.contains("details"));
  request["op"] = "sectors";
  const json answer = eval_line(request.dump());
  ASSERT_TRUE(answer.value("ok", false)) << answer.dump();
  EXPECT_EQ(answer["sectors"], 9);
  EXPECT_EQ(answer["portals"], 12);
}

// The request holds the walls exactly, the mirrors' indices and the details as a scene.
TEST(IndoorScene, RequestCarriesMirrorsAndDetails) {
  const io::IndoorScene s =
      io::read_indoor_scene(temp_file("request.obj", "v 0 0 0\nv 0.1 0 0\nv 0 0.5 0\no wall\nf 1 2 3\no mirror\nf 1 3 2\no detail\nf 1 2 3\n"));
  const json r = io::indoor_request(s);
  EXPECT_EQ(r["mirrors"], json::array({1}));
  ASSERT_EQ(r["details"]["polygons"].size(), 1u);
  const io::SceneInput walls = io::parse_scene(r["scene"]);
  ASSERT_EQ(walls.polygons.size(), 2u);
  EXPECT_EQ(walls.polygons[0][1][0], mpq_class(0.1));  // the double 0.1, exactly
  EXPECT_EQ(io::parse_scene(r["details"]).polygons[0][2][1], mpq_class(1, 2));
}

TEST(IndoorScene, TypedErrorsNameTheFileTheLineAndTheGroup) {
  const std::string v = kSquare;
  struct Case {
    std::string path;
    ErrorCode code;
    std::string says;
  };
  const Case cases[] = {
      {temp_file("portal.obj", v + "g wall\nf 1 2 3\ng portal_7\nf 1 3 4\n"), ErrorCode::bad_argument, "group \"portal_7\""},
      {temp_file("ungrouped.obj", v + "f 1 2 3\ng wall\nf 1 3 4\n"), ErrorCode::bad_argument, "before the first g or o line"},
      {temp_file("no_walls.obj", v + "g detail\nf 1 2 3\n"), ErrorCode::degenerate, "no walls"},
      {temp_file("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\ng wall\nf 1 2 3\n"), ErrorCode::non_finite, "line 2"},
      {temp_file("huge.obj", "v 0 0 0\nv 1e999 0 0\nv 0 1 0\ng wall\nf 1 2 3\n"), ErrorCode::non_finite, "line 2"},
      {temp_file("word.obj", "v 0 0 0\nv 1 abc 0\nv 0 1 0\ng wall\nf 1 2 3\n"), ErrorCode::io_error, "line 2"},
      {temp_file("range.obj", v + "g wall\nf 1 2 9\n"), ErrorCode::io_error, "line 8: face index 9 out of range"},
      {temp_file("zero.obj", v + "g wall\nf 0 1 2\n"), ErrorCode::io_error, "line 8"},
      {temp_file("two.obj", v + "g wall\nf 1 2\n"), ErrorCode::wrong_arity, "line 8"},
      {temp_file("bent.obj", v + "g wall_bent\nf 1 2 3 5\n"), ErrorCode::bad_argument, "group \"wall_bent\", its face 0 (face 0 of the file) is not planar"},
      {temp_file("bowtie.obj", v + "g wall\nf 1 2 3\ng wall_x\nf 1 3 2 4\n"), ErrorCode::bad_argument, "\"wall_x\", its face 0 (face 1 of the file) crosses itself"},
      {temp_file("line.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\ng wall\nf 1 2 3\n"), ErrorCode::degenerate, "no area"},
      {temp_file("scene.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"), ErrorCode::io_error, "is an OBJ file"},
      {temp_file("empty.obj", "# nothing\n"), ErrorCode::degenerate, "no faces"},
      {temp_file("points.obj", v + "g wall\np 1 2\n"), ErrorCode::degenerate, "no faces"},
      // CGAL's OBJ reader refuses line elements.
      {temp_file("lines.obj", v + "g wall\nf 1 2 3\nl 1 2\n"), ErrorCode::io_error, "could not parse"},
      {"/nonexistent/rooms.obj", ErrorCode::io_error, "\"/nonexistent/rooms.obj\": no such file"},
      {std::filesystem::temp_directory_path().string() + "/", ErrorCode::io_error, "is an OBJ file"},
  };
  for (const Case& c : cases) {
    const auto f = failure_of(c.path);
    ASSERT_TRUE(f) << c.path << " was accepted";
    EXPECT_EQ(f->code, c.code) << c.path << ": " << f->message;
    EXPECT_NE(f->message.find(c.says), std::string::npos) << c.path << ": " << f->message;
  }
}

}  // namespace
}  // namespace sightline
