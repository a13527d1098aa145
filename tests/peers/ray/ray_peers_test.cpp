// peers/ray: the Embree and CGAL segment-triangle peers answer the documented eval requests
// (docs/eval.md) in the op's answer shape, refuse what they cannot parse with a typed error,
// and Embree counts a ray through a box's corner more than twice (embree issue 188): the
// ray enters the convex box once, at the corner, and leaves once through a face.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <sightline/fuzz/engine/subject.hpp>

namespace sightline {
namespace {

using nlohmann::json;

std::vector<json> ask(const char* program, const std::vector<std::string>& lines) {
  SubjectOptions o;
  o.command = program;
  o.name = "peer";
  Subject s(o);
  std::vector<json> out;
  for (const auto& r : s.ask(lines)) {
    EXPECT_EQ(r.outcome, SubjectOutcome::answered) << r.detail;
    out.push_back(r.answer);
  }
  return out;
}

// The closed box [-1, 1.25] x [-0.5, 0.5] x [-0.75, 0.5] (docs/eval.md's leak example).
const std::string kBox =
    R"({"polygons":[[[-1,-0.5,-0.75],[-1,0.5,-0.75],[1.25,0.5,-0.75],[1.25,-0.5,-0.75]],[[-1,-0.5,0.5],[1.25,-0.5,0.5],[1.25,0.5,0.5],[-1,0.5,0.5]],[[-1,-0.5,-0.75],[1.25,-0.5,-0.75],[1.25,-0.5,0.5],[-1,-0.5,0.5]],[[-1,0.5,-0.75],[-1,0.5,0.5],[1.25,0.5,0.5],[1.25,0.5,-0.75]],[[-1,-0.5,-0.75],[-1,-0.5,0.5],[-1,0.5,0.5],[-1,0.5,-0.75]],[[1.25,-0.5,-0.75],[1.25,0.5,-0.75],[1.25,0.5,0.5],[1.25,-0.5,0.5]]]})";

#ifdef SIGHTLINE_PEER_EMBREE
TEST(RayPeers, EmbreeAnswersTheRayOpsInTheirShape) {
  const auto a = ask(SIGHTLINE_PEER_EMBREE,
                     {R"({"op":"ray_triangle","method":"watertight","origin":[0.25,0.25,1],"direction":[0,0,-1],"triangle":[[0,0,0],[1,0,0],[0,1,0]]})",
                      R"({"op":"ray_triangle","origin":[2,2,1],"direction":[0,0,-1],"triangle":[[0,0,0],[1,0,0],[0,1,0]]})",
                      R"({"op":"first_hit","scene":{"triangles":[[[0,0,0],[1,0,0],[0,1,0]],[[0,0,1],[1,0,1],[0,1,1]]]},"origin":[0.25,0.25,2],"direction":[0,0,-1]})",
                      R"({"op":"depth_complexity","scene":{"triangles":[[[0,0,0],[1,0,0],[0,1,0]],[[0,0,1],[0,1,1],[1,0,1]]]},"origin":[0.25,0.25,2],"direction":[0,0,-1],"backfaces":"ignore"})",
                      R"({"op":"depth_complexity","scene":{"triangles":[[[0,0,0],[1,0,0],[0,1,0]],[[0,0,1],[0,1,1],[1,0,1]]]},"origin":[0.25,0.25,2],"direction":[0,0,-1]})",
                      R"({"op":"leak_watertight","scene":)" + kBox + R"(,"origin":["0x1.1p+0","0x0p+0","0x0p+0"],"direction":[-1,0,0]})",
                      R"({"op":"first_hit","scene":{"triangles":[[[0,0,0],[1,0,0]]]},"origin":[0,0,1],"direction":[0,0,-1]})",
                      R"({"op":"bsp_build","scene":{"triangles":[]}})", "not json"});
  ASSERT_EQ(a.size(), 9u);
  EXPECT_EQ(a[0], json::parse(R"({"ok":true,"hit":true,"t":"0x1p+0"})"));
  EXPECT_EQ(a[1], json::parse(R"({"ok":true,"hit":false,"t":null})"));
  EXPECT_EQ(a[2], json::parse(R"({"ok":true,"hit":true,"primitive":1,"t":"0x1p+0","point":["0x1p-2","0x1p-2","0x1p+0"]})"));
  EXPECT_EQ(a[3].at("count"), 1);  // the upper triangle is clockwise from above: its normal faces along the ray
  EXPECT_EQ(a[4].at("count"), 2);
  EXPECT_EQ(a[5].at("count"), 1);  // from inside the box, through the middle of a face
  EXPECT_EQ(a[6].at("error").at("code"), "wrong_arity");
  EXPECT_EQ(a[7].at("error").at("code"), "unknown_op");
  EXPECT_EQ(a[8].at("error").at("code"), "invalid_json");
}

TEST(RayPeers, EmbreeCountsARayThroughABoxCornerMoreThanTwice) {
  const auto a = ask(SIGHTLINE_PEER_EMBREE, {R"({"op":"leak_watertight","scene":)" + kBox + R"(,"origin":[-5,-2.5,-2.75],"direction":[2,1,1]})"});
  // Independently: o + 2d = (-1, -0.5, -0.75) is the corner, and o + 3d = (1, 0.5, 0.25) lies
  // inside the face y = 0.5; a convex box is crossed exactly twice.
  ASSERT_TRUE(a.at(0).at("ok").get<bool>()) << a.at(0).dump();
  EXPECT_GT(a.at(0).at("count").get<int>(), 2) << a.at(0).dump();
}

// Godot's raycast-buffer through Embree on docs/eval.md's occlusion_query example: the box
// behind a gap 0.02 wide around the centres of column 4 (x = 1/8 of an 8-pixel row) is seen
// by the full-resolution buffer, culled by the 2-times coarser one (no coarse centre in the
// gap; the false cull Godot's users report); hzb is sightline's method, refused.
TEST(RayPeers, EmbreeAnswersOcclusionQueriesAsGodotDoes) {
  const std::string q =
      R"({"op":"occlusion_query","occluders":{"polygons":[[[-8,-8,-4],[0.46,-8,-4],[0.46,8,-4]],[[-8,-8,-4],[0.46,8,-4],[-8,8,-4]],[[0.54,-8,-4],[8,-8,-4],[8,8,-4]],[[0.54,-8,-4],[8,8,-4],[0.54,8,-4]]]},"object":{"min":[-2,-2,-12],"max":[2,2,-10]},"eye":[0,0,0],"target":[0,0,-1],"up":[0,1,0],"fov":90,"near":1,"far":100,"size":[8,8],)";
  const auto a = ask(SIGHTLINE_PEER_EMBREE, {q + R"("method":"raycast-buffer","resolution":2})", q + R"("method":"raycast-buffer","resolution":1})",
                                             q + R"("method":"hzb","resolution":1})"});
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a[0].at("visible"), false) << a[0].dump();
  EXPECT_EQ(a[0].at("samples"), 4) << "the rectangle |x|, |y| <= 0.2 overlaps the 2 x 2 central coarse pixels";
  EXPECT_EQ(a[1].at("visible"), true) << a[1].dump();
  EXPECT_EQ(a[2].at("error").at("code"), "unsupported") << a[2].dump();
}
#endif

#ifdef SIGHTLINE_PEER_CGAL_VISIBLE
TEST(RayPeers, CgalSegmentTriangleAnswersVisible) {
  const auto a = ask(SIGHTLINE_PEER_CGAL_VISIBLE,
                     {R"({"op":"visible","scene":{"triangles":[[[-1,-1,1],[1,-1,1],[0,1,1]]]},"p":[0,0,0],"q":[0,0,2],"bump":{"policy":"none"}})",
                      R"({"op":"visible","scene":{"triangles":[[[0,0,0],[2,0,0],[0,2,0]]]},"p":[0,0,-1],"q":[0,0,1]})",
                      R"({"op":"visible","scene":{"triangles":[[[0,0,0],[2,0,0],[0,2,0]]]},"p":["0x1p-1","0x1p-1",0],"q":[0,0,1]})",
                      R"({"op":"visible","scene":{"triangles":[[[0,0,0],[2,0,0],[0,2,0]]]},"p":[5,5,-1],"q":[5,5,1]})",
                      R"({"op":"visible","scene":{"triangles":[[[0,0,0],[2,0,0],[0,2,0]]]},"p":[0,0,1],"q":[0,0,1]})",
                      R"({"op":"visible","scene":{"triangles":[]},"p":[0,0,1],"q":[0,0,2],"bump":{"policy":"ulp"}})"});
  ASSERT_EQ(a.size(), 6u);
  EXPECT_EQ(a[0], json::parse(R"({"ok":true,"visible":false})"));
  EXPECT_EQ(a[1], json::parse(R"({"ok":true,"visible":false})"));  // through the triangle's vertex
  EXPECT_EQ(a[2], json::parse(R"({"ok":true,"visible":true})"));   // only the end p touches it
  EXPECT_EQ(a[3], json::parse(R"({"ok":true,"visible":true})"));
  EXPECT_EQ(a[4].at("error").at("code"), "degenerate");
  EXPECT_EQ(a[5].at("error").at("code"), "bad_argument");
}
#endif

}  // namespace
}  // namespace sightline
