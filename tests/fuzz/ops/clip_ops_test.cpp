// fuzz/ops/clip_ops.cpp: the clipping and culling ops answer their documented examples,
// reject bad input with typed errors, and show no failure under the exact kernels on any
// input family (the comparisons are themselves exact, so any tag there is a bug).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include <sightline/fuzz/engine/eval.hpp>
#include <sightline/fuzz/engine/op.hpp>
#include <sightline/fuzz/ops/clip_ops.hpp>
#include <sightline/fuzz/rng.hpp>

#include "implicit_equals_exact.hpp"

namespace {

using namespace sightline;
using nlohmann::json;

const std::vector<std::string> kOps = {"clip2d", "clip_crack", "clip_near", "clip_frustum", "cull_frustum", "backface"};

TEST(ClipOps, RegisteredInTheirSection) {
  for (const auto& name : kOps) EXPECT_EQ(find_op(name).section(), "Clipping and culling") << name;
}

// The cull_frustum fuzz target's reference (every vertex or corner, the sphere's signed
// distance with a bracketed |n|) accepts the exact kernel on every family, judges both
// answers, and knows tangent spheres from spheres one ulp away.
TEST(ClipOps, CullFrustumTargetHasAnIndependentReference) {
  const Op& op = find_op("cull_frustum");
  ASSERT_EQ(op.case_size(), 34u);
  Rng rng(23);
  std::vector<double> c(op.case_size());
  int culled = 0, kept = 0;
  for (std::size_t family = 0; family < op.families().size(); ++family)
    for (int i = 0; i < 600; ++i) {
      op.generate(family, rng, c.data());
      const auto v = cull_frustum_reference_violation(c.data());
      ASSERT_FALSE(v.has_value()) << *v << " on " << op.case_request(c.data()).dump();
      if (const auto r = cull_frustum_reference(c.data())) (*r ? culled : kept) += 1;
    }
  EXPECT_GT(culled, 50);
  EXPECT_GT(kept, 50);
  // Planes x >= 0 (and five that keep everything near the origin), a sphere of radius 1
  // centred at x = -1 - e: tangent (kept) at e = 0, culled just beyond, kept just inside.
  auto sphere = [](double cx, double r, double ny) {
    std::vector<double> s(34, 0.0);
    s[0] = 2;
    const double planes[6][4] = {{1, ny, 0, 0}, {0, 1, 0, 100}, {0, -1, 0, 100}, {0, 0, 1, 100}, {0, 0, -1, 100}, {-1, 0, 0, 100}};
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 4; ++j) s[1 + 4 * i + j] = planes[i][j];
    s[25] = cx, s[28] = r;
    return s;
  };
  EXPECT_EQ(cull_frustum_reference(sphere(-1, 1, 0).data()), std::optional<bool>(false));
  EXPECT_EQ(cull_frustum_reference(sphere(-1 - 0x1p-20, 1, 0).data()), std::optional<bool>(true));
  EXPECT_EQ(cull_frustum_reference(sphere(-1 + 0x1p-20, 1, 0).data()), std::optional<bool>(false));
  // Plane x + y >= 0, |n| = sqrt(2) (irrational, bracketed): culled iff cx + sqrt(2) < 0.
  EXPECT_EQ(cull_frustum_reference(sphere(-1.4142136, 1, 1).data()), std::optional<bool>(true));
  EXPECT_EQ(cull_frustum_reference(sphere(-1.4142135, 1, 1).data()), std::optional<bool>(false));
  for (const auto& s : {sphere(-1, 1, 0), sphere(-1 - 0x1p-20, 1, 0), sphere(-1.4142136, 1, 1), sphere(-1.4142135, 1, 1)})
    EXPECT_FALSE(cull_frustum_reference_violation(s.data()).has_value());
  auto bad = sphere(-1, -1, 0);  // a negative radius: invalid, and the exact kernel rejects it
  EXPECT_EQ(cull_frustum_reference(bad.data()), std::nullopt);
  EXPECT_FALSE(cull_frustum_reference_violation(bad.data()).has_value());
}

