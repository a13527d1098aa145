// fuzz/engine/scene_io: scenes from JSON and mesh files, and the typed errors for bad ones.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <optional>

#include <sightline/fuzz/engine/scene_io.hpp>
#include <sightline/geom/split.hpp>
#include <sightline/geom/kernel/kernels.hpp>

namespace {

using namespace sightline;
using nlohmann::json;

// Files named by these tests are in the temporary directory: no restriction here (eval's
// restriction is tested in eval_test.cpp).
const io::FileAccess kAnyFile{{}, true};

std::optional<ErrorCode> code_of(const json& scene) {
  try {
    io::parse_scene(scene, "scene", limits::scene_polygons, kAnyFile);
  } catch (const Error& e) {
    return e.code();
  }
  return std::nullopt;  // accepted
}

std::string temp_file(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("sightline_scene_io_" + name);
  std::ofstream(path) << text;
  return path.string();
}

TEST(SceneIo, TrianglesAndPolygonsAreExact) {
  const auto s = io::parse_scene(json::parse(R"({"triangles": [[[0,0,0],[1,0,0],["1/3","0x1p-3",0]]]})"));
  ASSERT_EQ(s.polygons.size(), 1u);
  EXPECT_EQ(s.polygons[0][2][0], mpq_class(1, 3));
  EXPECT_EQ(s.polygons[0][2][1], mpq_class(1, 8));
  const auto p = io::parse_scene(json::parse(R"({"polygons": [[[0,0,0],[1,0,0],[1,1,0],[0,1,0]]]})"));
  EXPECT_EQ(p.vertex_count(), 4u);
  ExactKernel k;
  io::Converter<ExactKernel> conv{k};
  const auto scene = io::to_kernel(conv, s);
  EXPECT_FALSE(conv.inexact);
  EXPECT_EQ(fan_triangles(io::to_kernel(conv, p)).size(), 2u);
  EXPECT_EQ(scene.polygons[0][2].x, mpq_class(1, 3));
}

// More polygons than a request may ask for is the limit's own code, not out_of_range (which
// names a coordinate the kernel cannot hold).
TEST(SceneIo, PolygonCountLimitIsLimitExceeded) {
  const json two = json::parse(R"({"triangles": [[[0,0,0],[1,0,0],[0,1,0]], [[0,0,1],[1,0,1],[0,1,1]]]})");
  EXPECT_EQ(io::parse_scene(two, "scene", 2).polygons.size(), 2u);
  try {
    io::parse_scene(two, "scene", 1);
    FAIL() << "the polygon limit was not enforced";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::limit_exceeded) << e.what();
  }
  const std::string mesh = temp_file("two.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 1 3\n");
  try {
    io::parse_scene(json{{"mesh", mesh}}, "scene", 1, kAnyFile);
    FAIL() << "the polygon limit was not enforced on a mesh";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::limit_exceeded) << e.what();
  }
}

TEST(SceneIo, BadScenesAreTypedErrors) {
  EXPECT_EQ(code_of(json::parse(R"({"triangles": [[[0,0,0],[1,0,0]]]})")), ErrorCode::wrong_arity);
  EXPECT_EQ(code_of(json::parse(R"({"polygons": [[[0,0,0],[1,0,0]]]})")), ErrorCode::wrong_arity);
  EXPECT_EQ(code_of(json::parse(R"({"triangles": [[[0,0],[1,0,0],[0,1,0]]]})")), ErrorCode::wrong_arity);
  EXPECT_EQ(code_of(json::parse(R"({"triangles": [[[0,0,"nan"],[1,0,0],[0,1,0]]]})")), ErrorCode::non_finite);
  EXPECT_EQ(code_of(json::parse(R"({"triangles": 3})")), ErrorCode::bad_argument);
  EXPECT_EQ(code_of(json::parse(R"({"triangles": [], "polygons": []})")), ErrorCode::bad_argument);
  EXPECT_EQ(code_of(json::parse(R"([1,2])")), ErrorCode::bad_argument);
  EXPECT_EQ(code_of(json::parse(R"({"triangles": [], "triangels": []})")), ErrorCode::bad_argument);  // an unknown key
  EXPECT_EQ(code_of(json::parse(R"({"mesh": "/nonexistent/x.off"})")), ErrorCode::io_error);
  EXPECT_EQ(code_of(json{{"mesh", temp_file("bad.xyz", "1 2 3")}}), ErrorCode::io_error);
  EXPECT_EQ(code_of(json{{"mesh", temp_file("garbage.off", "OFF\nthis is not a mesh\n")}}), ErrorCode::io_error);
  // A face with fewer than three vertices is the wrong number of points, as in JSON
  // scenes, in every format (OFF and OBJ are checked before CGAL reads them, PLY after).
  EXPECT_EQ(code_of(json{{"mesh", temp_file("two_vertex_face.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n2 0 1\n")}}), ErrorCode::wrong_arity);
  EXPECT_EQ(code_of(json{{"mesh", temp_file("two_vertex_face.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2\n")}}), ErrorCode::wrong_arity);
  EXPECT_EQ(code_of(json{{"mesh", temp_file("two_vertex_face.ply",
                                             "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                                             "element face 2\nproperty list uchar int vertex_indices\nend_header\n"
                                             "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n2 0 1\n")}}),
            ErrorCode::wrong_arity);
  EXPECT_EQ(code_of(json{{"mesh", temp_file("empty.off", "OFF\n0 0 0\n")}}), ErrorCode::degenerate);
  EXPECT_EQ(code_of(json{{"mesh", temp_file("range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n")}}), ErrorCode::io_error);
  EXPECT_EQ(code_of(json{{"mesh", std::filesystem::temp_directory_path().string()}}), ErrorCode::io_error);
}

