// fuzz/ops/raster_ops.cpp: the raster op through eval (requests, errors, the depth format's
// ties) and its campaign (filtered and exact never gap or double-cover; the judge on eval
// answers gives the campaign's tags). Pixel-level exactness against an independent ray
// reference is tests/geom/depth/raster_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include <sightline/fuzz/engine/campaign.hpp>
#include <sightline/fuzz/engine/eval.hpp>
#include <sightline/fuzz/engine/kernel_spec.hpp>
#include <sightline/fuzz/engine/op.hpp>
#include <sightline/fuzz/rng.hpp>

namespace sightline {
namespace {

using nlohmann::json;

json eval(const json& request) { return eval_line(request.dump()); }
std::string code_of(const json& a) { return a.at("ok").get<bool>() ? "" : a.at("error").at("code").get<std::string>(); }

// Two triangles that cover a 4 x 4 picture, the farther one (500.001) drawn first and the
// nearer (500) second, seen from the origin down -z.
json pair_request(const std::string& format) {
  auto tri = [](double d) { return json::array({{-4 * d, -4 * d, -d}, {4 * d, -4 * d, -d}, {0, 5 * d, -d}}); };
  return {{"op", "raster"},     {"scene", {{"polygons", {tri(500.001), tri(500)}}}}, {"eye", {0, 0, 0}}, {"target", {0, 0, -1}},
          {"fov", 90},          {"near", 1},
          {"far", 1000},        {"size", {4, 4}},
          {"encoding", "hyperbolic"}, {"format", format}};
}

TEST(RasterOp, TheFormatDecidesTiesAndTheEarlierTriangleKeepsATie) {
  // unorm16 stores both distances as one code (its step near 500 with n = 1, f = 1000 is
  // about 3.8): a tie, which the earlier (farther) triangle keeps. The exact format resolves.
  const json tied = eval(pair_request("unorm16"));
  ASSERT_TRUE(tied.at("ok").get<bool>()) << tied.dump();
  EXPECT_EQ(tied.at("ids"), json(std::vector<int>(16, 0))) << tied.dump();
  EXPECT_EQ(tied.at("coverage"), json(std::vector<int>(16, 2)));
  const json exact = eval(pair_request("exact"));
  EXPECT_EQ(exact.at("ids"), json(std::vector<int>(16, 1))) << exact.dump();
  // Defaults are echoed.
  EXPECT_EQ(exact.at("params").at("up"), json::array({0, 1, 0}));
  EXPECT_EQ(exact.at("params").at("compute"), "exact");
}

TEST(RasterOp, BadRequestsAreTypedErrors) {
  json r = pair_request("exact");
  r["fov"] = 180;
  EXPECT_EQ(code_of(eval(r)), "bad_argument");
  r = pair_request("exact");
  r["size"] = {2000, 4};
  EXPECT_EQ(code_of(eval(r)), "limit_exceeded");
  r = pair_request("exact");
  r["size"] = {0, 4};
  EXPECT_EQ(code_of(eval(r)), "bad_argument");
  r = pair_request("exact");
  r["target"] = {0, 0, 0};
  EXPECT_EQ(code_of(eval(r)), "degenerate");
  r = pair_request("exact");
  r["eye"] = {"1/3", 0, 0};
  EXPECT_EQ(code_of(eval(r)), "bad_argument") << "camera coordinates must be doubles";
  r = pair_request("exact");
  r["scene"]["polygons"][0] = json::array({{0, 0, -1}, {1, 0, -1}, {1, 1, -1}, {0, 1, -1}});
  EXPECT_EQ(code_of(eval(r)), "bad_argument") << "raster takes triangles";
  r = pair_request("exact");
  r["sise"] = {4, 4};
  EXPECT_EQ(code_of(eval(r)), "bad_argument");
  r = pair_request("exact");
  r["format"] = "unorm24";
  r["encoding"] = "w";
  EXPECT_EQ(code_of(eval(r)), "bad_argument") << "w does not fit a unorm format";
}

std::size_t tag_index(const CampaignResult& r, const std::string& tag) {
  return static_cast<std::size_t>(std::find(r.tag_names.begin(), r.tag_names.end(), tag) - r.tag_names.begin());
}

TEST(RasterOp, FilteredAndExactNeverGapOrDoubleCover) {
  CampaignConfig c;
  c.op = &find_op("raster");
  c.kernels = parse_kernel_list("double,filtered,exact");
  c.cases = 150;
  c.seed = 9;
  c.shrink = false;
  const CampaignResult r = run_campaign(c);
  const std::size_t gap = tag_index(r, "pixel-gap"), dbl = tag_index(r, "double-cover"), wrong = tag_index(r, "wrong-visible-pixel");
  ASSERT_LT(gap, r.tag_names.size());
  ASSERT_LT(dbl, r.tag_names.size());
  for (std::size_t k : {std::size_t(1), std::size_t(2)}) {
    EXPECT_EQ(r.tag_total(k, gap), 0u) << r.kernel_names[k];
    EXPECT_EQ(r.tag_total(k, dbl), 0u) << r.kernel_names[k];
  }
  for (std::size_t t = 0; t < r.tag_names.size(); ++t) EXPECT_EQ(r.tag_total(2, t), 0u) << "exact: " << r.tag_names[t];
  // The families do reach the shared-edge decisions: the double rasterizer shows the image
  // moving (measured, and a sign that the campaign exercises what it is meant to).
  EXPECT_GT(r.tag_total(0, wrong), 0u);
}

TEST(RasterOp, JudgingEvalAnswersGivesTheCampaignsTags) {
  const Op& op = find_op("raster");
  Rng rng(4);
  std::vector<double> c(op.case_size());
  std::size_t tagged = 0;
  for (int i = 0; i < 30; ++i) {
    const std::size_t family = static_cast<std::size_t>(i) % op.families().size();
    op.generate(family, rng, c.data());
    json req = op.case_request(c.data());
    req["kernel"] = "double";
    const json answer = eval(req);
    ASSERT_TRUE(answer.at("ok").get<bool>()) << answer.dump();
    std::uint32_t mask = 0;
    op.differential(parse_kernel("double"), c.data(), 1, &mask);
    EXPECT_EQ(op.judge_answer(c.data(), answer, op.reference_answer(c.data())), mask) << req.dump();
    tagged += mask != 0;
  }
  EXPECT_GT(tagged, 0u);
}

}  // namespace
}  // namespace sightline
