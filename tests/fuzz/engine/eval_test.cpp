// fuzz/engine/eval.cpp: every op answers, every bad line gets a typed error, nothing throws.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include <gmpxx.h>

#include <sightline/fuzz/engine/eval.hpp>
#include <sightline/fuzz/engine/kernel_spec.hpp>
#include <sightline/fuzz/engine/op.hpp>
#include <sightline/fuzz/rng.hpp>

namespace sightline {
namespace {

using nlohmann::json;

std::string error_code(const json& a) { return a.at("ok").get<bool>() ? "" : a.at("error").at("code").get<std::string>(); }

TEST(Eval, EveryOpAnswersItsExampleUnderEveryKernel) {
  for (const auto& op : ops())
    for (const char* kernel : {"float", "double", "filtered", "exact", "mpfr:8", "mpfr:200", "cgal-epick", "cgal-epeck"}) {
      json req = op->example_request();
      req["op"] = op->name();
      req["kernel"] = kernel;
      const json a = eval_line(req.dump());
      ASSERT_TRUE(a.at("ok").get<bool>()) << op->name() << " " << kernel << ": " << a.dump();
      EXPECT_EQ(a.at("kernel"), parse_kernel(kernel).name());
    }
}

TEST(Eval, KnownAnswers) {
  EXPECT_EQ(eval_line(R"({"op":"orient2d","points":[[0,0],[1,0],[0,1]]})")["sign"], 1);
  EXPECT_EQ(eval_line(R"({"op":"orient2d","points":[[0,0],[0,1],[1,0]]})")["sign"], -1);
  EXPECT_EQ(eval_line(R"({"op":"orient2d","kernel":"double","points":[[0.5,0.5],[12,12],[24,24]]})")["sign"], 0);
  EXPECT_EQ(eval_line(R"({"op":"orient3d","points":[[0,0,0],[1,0,0],[0,1,0],[0,0,1]]})")["sign"], 1);
  EXPECT_EQ(eval_line(R"({"op":"side_of_plane","plane":{"normal":[0,0,1],"offset":-1},"point":[0,0,2]})")["side"], 1);
  EXPECT_EQ(eval_line(R"({"op":"side_of_plane","plane":{"points":[[0,0,0],[1,0,0],[0,1,0]]},"point":[0,0,-2]})")["side"], -1);
  EXPECT_EQ(eval_line(R"({"op":"dot_sign","a":[1,2],"b":[-2,1]})")["sign"], 0);
  EXPECT_EQ(eval_line(R"({"op":"compare_squared_distance","p":[0,0,0],"q":[1,0,0],"r":[0,2,0]})")["sign"], -1);
  // Rationals are exact under exact: (1/3, 1/3) is on the line y = x.
  EXPECT_EQ(eval_line(R"({"op":"orient2d","points":[["1/3","1/3"],[0,0],[1,1]]})")["sign"], 0);
}

TEST(Eval, TheKettnerFailureIsVisibleThroughEval) {
  // p = (0.5 + 2^-53 * 17, 0.5 + 2^-53 * 3): exactly right of y = x... double says otherwise
  // for some cells; filtered must agree with exact everywhere.
  for (int x = 0; x < 32; ++x)
    for (int y = 0; y < 32; ++y) {
      char buf[256];
      std::snprintf(buf, sizeof buf, R"({"op":"orient2d","kernel":"%%s","points":[["%a","%a"],[12,12],[24,24]]})", 0.5 + x * 0x1p-53,
                    0.5 + y * 0x1p-53);
      char f[300], e[300];
      std::snprintf(f, sizeof f, buf, "filtered");
      std::snprintf(e, sizeof e, buf, "exact");
      ASSERT_EQ(eval_line(f)["sign"], eval_line(e)["sign"]) << f;
    }
}

TEST(Eval, InexactInputIsReported) {
  EXPECT_TRUE(eval_line(R"({"op":"orient2d","kernel":"float","points":[["1/3",0],[1,1],[2,2]]})").value("inexact_input", false));
  EXPECT_TRUE(eval_line(R"({"op":"orient2d","kernel":"double","points":[["0.1",0],[1,1],[2,2]]})").value("inexact_input", false));
  EXPECT_FALSE(eval_line(R"({"op":"orient2d","kernel":"exact","points":[["0.1",0],[1,1],[2,2]]})").contains("inexact_input"));
  EXPECT_FALSE(eval_line(R"({"op":"orient2d","kernel":"double","points":[[0.5,0],[1,1],[2,2]]})").contains("inexact_input"));
}

TEST(Eval, BadInputGetsTypedErrors) {
  const std::pair<const char*, const char*> cases[] = {
      {"", "invalid_json"},
      {"garbage", "invalid_json"},
      {"[1,2,3]", "invalid_json"},
      {R"({"op":"orient2d","points":[[0,0],[1,1],[2,2]])", "invalid_json"},
      {R"({"points":[[0,0],[1,1],[2,2]]})", "bad_argument"},
      {R"({"op":7})", "bad_argument"},
      {R"({"op":"nope"})", "unknown_op"},
      {R"({"op":"orient2d","kernel":"quad","points":[[0,0],[1,1],[2,2]]})", "unknown_kernel"},
      {R"({"op":"orient2d","kernel":"mpfr:1","points":[[0,0],[1,1],[2,2]]})", "unknown_kernel"},
      {R"({"op":"orient2d","kernel":"mpfr:x","points":[[0,0],[1,1],[2,2]]})", "unknown_kernel"},
      {R"({"op":"orient2d","kernel":3,"points":[[0,0],[1,1],[2,2]]})", "bad_argument"},
      {R"({"op":"orient2d"})", "bad_argument"},
      {R"({"op":"orient2d","points":[[0,0],[1,1]]})", "wrong_arity"},
      {R"({"op":"orient2d","points":[[0,0,0],[1,1],[2,2]]})", "wrong_arity"},
      {R"({"op":"orient2d","points":[[0,0],[1,1],"x"]})", "bad_argument"},
      {R"({"op":"orient2d","points":[["nan",0],[1,1],[2,2]]})", "non_finite"},
      {R"({"op":"orient2d","points":[["-Infinity",0],[1,1],[2,2]]})", "non_finite"},
      {R"({"op":"orient2d","points":[[1e999,0],[1,1],[2,2]]})", "invalid_json"},  // the JSON parser rejects the overflow
      {R"({"op":"orient2d","points":[["1/0",0],[1,1],[2,2]]})", "bad_argument"},
      {R"({"op":"orient2d","points":[["1e99999999",0],[1,1],[2,2]]})", "bad_argument"},
      {R"({"op":"orient2d","points":[["0x1.8q3",0],[1,1],[2,2]]})", "bad_argument"},
      {R"({"op":"orient2d","points":[[true,0],[1,1],[2,2]]})", "bad_argument"},
      {R"({"op":"orient2d","kernel":"float","points":[[1e300,0],[1,1],[2,2]]})", "out_of_range"},
      {R"({"op":"orient2d","kernel":"double","points":[["1e400",0],[1,1],[2,2]]})", "out_of_range"},
      {R"({"op":"orient2d","points":[[1e400,0],[1,1],[2,2]]})", "invalid_json"},  // a JSON number overflowing double (docs/eval.md)
      {R"({"op":"orient2d","points":[["1e400",0],[1,1],[2,2]]})", ""},              // the string is read exactly
      {R"({"op":"side_of_plane","plane":[1,2,3],"point":[0,0,0]})", "bad_argument"},
      {R"({"op":"side_of_plane","plane":{"normal":[0,0,1]},"point":[0,0,0]})", "bad_argument"},
      {R"({"op":"orient2d","id":{"a":1},"points":[[0,0],[1,1],[2,2]]})", "bad_argument"},
  };
  for (const auto& [line, code] : cases) {
    const json a = eval_line(line);
    EXPECT_EQ(error_code(a), code) << line << " -> " << a.dump();
    if (!a.at("ok").get<bool>()) {
      EXPECT_FALSE(a.at("error").at("message").get<std::string>().empty());
    }
  }
}

TEST(Eval, NaiveOverflowIsAnErrorNotAGuess) {
  // inf - inf in the naive double evaluation: no answer, and it says so.
  const json a = eval_line(R"({"op":"orient2d","kernel":"double","points":[[-1.7e308,-1.7e308],[1.7e308,1.7e308],[1.7e308,-1.7e308]]})");
  EXPECT_EQ(error_code(a), "non_finite_result") << a.dump();
  // The filtered kernel falls back and answers.
  EXPECT_TRUE(eval_line(R"({"op":"orient2d","kernel":"filtered","points":[[-1.7e308,-1.7e308],[1.7e308,1.7e308],[1.7e308,-1.7e308]]})")
                  .at("ok")
                  .get<bool>());
}

TEST(Eval, IdIsEchoedOnAnswersAndErrors) {
  EXPECT_EQ(eval_line(R"({"op":"orient2d","id":"a1","points":[[0,0],[1,0],[0,1]]})")["id"], "a1");
  EXPECT_EQ(eval_line(R"({"op":"orient2d","id":7,"points":[[0,0],[1,0]]})")["id"], 7);
}

TEST(Eval, StreamAnswersEveryLineInOrder) {
  std::istringstream in("{\"op\":\"kernels\"}\nnot json\n{\"op\":\"orient2d\",\"points\":[[0,0],[1,0],[0,1]]}\r\n\n");
  std::ostringstream out;
  EXPECT_EQ(eval_stream(in, out), 0);
  std::istringstream lines(out.str());
  std::string line;
  std::vector<json> answers;
  while (std::getline(lines, line)) answers.push_back(json::parse(line));
  ASSERT_EQ(answers.size(), 4u);
  EXPECT_TRUE(answers[0]["ok"].get<bool>());
  EXPECT_EQ(error_code(answers[1]), "invalid_json");
  EXPECT_EQ(answers[2]["sign"], 1);
  EXPECT_EQ(error_code(answers[3]), "invalid_json");
}

TEST(Eval, DeepNestingAndInvalidUtf8DoNotCrash) {
  std::string deep(100000, '[');
  EXPECT_FALSE(eval_line(deep).at("ok").get<bool>());
  std::string nested = R"({"op":"orient2d","points":)" + std::string(5000, '[') + std::string(5000, ']') + "}";
  EXPECT_FALSE(eval_line(nested).at("ok").get<bool>());
  std::istringstream in("{\"op\":\"nope\xff\"}\n");
  std::ostringstream out;
  eval_stream(in, out);
  EXPECT_NE(out.str().find("\"ok\":false"), std::string::npos);
}

// Any line at all: an answer object with a boolean "ok", never an exception.
RC_GTEST_PROP(Eval, NeverThrowsOnArbitraryLines, (const std::string& line)) {
  const json a = eval_line(line);
  RC_ASSERT(a.is_object());
  RC_ASSERT(a.at("ok").is_boolean());
}

RC_GTEST_PROP(Eval, NeverThrowsOnMutatedRequests, (std::size_t position, char replacement)) {
  std::string line = R"({"op":"orient3d","kernel":"mpfr:30","points":[[0,"1/3",2],[1,0,"0x1p-3"],[0,1,0],[0,0,1]],"id":1})";
  line[position % line.size()] = replacement;
  const json a = eval_line(line);
  RC_ASSERT(a.at("ok").is_boolean());
}

}  // namespace
}  // namespace sightline