TEST(ClipOps, ExamplesAnswerUnderEveryKernel) {
  for (const auto& name : kOps)
    for (const char* kernel : {"exact", "filtered", "double", "float", "mpfr:30", "cgal-epick", "cgal-epeck"}) {
      json req = find_op(name).example_request();
      req["op"] = name;
      req["kernel"] = kernel;
      const json answer = eval_line(req.dump());
      EXPECT_TRUE(answer.value("ok", false)) << name << " " << kernel << ": " << answer.dump();
    }
}

TEST(ClipOps, DocumentedAnswers) {
  // clip2d: the square [-1, 2]² against the triangle (0,0), (4,0), (0,4), attribute x + y + 2.
  json a = eval_line(R"({"op":"clip2d","subject":[[-1,-1],[2,-1],[2,2],[-1,2]],"boundary":[[0,0],[4,0],[0,4]],"cleanup":true,"attributes":[[0],[3],[6],[3]]})");
  EXPECT_EQ(a["polygon"], json::parse("[[2.0,0.0],[2.0,2.0],[0.0,2.0],[0.0,0.0]]")) << a.dump();
  EXPECT_EQ(a["attributes"], json::parse("[[4.0],[6.0],[4.0],[2.0]]"));
  // clip_near: the corrected weights of docs/design.md, a = 1/4 on the edge (0,0,0) -> (8,4,-4).
  a = eval_line(R"({"op":"clip_near","polygon":[[0,0,0],[8,4,-4],[0,4,-4]],"zn":-1,"attributes":[[10],[30],[30]]})");
  EXPECT_EQ(a["polygon"][0], json::parse("[2.0,1.0,-1.0]")) << a.dump();
  EXPECT_EQ(a["attributes"][0], json::parse("[15.0]"));
  // A sphere in front of a camera is kept, one behind it culled.
  a = eval_line(R"({"op":"cull_frustum","sphere":{"center":[0,0,-5],"radius":1},"frustum":{"eye":[0,0,0],"target":[0,0,-1],"up":[0,1,0],"fov_y_degrees":90,"aspect":1,"near":1,"far":100}})");
  EXPECT_EQ(a["culled"], false) << a.dump();
  a = eval_line(R"({"op":"cull_frustum","sphere":{"center":[0,0,5],"radius":1},"frustum":{"eye":[0,0,0],"target":[0,0,-1],"up":[0,1,0],"fov_y_degrees":90,"aspect":1,"near":1,"far":100}})");
  EXPECT_EQ(a["culled"], true) << a.dump();
  a = eval_line(R"({"op":"backface","polygon":[[0,0,0],[1,0,0],[1,1,0],[0,1,0]],"eye":[3,-2,0],"vertex":3})");
  EXPECT_EQ(a["side"], "contour") << a.dump();
}

