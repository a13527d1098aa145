// fuzz/engine/eval.cpp: every op answers, every bad line gets a typed error, nothing throws.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <sstream>

#include <sightline/fuzz/engine/eval.hpp>
#include <sightline/fuzz/engine/kernel_spec.hpp>
#include <sightline/fuzz/engine/op.hpp>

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
