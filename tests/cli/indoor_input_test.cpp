// cli/indoor_input: the JSON form of an indoor scene (the portal ops' keys), the default
// bounds (the walls' box, exactly), and typed errors.
#include "indoor_input.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <optional>

#include "run.hpp"

namespace {

using namespace sightline;

std::string file(const std::string& name, const std::string& text) {
  const auto path = test::temp_dir("indoor-input") / name;
  std::ofstream(path) << text;
  return path.string();
}

std::optional<ErrorCode> code_of(const std::string& path) {
  try {
    read_indoor_input(path);
  } catch (const Error& e) {
    return e.code();
  }
  return std::nullopt;
}

const std::string kWalls = R"("scene": {"polygons": [[[0,0,0],[1,0,0],[1,0,"1/3"]], [[0,2,0],[0,2,1],[0,"5/2",1]]]})";

TEST(IndoorInput, JsonKeysAndTheDefaultBounds) {
  const IndoorInput in = read_indoor_input(file("a.json", "{\"op\": \"pvs\", " + kWalls + R"(, "mirrors": [1, 0, 1], "details": {"polygons": [[[0,0,0],[1,1,0],[0,1,0]]]}})"));
  EXPECT_EQ(in.scene.walls.polygons.size(), 2u);
  EXPECT_EQ(in.scene.mirrors, (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(in.scene.details.polygons.size(), 1u);
  EXPECT_EQ(in.bounds[0], (std::vector<mpq_class>{0, 0, 0}));
  EXPECT_EQ(in.bounds[1], (std::vector<mpq_class>{1, mpq_class(5, 2), 1}));  // the walls' box, not the details'
  const IndoorInput given = read_indoor_input(file("b.json", "{" + kWalls + R"(, "bounds": [[-1,-1,-1],[3,3,3]]})"));
  EXPECT_EQ(given.bounds[1], (std::vector<mpq_class>{3, 3, 3}));
  const IndoorInput obj = read_indoor_input(std::string(SIGHTLINE_SOURCE_DIR) + "/examples/indoor/room_grid.obj");
  EXPECT_EQ(obj.bounds[1], (std::vector<mpq_class>{12, 12, 3}));
}

TEST(IndoorInput, TypedErrors) {
  EXPECT_EQ(code_of(file("c.json", "{" + kWalls + R"(, "mirrors": [2]})")), ErrorCode::bad_argument);
  EXPECT_EQ(code_of(file("d.json", "{" + kWalls + R"(, "mirrors": 1})")), ErrorCode::bad_argument);
  EXPECT_EQ(code_of(file("e.json", "{" + kWalls + R"(, "eye": [0,0,0]})")), ErrorCode::bad_argument);  // not a scene key
  EXPECT_EQ(code_of(file("f.json", "{\"scene\": ")), ErrorCode::io_error);
  EXPECT_EQ(code_of(file("g.txt", "{" + kWalls + "}")), ErrorCode::io_error);
  EXPECT_EQ(code_of(file("h.json", R"({"scene": {"polygons": []}})")), ErrorCode::bad_argument);  // no walls, no box
  EXPECT_EQ(code_of("/nonexistent/scene.json"), ErrorCode::io_error);
}

}  // namespace
