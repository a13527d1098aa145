// fuzz/engine/scene_io: scenes from JSON and mesh files, and the typed errors for bad ones.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <optional>

#include <sightline/fuzz/engine/scene_io.hpp>
#include <sightline/geom/kernel/kernels.hpp>

namespace {

using namespace sightline;
using nlohmann::json;

std::optional<ErrorCode> code_of(const json& scene) {
  try {
    io::parse_scene(scene);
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
    io::parse_scene(json{{"mesh", mesh}}, "scene", 1);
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
  EXPECT_EQ(code_of(json::parse(R"({"mesh": "/nonexistent/x.off"})")), ErrorCode::io_error);
  EXPECT_EQ(code_of(json{{"mesh", temp_file("bad.xyz", "1 2 3")}}), ErrorCode::io_error);
  EXPECT_EQ(code_of(json{{"mesh", temp_file("garbage.off", "OFF\nthis is not a mesh\n")}}), ErrorCode::io_error);
  EXPECT_EQ(code_of(json{{"mesh", temp_file("empty.off", "OFF\n0 0 0\n")}}), ErrorCode::degenerate);
  EXPECT_EQ(code_of(json{{"mesh", temp_file("range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n")}}), ErrorCode::io_error);  // CGAL rejects the index
}

TEST(SceneIo, ReadsOffAndObj) {
  const auto off = io::parse_scene(json{{"mesh", temp_file("quad.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n")}});
  ASSERT_EQ(off.polygons.size(), 1u);
  EXPECT_EQ(off.polygons[0].size(), 4u);
  const auto obj = io::parse_scene(json{{"mesh", temp_file("tri.obj", "v 0 0 0\nv 2 0 0\nv 0 0.5 0\nf 1 2 3\n")}});
  ASSERT_EQ(obj.polygons.size(), 1u);
  EXPECT_EQ(obj.polygons[0][1][0], mpq_class(2));
  EXPECT_EQ(obj.polygons[0][2][1], mpq_class(1, 2));
}

}  // namespace