TEST(ClipOps, BadInputIsATypedError) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"op":"clip2d","subject":[[0,0],[1,0]],"boundary":[[0,0],[4,0],[0,4]]})", "wrong_arity"},
      {R"({"op":"clip2d","subject":[[0,0],[1,0],[0,1]],"boundary":[[0,0],[4,0],[1,1],[0,4]]})", "bad_argument"},
      {R"({"op":"clip2d","subject":[[0,0],[1,0],[0,1]],"boundary":[[0,0],[4,0],[8,0]]})", "degenerate"},
      {R"({"op":"clip2d","subject":[[0,0],[1,0],["nan",1]],"boundary":[[0,0],[4,0],[0,4]]})", "non_finite"},
      {R"({"op":"clip2d","subject":[[0,0],[1,0],[0,1]],"boundary":[[0,0],[4,0],[0,4]],"inside":"maybe"})", "bad_argument"},
      {R"({"op":"clip2d","subject":[[0,0],[1,0],[0,1]],"boundary":[[0,0],[4,0],[0,4]],"attributes":[[1],[2]]})", "wrong_arity"},
      {R"({"op":"clip2d","subject":[[0,0],[1,0],[0,1]],"boundary":[[0,0],[4,0],[0,4]],"attributes":[[1],[2],[3,4]]})", "wrong_arity"},
      {R"({"op":"clip_near","polygon":[[0,0,-1],[1,0,-1],[0,1,-1]],"zn":0})", "bad_argument"},
      {R"({"op":"clip_near","polygon":[[0,0],[1,0],[0,1]],"zn":-1})", "wrong_arity"},
      {R"({"op":"clip_frustum","polygon":[[0,0,0,1],[1,0,0,1],[0,1,0,1]],"depth":"reverse"})", "bad_argument"},
      {R"({"op":"cull_frustum","box":[[1,0,0],[0,1,1]],"frustum":{"eye":[0,0,0],"target":[0,0,-1],"up":[0,1,0],"fov_y_degrees":90,"aspect":1,"near":1,"far":100}})", "bad_argument"},
      {R"({"op":"cull_frustum","sphere":{"center":[0,0,0],"radius":1},"frustum":{"eye":[0,0,0],"target":[0,0,0],"up":[0,1,0],"fov_y_degrees":90,"aspect":1,"near":1,"far":100}})", "degenerate"},
      {R"({"op":"cull_frustum","sphere":{"center":[0,0,0],"radius":1},"frustum":{"planes":[]}})", "wrong_arity"},
      {R"({"op":"cull_frustum","sphere":{"center":[0,0,0],"radius":1},"polygon":[[0,0,0]],"frustum":{"eye":[0,0,0],"target":[0,0,-1],"up":[0,1,0],"fov_y_degrees":90,"aspect":1,"near":1,"far":100}})", "bad_argument"},
      {R"({"op":"cull_frustum","sphere":{"center":[0,0,0],"radius":1},"frustum":{"eye":[0,0,0],"target":[0,0,-1],"up":[0,1,0],"fov_y_degrees":190,"aspect":1,"near":1,"far":100}})", "bad_argument"},
      {R"({"op":"backface","polygon":[[0,0,0],[1,0,0],[1,1,0],[0,1,1]],"eye":[0,0,5]})", "bad_argument"},
      {R"({"op":"backface","polygon":[[0,0,0],[1,1,1],[2,2,2]],"eye":[0,0,5]})", "degenerate"},
      {R"({"op":"backface","polygon":[[0,0,0],[1,0,0],[0,1,0]],"eye":[0,0,5],"vertex":7})", "bad_argument"},
  };
  for (const auto& [line, code] : cases) {
    const json a = eval_line(line);
    EXPECT_FALSE(a.value("ok", true)) << line;
    EXPECT_EQ(a["error"]["code"], code) << line << " -> " << a.dump();
  }
}

// Exact kernels: no tag on any family (300 cases each), including cgal-epeck on a few.
TEST(ClipOps, ExactKernelsShowNoFailure) {
  for (const auto& name : kOps) {
    const Op& op = find_op(name);
    for (std::size_t f = 0; f < op.families().size(); ++f) {
      const std::size_t n = 300;
      std::vector<double> cases(n * op.case_size());
      for (std::size_t i = 0; i < n; ++i) {
        Rng rng = Rng::for_case(7, f, i);
        op.generate(f, rng, cases.data() + i * op.case_size());
      }
      std::vector<std::uint32_t> masks(n, 0);
      op.differential(KernelSpec{KernelFamily::exact, 0}, cases.data(), n, masks.data());
      for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(masks[i], 0u) << name << " " << op.families()[f] << ": " << op.case_request(cases.data() + i * op.case_size()).dump();
      op.differential(KernelSpec{KernelFamily::cgal_epeck, 0}, cases.data(), 20, masks.data());
      for (std::size_t i = 0; i < 20; ++i) EXPECT_EQ(masks[i], 0u) << name << " cgal-epeck";
    }
  }
}