// --- Strict requests, echoed parameters, limits, file access, V (issue 15) -------------------

namespace sightline {
namespace {

std::string message(const json& a) { return a.at("error").at("message").get<std::string>(); }

// The duplicate-key error is found while parsing, before the request is read: its answer
// still names the request's id, so a client matching answers by id finds it.
TEST(EvalStrict, DuplicateKeyErrorNamesTheRequestId) {
  const json a = eval_line(R"({"id":"req-7","op":"orient2d","points":[[0,0],[1,0],[0,1]],"points":[[0,0],[0,1],[1,0]]})");
  ASSERT_EQ(error_code(a), "bad_argument") << a.dump();
  EXPECT_EQ(a.value("id", json()), "req-7") << a.dump();
  EXPECT_NE(message(a).find("request id \"req-7\""), std::string::npos) << a.dump();
  EXPECT_EQ(message(a).rfind("points:", 0), 0u) << a.dump();
  const json n = eval_line(R"({"op":"orient2d","id":12,"kernel":"double","kernel":"exact","points":[[0,0],[1,0],[0,1]]})");
  EXPECT_EQ(n.value("id", json()), 12) << n.dump();
  const json none = eval_line(R"({"op":"orient2d","points":[[0,0],[1,0],[0,1]],"points":[[0,0],[0,1],[1,0]]})");
  EXPECT_FALSE(none.contains("id")) << none.dump();
  EXPECT_EQ(message(none).find("request id"), std::string::npos) << none.dump();
}

TEST(EvalStrict, UnknownAndDuplicateKeysAreErrorsNamingThem) {
  const std::pair<const char*, const char*> cases[] = {
      {R"({"op":"orient2d","kernal":"double","points":[[0,0],[1,0],[0,1]]})", "kernal"},
      {R"({"op":"ray_triangle","methd":"exact","origin":[0,0,1],"direction":[0,0,-1],"triangle":[[0,0,0],[1,0,0],[0,1,0]]})", "methd"},
      {R"({"op":"side_of_plane","plane":{"normal":[0,0,1],"offset":0,"offest":1},"point":[0,0,1]})", "plane.offest"},
      {R"({"op":"visible","scene":{"triangles":[]},"p":[0,0,0],"q":[0,0,1],"bump":{"policy":"none","epsilom":1}})", "bump.epsilom"},
      {R"({"op":"visible","scene":{"triangles":[],"triangels":[]},"p":[0,0,0],"q":[0,0,1]})", "scene.triangels"},
      {R"({"op":"visible","method":"exact","scene":{"triangles":[]},"p":[0,0,0],"q":[0,0,1]})", "method"},  // V takes no method
      {R"({"op":"depth_sort","heuristic":"input","scene":{"triangles":[[[0,0,0],[1,0,0],[0,1,0]]]},"eye":[0,0,5]})", "heuristic"},
      {R"({"op":"leak_watertight","method":"exact","scene":{"triangles":[]},"origin":[0,0,1],"direction":[0,0,-1]})", "method"},
      {R"({"op":"kernels","kernel":"double"})", "kernel"},
      {R"({"op":"orient2d","points":[[0,0],[1,0],[0,1]],"points":[[0,0],[0,1],[1,0]]})", "points"},
      {R"({"op":"orient2d","kernel":"double","kernel":"exact","points":[[0,0],[1,0],[0,1]]})", "kernel"},
      {R"({"op":"side_of_plane","plane":{"normal":[0,0,1],"offset":0,"offset":1},"point":[0,0,1]})", "offset"},
  };
  for (const auto& [line, key] : cases) {
    const json a = eval_line(line);
    ASSERT_EQ(error_code(a), "bad_argument") << line << " -> " << a.dump();
    EXPECT_EQ(message(a).rfind(std::string(key) + ":", 0), 0u) << line << " -> " << a.dump();
  }
}

TEST(EvalStrict, EveryOkAnswerEchoesItsParametersDefaultsIncluded) {
  for (const auto& op : ops()) {
    json req = op->example_request();
    req["op"] = op->name();
    const json a = eval_line(req.dump());
    ASSERT_TRUE(a.at("ok").get<bool>()) << a.dump();
    ASSERT_TRUE(a.at("params").is_object()) << op->name() << ": " << a.dump();
  }
  const json clip = eval_line(R"({"op":"clip2d","subject":[[0,0],[1,0],[0,1]],"boundary":[[0,0],[4,0],[0,4]]})");
  EXPECT_EQ(clip.at("params"), json::parse(R"({"cleanup":false,"inside":"closed"})")) << clip.dump();
  const json ray = eval_line(R"({"op":"ray_triangle","origin":[0,0,1],"direction":[0,0,-1],"triangle":[[0,0,0],[1,0,0],[0,1,0]]})");
  EXPECT_EQ(ray.at("params"), json::parse(R"({"method":"watertight"})"));
  const json bsp = eval_line(R"({"op":"bsp_build","scene":{"triangles":[[[0,0,0],[1,0,0],[0,1,0]]]},"seed":7})");
  EXPECT_EQ(bsp.at("params"), json::parse(R"({"candidates":10,"heuristic":"least-splits","max_fragments":4096,"seed":7})"));
  const json vis = eval_line(R"({"op":"visible","scene":{"triangles":[]},"p":[0,0,0],"q":[0,0,1]})");
  EXPECT_EQ(vis.at("params"), json::parse(R"({"bump":{"policy":"none"}})"));
  const json leak = eval_line(R"({"op":"leak_exact","scene":{"triangles":[]},"origin":[0,0,1],"direction":[0,0,-1]})");
  EXPECT_EQ(leak.at("params"), json::parse(R"({"backfaces":"count","method":"exact"})"));
  // kernels and ops take no kernel and no parameters.
  const json k = eval_line(R"({"op":"kernels"})");
  EXPECT_FALSE(k.contains("kernel"));
  EXPECT_EQ(k.at("params"), json::object());
}

// A strictly convex polygon of n vertices on the parabola y = x^2 (exact doubles).
json parabola(int n, double shift = 0) {
  json b = json::array();
  for (int i = 0; i < n; ++i) b.push_back({double(i) + shift, double(i) * double(i)});
  return b;
}

TEST(EvalLimits, ALargeConvexBoundaryAnswers) {
  // 10,000 vertices: the convexity check is linear, and a subject near the boundary's
  // start crosses few of its edges.
  json req = {{"op", "clip2d"}, {"boundary", parabola(10000)}, {"subject", {{0, 0.5}, {3, 0.5}, {3, 20}, {0, 20}}}};
  const json a = eval_line(req.dump());
  ASSERT_TRUE(a.at("ok").get<bool>()) << a.dump().substr(0, 400);
  EXPECT_FALSE(a.at("polygon").empty());
  // Reversed (clockwise) it is convex too; a pentagram is not.
  json rev = parabola(10000);
  std::reverse(rev.begin(), rev.end());
  req["boundary"] = rev;
  EXPECT_TRUE(eval_line(req.dump()).at("ok").get<bool>());
  const json star = eval_line(R"({"op":"clip2d","subject":[[0,0],[1,0],[0,1]],"boundary":[[10,0],[-8,6],[3,-9],[3,9],[-8,-6]]})");
  EXPECT_EQ(error_code(star), "bad_argument") << star.dump();
  const json reflex = eval_line(R"({"op":"clip2d","subject":[[0,0],[1,0],[0,1]],"boundary":[[0,0],[4,0],[1,1],[0,4]]})");
  EXPECT_EQ(error_code(reflex), "bad_argument") << reflex.dump();
  const json collinear = eval_line(R"({"op":"clip2d","subject":[[0,0],[1,0],[0,1]],"boundary":[[0,0],[2,0],[4,0],[0,4]]})");
  EXPECT_EQ(error_code(collinear), "degenerate") << collinear.dump();
}

TEST(EvalLimits, LargerInputIsLimitExceeded) {
  auto code_of = [](const json& req) { return error_code(eval_line(req.dump())); };
  // More vertices than a polygon may have.
  EXPECT_EQ(code_of({{"op", "clip2d"}, {"boundary", parabola(70000)}, {"subject", {{0, 1}, {1, 1}, {1, 2}}}}), "limit_exceeded");
  // A subject around the whole boundary: every pass keeps all of it (quadratic work).
  EXPECT_EQ(code_of({{"op", "clip2d"}, {"boundary", parabola(4000)}, {"subject", {{-1e9, -1}, {1e9, -1}, {0, 1e9}}}}), "limit_exceeded");
  EXPECT_EQ(code_of({{"op", "clip_crack"}, {"a", {0, 0}}, {"b", {1, 0}}, {"c", {0, 1}}, {"d", {1, -1}}, {"boundary", parabola(3000)}}),
            "limit_exceeded");
  json tris = json::array();
  for (int i = 0; i < 300; ++i) tris.push_back({{i, 0, 0}, {i, 1, 0}, {i, 0, 1}});
  EXPECT_EQ(code_of({{"op", "bsp_build"}, {"scene", {{"triangles", tris}}}}), "limit_exceeded");
  EXPECT_EQ(code_of({{"op", "depth_sort"}, {"scene", {{"triangles", tris}}}, {"eye", {0, 0, 100}}}), "limit_exceeded");
  json many = json::array();
  for (int i = 0; i < 70000; ++i) many.push_back({{i, 0, 0}, {i, 1, 0}, {i, 0, 1}});
  EXPECT_EQ(code_of({{"op", "first_hit"}, {"scene", {{"triangles", many}}}, {"origin", {0, 0, 1}}, {"direction", {0, 0, -1}}}), "limit_exceeded");
  EXPECT_EQ(code_of({{"op", "painter"}, {"scene", {{"triangles", many}}}, {"direction", {0, 0, -1}}}), "limit_exceeded");
  const json one = {{"triangles", {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}}}};
  EXPECT_EQ(code_of({{"op", "bsp_build"}, {"scene", one}, {"candidates", 1000}}), "limit_exceeded");
  EXPECT_EQ(code_of({{"op", "bsp_build"}, {"scene", one}, {"max_fragments", 1ll << 30}}), "limit_exceeded");
  EXPECT_EQ(error_code(eval_line(std::string(kMaxRequestBytes + 1, ' '))), "limit_exceeded");
}

// --- What a request may open ---

namespace fs = std::filesystem;

struct TempDirs {
  fs::path root, allowed, other;
  TempDirs() {
    root = fs::temp_directory_path() / ("sightline_eval_files_" + std::to_string(::getpid()));
    allowed = root / "allowed", other = root / "other";
    fs::create_directories(allowed);
    fs::create_directories(other);
    for (const auto& d : {allowed, other}) std::ofstream(d / "quad.off") << "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";
    std::error_code ec;
    fs::create_symlink(other / "quad.off", allowed / "link.off", ec);
  }
  ~TempDirs() {
    std::error_code ec;
    fs::remove_all(root, ec);
  }
};

json mesh_request(const std::string& path) {
  return {{"op", "depth_complexity"}, {"scene", {{"mesh", path}}}, {"origin", {0.5, 0.5, 1}}, {"direction", {0, 0, -1}}};
}

TEST(EvalFiles, OnlyAllowedDirectoriesAreOpened) {
  const TempDirs t;
  EvalOptions opt;
  opt.files.allowed = {fs::current_path(), t.allowed};
  EXPECT_EQ(eval_line(mesh_request((t.allowed / "quad.off").string()).dump(), opt)["count"], 1);
  // Outside, through a symlink, through "..": refused, and the message is the same whether
  // or not the file exists.
  for (const fs::path& p : {t.other / "quad.off", t.allowed / "link.off", t.allowed / ".." / "other" / "quad.off"}) {
    const json a = eval_line(mesh_request(p.string()).dump(), opt);
    EXPECT_EQ(error_code(a), "bad_argument") << p << ": " << a.dump();
  }
  const json there = eval_line(mesh_request((t.other / "quad.off").string()).dump(), opt);
  const json absent = eval_line(mesh_request((t.other / "none.off").string()).dump(), opt);
  EXPECT_EQ(error_code(absent), "bad_argument");
  auto without = [](std::string m, const std::string& name) {
    const auto at = m.find(name);
    return at == std::string::npos ? m : m.substr(0, at) + m.substr(at + name.size());
  };
  EXPECT_EQ(without(message(there), "quad.off"), without(message(absent), "none.off"));
  // Inside an allowed directory a missing file is io_error.
  EXPECT_EQ(error_code(eval_line(mesh_request((t.allowed / "none.off").string()).dump(), opt)), "io_error");
  // By default only the current directory: a relative name there is read.
  EXPECT_EQ(error_code(eval_line(mesh_request((t.allowed / "quad.off").string()).dump())), "bad_argument");
  const fs::path here = fs::current_path() / ("sightline_eval_cwd_" + std::to_string(::getpid()) + ".off");
  fs::copy_file(t.allowed / "quad.off", here, fs::copy_options::overwrite_existing);
  EXPECT_EQ(eval_line(mesh_request(here.filename().string()).dump())["count"], 1);
  fs::remove(here);
}

// --- V(P, Q) on closed triangles, against an independent rational reference ---

using Q3 = std::array<mpq_class, 3>;
Q3 sub(const Q3& a, const Q3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Q3 crs(const Q3& a, const Q3& b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
mpq_class dt(const Q3& a, const Q3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// Does the open segment (p, q) meet the closed triangle (a, b, c)? Cramer's rule for
// p + s (q - p) = a + u (b - a) + v (c - a) when the segment is not parallel to the plane;
// otherwise, in the plane, the interval of s where the point is inside all three edges.
bool reference_meets(const Q3& p, const Q3& q, const Q3& a, const Q3& b, const Q3& c) {
  const Q3 d = sub(q, p), e1 = sub(b, a), e2 = sub(c, a), n = crs(e1, e2);
  const mpq_class det = -dt(d, n);  // det[e1, e2, -d]
  const Q3 r = sub(p, a);
  if (det != 0) {
    const mpq_class s = dt(r, n) / det;  // det[e1, e2, r] / det
    const mpq_class u = dt(crs(r, e2), Q3{-d[0], -d[1], -d[2]}) / det, v = dt(crs(e1, r), Q3{-d[0], -d[1], -d[2]}) / det;
    return s > 0 && s < 1 && u >= 0 && v >= 0 && u + v <= 1;
  }
  if (dt(r, n) != 0) return false;  // parallel to the plane, off it
  mpq_class lo = 0, hi = 1;         // s in [lo, hi], then open (0, 1)
  const Q3 v3[3] = {a, b, c};
  for (int i = 0; i < 3; ++i) {
    // Inside edge i: dot(n, (v[i+1] - v[i]) x (x - v[i])) >= 0, affine in s: f0 + s (f1 - f0).
    const Q3 e = sub(v3[(i + 1) % 3], v3[i]);
    const mpq_class f0 = dt(n, crs(e, sub(p, v3[i]))), f1 = dt(n, crs(e, sub(q, v3[i])));
    const mpq_class slope = f1 - f0;
    if (slope == 0) {
      if (f0 < 0) return false;
    } else if (slope > 0) {
      lo = std::max(lo, mpq_class(-f0 / slope));
    } else {
      hi = std::min(hi, mpq_class(-f0 / slope));
    }
  }
  return lo <= hi && hi > 0 && lo < 1;
}

TEST(EvalVisible, ClosedTrianglesOccludeAsTheReferenceSaysAndBspAgrees) {
  // Through a lone triangle's vertex, along its edge, through its edge, in its plane.
  const std::string tri = R"("scene":{"triangles":[[[0,0,0],[2,0,0],[0,2,0]]]})";
  for (const char* pq : {R"("p":[0,0,-1],"q":[0,0,1])", R"("p":[1,0,-1],"q":[1,0,1])", R"("p":[-1,0,0],"q":[3,0,0])",
                         R"("p":[-1,-1,0],"q":[3,3,0])", R"("p":[1,-1,0],"q":[1,1,0])", R"("p":[-1,2,0],"q":[1,2,0])"}) {
    for (const char* op : {"visible", "bsp_visible"}) {
      const json a = eval_line(std::string(R"({"op":")") + op + "\"," + tri + "," + pq + "}");
      EXPECT_EQ(a["visible"], false) << op << " " << pq << ": " << a.dump();
    }
  }
  // p = q: both ops answer alike (no segment).
  const std::string same = "," + tri + R"(,"p":[1,1,1],"q":[1,1,1]})";
  EXPECT_EQ(error_code(eval_line(R"({"op":"visible")" + same)), "degenerate");
  EXPECT_EQ(error_code(eval_line(R"({"op":"bsp_visible")" + same)), "degenerate");

  // Random small-grid cases: many through vertices, along edges and in the plane.
  Rng rng(15);
  auto g = [&] { return static_cast<double>(rng.uniform_int(-2, 2)); };
  int occluded = 0;
  for (int i = 0; i < 1500; ++i) {
    std::array<Q3, 5> v;
    json pts = json::array();
    for (auto& x : v) {
      const double c[3] = {g(), g(), g()};
      x = {c[0], c[1], c[2]};
      pts.push_back({c[0], c[1], c[2]});
    }
    if (crs(sub(v[1], v[0]), sub(v[2], v[0])) == Q3{0, 0, 0} || v[3] == v[4]) continue;  // degenerate triangle, empty segment
    const bool want = !reference_meets(v[3], v[4], v[0], v[1], v[2]);
    occluded += !want;
    const json scene = {{"triangles", {{pts[0], pts[1], pts[2]}}}};
    for (const char* op : {"visible", "bsp_visible"})
      for (const char* kernel : {"exact", "cgal-epeck", "filtered"}) {
        const json a = eval_line(json{{"op", op}, {"kernel", kernel}, {"scene", scene}, {"p", pts[3]}, {"q", pts[4]}}.dump());
        ASSERT_EQ(a.value("visible", !want), want) << op << " " << kernel << " " << pts.dump() << ": " << a.dump();
      }
  }
  EXPECT_GT(occluded, 100);
}

// The ops' invariants (what libFuzzer asserts) include: visible and bsp_visible agree
// under the exact kernel. check_invariants aborts on a violation.
TEST(EvalVisible, VisibleAndBspVisibleInvariantsHoldOnGeneratedCases) {
  for (const char* name : {"visible", "bsp_visible"}) {
    const Op& op = find_op(name);
    std::vector<double> c(op.case_size());
    for (std::size_t f = 0; f < op.families().size(); ++f) {
      Rng rng(100 + f);
      for (int i = 0; i < 12; ++i) {
        op.generate(f, rng, c.data());
        op.check_invariants(c.data());
      }
    }
  }
}

}  // namespace
}  // namespace sightline