std::string message_of(const json& scene) {
  try {
    io::parse_scene(scene, "scene", limits::scene_polygons, kAnyFile);
  } catch (const Error& e) {
    return e.what();
  }
  return "accepted";
}

// The text formats are checked before CGAL reads them, to say what is wrong and where.
TEST(SceneIo, MeshErrorsNameTheLine) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {temp_file("range.obj", "v 0 0 0\nv 2 1 0\nv 4 0 0\nv 2 4 0\n# faces\n\nf 1 2 9\n"), "line 7: face index 9 out of range (4 vertices)"},
      {temp_file("short.obj", "v 0 0 0\nv 2 1 0\nv 4 0\nf 1 2 3\n"), "line 3: expected 3 coordinates"},
      {temp_file("zero.obj", "v 0 0 0\nv 2 1 0\nv 4 0 0\nf 0 1 2\n"), "line 4: face index 0"},
      {temp_file("range2.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n"), "line 6: face index 7 out of range (3 vertices"},
      {temp_file("few.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n"), "line 6: face 0 has 2 vertices"},
      {temp_file("cut.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n"), "the file ends after 2 of its 3 vertices"},
      {temp_file("split.off", "OFF\n3 1 0\n0 0\n0\n1 0 0\n0 1 0\n3 0 1 2\n"), "line 3: vertex 0: expected 3 coordinates, got 2"},
      {temp_file("face.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n2\n"), "line 6: face 0: expected 3 vertex indices, got 2"},
      {std::filesystem::temp_directory_path().string(), "is a directory"},
      // Valid variants still read: colours after a face, comments, texture indices.
      {temp_file("colours.off", "OFF # comment\n3 1 0\n0 0 0\n1 0 0 # x\n0 1 0\n3 0 1 2 255 0 0\n"), "accepted"},
      {temp_file("slashes.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/1\n"), "accepted"}};
  for (const auto& [mesh, message] : cases) EXPECT_NE(message_of(json{{"mesh", mesh}}).find(message), std::string::npos) << mesh;
}

// A planar concave face (issue 14's chevron) becomes the two triangles of its constrained
// triangulation, which every op accepts; a convex face stays one polygon.
TEST(SceneIo, ConcaveMeshFacesAreTriangulated) {
  const auto s = io::parse_scene(json{{"mesh", temp_file("chevron.obj", "v 0 0 0\nv 2 1 0\nv 4 0 0\nv 2 4 0\nf 1 2 3 4\n")}}, "scene",
                                limits::scene_polygons, kAnyFile);
  ASSERT_EQ(s.polygons.size(), 2u);
  mpq_class area = 0;
  for (const auto& t : s.polygons) {
    ASSERT_EQ(t.size(), 3u);
    // Twice the signed area in the xy plane: positive (the face is counter-clockwise).
    const mpq_class a = (t[1][0] - t[0][0]) * (t[2][1] - t[0][1]) - (t[2][0] - t[0][0]) * (t[1][1] - t[0][1]);
    EXPECT_GT(a, 0);
    area += a;
  }
  EXPECT_EQ(area, 12);  // twice the chevron's area, 6: no notch
  ExactKernel k;
  io::Converter<ExactKernel> conv{k};
  EXPECT_NO_THROW(source_planes(k, io::to_kernel(conv, s)));
  // Clockwise, in a tilted plane: still two triangles, of the face's orientation.
  const auto cw = io::parse_scene(json{{"mesh", temp_file("chevron_cw.obj", "v 0 0 0\nv 2 4 4\nv 4 0 0\nv 2 1 1\nf 1 2 3 4\n")}}, "scene",
                                  limits::scene_polygons, kAnyFile);
  ASSERT_EQ(cw.polygons.size(), 2u);
  EXPECT_NO_THROW(source_planes(k, io::to_kernel(conv, cw)));
  EXPECT_EQ(io::parse_scene(json{{"mesh", temp_file("square.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n")}}, "scene",
                            limits::scene_polygons, kAnyFile)
                .polygons.size(),
            1u);
}

TEST(SceneIo, ReadsOffAndObj) {
  const auto off = io::parse_scene(json{{"mesh", temp_file("quad.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n")}}, "scene",
                                   limits::scene_polygons, kAnyFile);
  ASSERT_EQ(off.polygons.size(), 1u);
  EXPECT_EQ(off.polygons[0].size(), 4u);
  const auto obj = io::parse_scene(json{{"mesh", temp_file("tri.obj", "v 0 0 0\nv 2 0 0\nv 0 0.5 0\nf 1 2 3\n")}}, "scene",
                                   limits::scene_polygons, kAnyFile);
  ASSERT_EQ(obj.polygons.size(), 1u);
  EXPECT_EQ(obj.polygons[0][1][0], mpq_class(2));
  EXPECT_EQ(obj.polygons[0][2][1], mpq_class(1, 2));
}

}  // namespace