// Every generated coordinate is a float, so that every kernel sees the same geometry.
TEST(ClipOps, GeneratedCasesAreFloats) {
  for (const auto& name : kOps) {
    const Op& op = find_op(name);
    for (std::size_t f = 0; f < op.families().size(); ++f)
      for (std::size_t i = 0; i < 300; ++i) {
        std::vector<double> c(op.case_size());
        Rng rng = Rng::for_case(11, f, i);
        op.generate(f, rng, c.data());
        for (double x : c) ASSERT_EQ(x, static_cast<double>(static_cast<float>(x))) << name << " " << op.families()[f] << " case " << i;
      }
  }
}

// A replayed case answers through eval like the op's own run, and draws a picture.
TEST(ClipOps, CaseRequestsReplayAndDraw) {
  for (const auto& name : kOps) {
    const Op& op = find_op(name);
    std::vector<double> c(op.case_size());
    Rng rng(3);
    op.generate(1, rng, c.data());
    json req = op.case_request(c.data());
    req["kernel"] = "float";
    EXPECT_TRUE(eval_line(req.dump()).contains("ok")) << name;
    const std::string svg = op.picture(c.data(), KernelSpec{KernelFamily::float_, 0}, 320, 240);
    EXPECT_NE(svg.find("<svg"), std::string::npos) << name;
  }
}

}  // namespace

namespace {

using namespace sightline;
using nlohmann::json;

// An external subject may refuse a clip2d subject polygon that is not simple (a library's
// Boolean operations take simple polygons only): the refusal passes exactly when the
// polygon is not simple, by an exact test; refusing a simple one loses its area.
TEST(ClipOps, Clip2dAcceptsARefusalExactlyWhenTheSubjectIsNotSimple) {
  const Op& op = find_op("clip2d");
  const json refusal = {{"error", "bad_argument"}};
  const std::vector<std::string> tags = op.tags();
  const auto spurious = std::uint32_t(1) << (std::find(tags.begin(), tags.end(), "spurious-empty") - tags.begin());
  auto judged = [&](std::vector<double> subject) {
    std::vector<double> c = subject;
    for (const double b : {0.0, 0.0, 4.0, 0.0, 4.0, 4.0, 0.0, 4.0, 0.0, 0.0, 1.0}) c.push_back(b);  // boundary, attribute
    return op.judge_answer(c.data(), refusal, op.reference_answer(c.data()));
  };
  EXPECT_EQ(judged({-1, -1, 2, 2, 2, -1, -1, 2}), 0u);                            // a bow tie
  EXPECT_EQ(judged({0, 0, 2, 0, 1, 0, 1, 2}), 0u);                                // a vertex on another edge
  EXPECT_EQ(judged({1, 1, 2, 1, 1, 1, 1, 2}), 0u);                                // a repeated vertex
  EXPECT_EQ(judged({0, 0, 1, 0, 2, 0, 3, 0}), 0u);                                // all on one line
  EXPECT_EQ(judged({-1, -1, 2, -1, 2, 2, -1, 2}), spurious);                      // a square
  EXPECT_EQ(judged({1, 1, 1, 3, 1.5, 1.5, 3, 1}), spurious);                      // concave, clockwise
  EXPECT_EQ(judged({5, 5, 6, 5, 6, 6, 5, 6}), 0u);                                // simple, outside: no area lost
  EXPECT_EQ(judged({0x1p-30, 1, 2, 1, 1, 1 + 0x1p-30, 1, 2}), spurious);          // a hair from touching
  // Any other error is judged as a kernel's error is.
  std::vector<double> c = {-1, -1, 2, 2, 2, -1, -1, 2, 0, 0, 4, 0, 4, 4, 0, 4, 0, 0, 1};
  EXPECT_NE(op.judge_answer(c.data(), json{{"error", "non_finite_result"}}, op.reference_answer(c.data())), 0u);
}

}  // namespace

// The implicit kernel gives the exact kernel's answer on every family of clip2d and
// clip_crack: no tag in the differential (judged against the exact kernel's answer by
// exact tests), eval-shaped outcomes equal to exact's (vertices and attributes as equal
// rationals, the same shared cuts), and the libFuzzer invariant (implicit == exact) holds.
TEST(ClipOps, ImplicitEqualsExactOnEveryFamily) {
  for (const char* name : {"clip2d", "clip_crack"}) {
    Rng rng(31);
    const auto r = test::expect_implicit_equals_exact(find_op(name), rng, 300, 20);
    EXPECT_GT(r.compared, 800u) << name;
    EXPECT_GT(r.nonempty, 400u) << name;
  }
}

// eval under implicit prints exact rationals, the exact kernel's answer, including for
// rational attributes (exact under implicit) and for cuts of cuts.
TEST(ClipOps, ImplicitEvalPrintsTheExactAnswer) {
  const std::vector<std::string> requests = {
      R"({"op":"clip2d","subject":[[-1,-1],[2,-1],[2,2],[-1,2]],"boundary":[[0,0],[4,0],[0,4]],"cleanup":true,"attributes":[[0],[3],[6],[3]]})",
      R"({"op":"clip2d","subject":[[-3,-1],[3,-1.5],[2.5,2],[-2,2.5]],"boundary":[[0,-1.75],[1.75,0],[0,1.75],[-1.75,0]],"attributes":[["1/3"],[0.1],[2],[-5]]})",
      R"({"op":"clip2d","subject":[[0.1,0.2],[0.7,0.1],[0.3,0.9]],"boundary":[[0,0],[0.3,0.05],[0.6,0.4],[0.2,0.7]],"inside":"open","cleanup":true})",
      R"({"op":"clip_crack","a":[-2,0.25],"b":[3,0.5],"c":[0,3],"d":[0.5,-3],"boundary":[[-1,-1],[1,-1],[1,1],[-1,1]]})",
  };
  for (const auto& r : requests) {
    json ie = json::parse(r), ee = json::parse(r);
    ie["kernel"] = "implicit", ee["kernel"] = "exact";
    const json a = eval_line(ie.dump()), b = eval_line(ee.dump());
    ASSERT_TRUE(a.value("ok", false)) << a.dump();
    json a2 = a, b2 = b;
    a2.erase("kernel"), b2.erase("kernel");
    EXPECT_EQ(a2, b2) << r;
    EXPECT_FALSE(a.contains("inexact_input")) << a.dump();
  }
  // 0.1 is not a double: the subject is rounded, as in filtered, and says so.
  const json a = eval_line(R"({"op":"clip2d","kernel":"implicit","subject":[["0.1",0],[1,0],[0,1]],"boundary":[[0,0],[4,0],[0,4]]})");
  EXPECT_EQ(a.value("inexact_input", false), true) << a.dump();
}

// clip_near, clip_frustum, backface and cull_frustum under implicit give the exact kernel's
// answer on every family: no tag, eval-shaped outcomes equal to exact's (the clips'
// vertices and attributes as equal rationals; backface's side; cull_frustum's verdict), and the
// libFuzzer invariant (implicit == exact) holds.
TEST(ClipOps, ImplicitEqualsExactOnNearClipAndCulling) {
  for (const char* name : {"clip_near", "clip_frustum", "backface", "cull_frustum"}) {
    Rng rng(37);
    const auto r = test::expect_implicit_equals_exact(find_op(name), rng, 400, 20);
    EXPECT_GT(r.compared, 1000u) << name;
    if (std::string(name) == "clip_near" || std::string(name) == "clip_frustum") {
      EXPECT_GT(r.nonempty, 600u) << name;
    }
  }
}

// A clip-space polygon that is not planar there (a quadrilateral whose w differ, as a
// projected 3D quadrilateral's do) has cuts of cuts that are no point of the input: the
// implicit kernel refuses it, naming the first vertex off the plane of the ones before it;
// exact clips it.
TEST(ClipOps, ImplicitFrustumClipRefusesANonPlanarPolygon) {
  const std::string r = R"({"op":"clip_frustum","polygon":[[-1.5,-1.25,0.25,1],[1.75,-1.5,0.25,1],[1.5,1.5,0.25,2],[-1.25,1.75,0.25,1]]})";
  json ie = json::parse(r), ee = json::parse(r);
  ie["kernel"] = "implicit", ee["kernel"] = "exact";
  const json a = eval_line(ie.dump()), b = eval_line(ee.dump());
  EXPECT_EQ(a["error"]["code"], "bad_argument") << a.dump();
  EXPECT_NE(a["error"]["message"].get<std::string>().find("vertex 3 is off the plane"), std::string::npos) << a.dump();
  EXPECT_TRUE(b.value("ok", false)) << b.dump();
}

// eval under implicit answers what exact answers where rounding would not: backface on a
// mixed fan that `filtered` gets wrong, a sphere 2^-60 beyond a plane that `filtered`
// keeps, clip_near with rational attributes (exact under implicit) and cuts whose
// coordinates are not doubles.
TEST(ClipOps, ImplicitEvalOnNearClipAndCulling) {
  const std::string box = R"({"normal":[-1,0,0],"offset":100},{"normal":[0,1,0],"offset":100},{"normal":[0,-1,0],"offset":100},)"
                          R"({"normal":[0,0,1],"offset":100},{"normal":[0,0,-1],"offset":100})";
  const std::vector<std::string> requests = {
      R"({"op":"backface","eye":["0x0p+0","0x0p+0","-0x1p+0"],"polygon":[["-0x1.dp+50","-0x1.ep+50","0x1.d5p+50"],["0x1.dp+5","-0x1.ep+5","-0x1.52p+4"],["0x1.1p-9","0x1.4p-9","-0x1.1fp-9"],["-0x1.2p-2","-0x1.5p-2","0x1.2fp-2"]],"vertex":0})",
      R"({"op":"cull_frustum","sphere":{"center":[-1,0,0],"radius":1},"frustum":{"planes":[{"normal":[1,0,0],"offset":"-0x1p-60"},)" + box + "]}}",
      R"({"op":"cull_frustum","sphere":{"center":[0,0,-5],"radius":1},"frustum":{"eye":[0,0,0],"target":[0,0,-1],"up":[0,1,0],"fov_y_degrees":90,"aspect":1,"near":1,"far":100}})",
      R"({"op":"clip_near","polygon":[[0,0,0],[0.3,0.7,-4],[0.1,4,-3]],"zn":-1,"attributes":[["1/3"],[0.1],[7]]})",
      R"({"op":"clip_near","polygon":[[0,0,0],[8,4,-4],[0,4,-4],[1,0,-1]],"zn":-1,"inside":"open","attributes":[[10],[30],[30],[5]]})",
      // A triangle through a corner of the volume (cuts of cuts on two planes), with w <= 0.
      R"({"op":"clip_frustum","polygon":[[-3,0.1,0.2,1],[0.3,-2.7,0.5,1.5],[0.7,0.9,-3,-0.5]],"attributes":[["1/3"],[0.1],[7]]})",
      R"({"op":"clip_frustum","polygon":[[-3,0.1,0.2,1],[0.3,-2.7,0.5,1.5],[0.7,0.9,-3,-0.5]],"depth":"zero-to-one","inside":"open"})",
      // A quadrilateral of one w (planar in clip space) crossing four planes.
      R"({"op":"clip_frustum","polygon":[[-1.5,-1.25,0.25,1],[1.75,-1.5,0.25,1],[1.5,1.5,0.25,1],[-1.25,1.75,0.25,1]],"attributes":[[1],[2],[3],[4]]})",
  };
  for (const auto& r : requests) {
    json ie = json::parse(r), ee = json::parse(r), fe = json::parse(r);
    ie["kernel"] = "implicit", ee["kernel"] = "exact", fe["kernel"] = "filtered";
    const json a = eval_line(ie.dump()), b = eval_line(ee.dump());
    ASSERT_TRUE(a.value("ok", false)) << a.dump();
    json a2 = a, b2 = b;
    a2.erase("kernel"), b2.erase("kernel");
    EXPECT_EQ(a2, b2) << r;
    if (r.find("backface") != std::string::npos || r.find("0x1p-60") != std::string::npos) {
      json f2 = eval_line(fe.dump());
      f2.erase("kernel");
      EXPECT_NE(f2, b2) << "the case does not need exact decisions: " << r;
    }
  }
}
