// fuzz/ops/raster_ops.cpp, the occlusion_query op: requests and their errors, the exact
// oracle (fuzz/occlusion_oracle.hpp) on cases whose answer is known by hand, and the
// campaign (hzb never false-culls under exact kernels and culls every unbroken occluder;
// Godot's coarse buffer false-culls through sub-pixel gaps; the judge on eval answers gives
// the campaign's tags). The algorithm against the oracle is tests/geom/depth/hzb_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <sightline/fuzz/engine/eval.hpp>
#include <sightline/fuzz/engine/kernel_spec.hpp>
#include <sightline/fuzz/engine/op.hpp>
#include <sightline/fuzz/rng.hpp>

namespace sightline {
namespace {

using nlohmann::json;

json eval(const json& request) { return eval_line(request.dump()); }
std::string code_of(const json& a) { return a.at("ok").get<bool>() ? "" : a.at("error").at("code").get<std::string>(); }

json example(const std::string& method, int resolution) {
  json r = find_op("occlusion_query").example_request();
  r["op"] = "occlusion_query";
  r["method"] = method;
  r["resolution"] = resolution;
  return r;
}

TEST(OcclusionQueryOp, TheExamplesGapShowsTheBoxAtFullResolutionOnly) {
  // Occluders at distance 4 leave a gap of 0.02 (screen units) around column 4's centres
  // (x = 1/8 in an 8-pixel row); the box behind is seen through it.
  const json h = eval(example("hzb", 1));
  ASSERT_TRUE(h.at("ok").get<bool>()) << h.dump();
  EXPECT_TRUE(h.at("visible").get<bool>());
  EXPECT_GT(h.at("samples").get<int>(), 0);
  const json r1 = eval(example("raycast-buffer", 1));
  EXPECT_TRUE(r1.at("visible").get<bool>()) << r1.dump();
  const json r2 = eval(example("raycast-buffer", 2));
  EXPECT_FALSE(r2.at("visible").get<bool>()) << "a 4 x 4 buffer has no centre in the gap: " << r2.dump();
  // Closing the gap hides the box: hzb culls it.
  json closed = example("hzb", 1);
  closed["occluders"]["polygons"][2][0][0] = closed["occluders"]["polygons"][0][1][0];
  closed["occluders"]["polygons"][3][0][0] = closed["occluders"]["polygons"][0][1][0];
  closed["occluders"]["polygons"][3][2][0] = closed["occluders"]["polygons"][0][1][0];
  const json c = eval(closed);
  ASSERT_TRUE(c.at("ok").get<bool>()) << c.dump();
  EXPECT_FALSE(c.at("visible").get<bool>()) << closed.dump();
  // The object may be a scene, and the request's defaults are echoed.
  json mesh = example("hzb", 1);
  mesh["object"] = {{"polygons", {{{-2, -2, -10}, {2, -2, -10}, {0, 2, -10}}}}};
  const json m = eval(mesh);
  ASSERT_TRUE(m.at("ok").get<bool>()) << m.dump();
  EXPECT_TRUE(m.at("visible").get<bool>());
  json defaults = example("hzb", 1);
  defaults.erase("resolution");
  defaults.erase("method");
  const json d = eval(defaults);
  EXPECT_EQ(d.at("params").at("method"), "hzb");
  EXPECT_EQ(d.at("params").at("resolution"), 1);
}

TEST(OcclusionQueryOp, BadRequestsAreTypedErrors) {
  json r = example("hzb", 2);
  EXPECT_EQ(code_of(eval(r)), "bad_argument") << "hzb reads the full-resolution buffer";
  r = example("raycast-buffer", 0);
  EXPECT_EQ(code_of(eval(r)), "bad_argument");
  r = example("zbuffer", 1);
  EXPECT_EQ(code_of(eval(r)), "bad_argument");
  r = example("hzb", 1);
  r["object"] = {{"min", {1, 0, -10}}, {"max", {0, 1, -9}}};
  EXPECT_EQ(code_of(eval(r)), "bad_argument") << "min exceeds max";
  r = example("hzb", 1);
  r["object"] = {{"min", {0, 0, -10}}, {"max", {1, 1, -9}}, {"maxx", 1}};
  EXPECT_EQ(code_of(eval(r)), "bad_argument") << "unknown key";
  r = example("hzb", 1);
  r["far"] = 1;
  EXPECT_EQ(code_of(eval(r)), "bad_argument") << "far must exceed near";
  r = example("hzb", 1);
  r["near"] = 0;
  EXPECT_EQ(code_of(eval(r)), "bad_argument");
  r = example("hzb", 1);
  r.erase("occluders");
  EXPECT_EQ(code_of(eval(r)), "bad_argument");
  r = example("hzb", 1);
  r["size"] = {4096, 4};
  EXPECT_EQ(code_of(eval(r)), "limit_exceeded");
}

TEST(OcclusionQueryOp, TheOracleAnswersKnownCases) {
  const Op& op = find_op("occlusion_query");
  Rng rng(1);
  std::vector<double> c(op.case_size());
  // A generated unbroken-occluder case is hidden by the oracle; the judge of a kept object
  // there is missed-cull, of a culled visible one false-cull.
  op.generate(3, rng, c.data());  // hzb/unbroken-occluder
  const json hidden = op.reference_answer(c.data());
  EXPECT_FALSE(hidden.at("visible").get<bool>()) << hidden.dump();
  EXPECT_EQ(hidden.at("samples"), 0);
  const auto tags = op.tags();
  const auto bit = [&](const std::string& t) { return 1u << (std::find(tags.begin(), tags.end(), t) - tags.begin()); };
  EXPECT_EQ(op.judge_answer(c.data(), json{{"ok", true}, {"visible", true}, {"samples", 3}}, hidden), bit("missed-cull"));
  EXPECT_EQ(op.judge_answer(c.data(), json{{"ok", true}, {"visible", false}, {"samples", 3}}, hidden), 0u);
  const json seen = {{"ok", true}, {"visible", true}, {"samples", 2}};
  EXPECT_EQ(op.judge_answer(c.data(), json{{"ok", true}, {"visible", false}, {"samples", 1}}, seen), bit("false-cull"));
}

// Per family and method, over generated cases: the exact kernel's tags.
TEST(OcclusionQueryOp, HzbNeverFalseCullsUnderExactKernelsAndCullsUnbrokenOccluders) {
  const Op& op = find_op("occlusion_query");
  const auto tags = op.tags();
  const std::size_t false_cull = static_cast<std::size_t>(std::find(tags.begin(), tags.end(), "false-cull") - tags.begin());
  const std::size_t missed = static_cast<std::size_t>(std::find(tags.begin(), tags.end(), "missed-cull") - tags.begin());
  ASSERT_LT(false_cull, tags.size());
  ASSERT_LT(missed, tags.size());
  Rng rng(7);
  std::vector<double> c(op.case_size());
  std::size_t raycast_false_culls = 0, hzb_cases = 0, unbroken_hzb = 0, hzb_culls = 0;
  for (int i = 0; i < 320; ++i) {
    const std::size_t family = static_cast<std::size_t>(i) % op.families().size();
    op.generate(family, rng, c.data());
    std::uint32_t mask = 0;
    op.differential(parse_kernel("exact"), c.data(), 1, &mask);
    ASSERT_EQ(op.check_invariants(c.data()) >= 0, true);
    const bool hzb = c[12] == 0;
    const json exact = op.reference_answer(c.data());
    if (hzb) {
      ++hzb_cases;
      EXPECT_EQ(mask & (1u << false_cull), 0u) << op.case_request(c.data()).dump();
      hzb_culls += !exact.at("visible").get<bool>() && (mask & (1u << missed)) == 0;
      if (op.families()[family] == "hzb/unbroken-occluder") {
        ++unbroken_hzb;
        EXPECT_EQ(mask, 0u) << "hzb must cull what an unbroken occluder hides: " << op.case_request(c.data()).dump();
      }
    } else if (op.families()[family] == "raycast-buffer/sub-pixel-gap") {
      raycast_false_culls += (mask & (1u << false_cull)) != 0;
    }
  }
  EXPECT_GT(hzb_cases, 60u);
  EXPECT_GT(unbroken_hzb, 10u);
  EXPECT_GT(hzb_culls, 30u) << "hzb culls hidden objects, it does not answer visible always";
  EXPECT_GT(raycast_false_culls, 0u) << "the coarse buffer false-culls through sub-pixel gaps";
}

// Under `filtered`, hzb's coverage is certified (geom/depth/certified_coverage.hpp) and its
// distances exact: no tag on any hzb family, where double's rounded coverage false-culls
// grazing silhouettes.
TEST(OcclusionQueryOp, HzbUnderFilteredIsTaggedNowhereAndDoubleIsMeasured) {
  const Op& op = find_op("occlusion_query");
  Rng rng(23);
  std::vector<double> c(op.case_size());
  std::size_t filtered_cases = 0, double_tagged = 0;
  for (int i = 0; i < 800; ++i) {
    const std::size_t family = static_cast<std::size_t>(i) % op.families().size();
    if (op.families()[family].rfind("hzb/", 0) != 0) continue;
    op.generate(family, rng, c.data());
    std::uint32_t mask = 0;
    op.differential(parse_kernel("filtered"), c.data(), 1, &mask);
    EXPECT_EQ(mask, 0u) << op.case_request(c.data()).dump();
    ++filtered_cases;
    mask = 0;
    op.differential(parse_kernel("double"), c.data(), 1, &mask);
    double_tagged += mask != 0;
  }
  EXPECT_GE(filtered_cases, 400u);
  EXPECT_GT(double_tagged, 0u) << "not vacuous: the same cases tag double";
}

// The seed corpus (fuzz/corpus/occlusion_query, the libFuzzer target's floats) holds valid
// cases: the oracle answers each, and the invariant (hzb under the exact kernel never
// false-culls) holds; the file names say which answer each seed was written for.
TEST(OcclusionQueryOp, TheSeedCorpusHoldsValidCases) {
  const Op& op = find_op("occlusion_query");
  std::size_t seeds = 0;
  for (const auto& entry : std::filesystem::directory_iterator(SIGHTLINE_SOURCE_DIR "/fuzz/corpus/occlusion_query")) {
    std::ifstream in(entry.path(), std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_EQ(bytes.size(), 4 * op.case_size()) << entry.path();
    std::vector<double> c(op.case_size());
    for (std::size_t i = 0; i < c.size(); ++i) {
      float f;
      std::memcpy(&f, bytes.data() + 4 * i, 4);
      c[i] = f;
    }
    const json exact = op.reference_answer(c.data());
    ASSERT_TRUE(exact.contains("visible")) << entry.path() << ": " << exact.dump();
    EXPECT_GE(op.check_invariants(c.data()), 0);
    const std::string name = entry.path().filename().string();
    std::uint32_t mask = 0;
    op.differential(parse_kernel("exact"), c.data(), 1, &mask);
    const auto tags = op.tags();
    for (std::size_t t = 0; t < tags.size(); ++t)
      EXPECT_EQ((mask >> t) & 1u, name.find(tags[t]) != std::string::npos ? 1u : 0u) << name << " " << tags[t];
    ++seeds;
  }
  EXPECT_GE(seeds, 8u);
}

// libFuzzer's bytes make cases that no generator makes (the method field 0.5, a count out
// of range): check_invariants takes them without throwing, as the target requires (the CI
// fuzz stage found the invariant letting the case's Error escape).
TEST(OcclusionQueryOp, InvariantsTakeCasesThatNoGeneratorMakes) {
  const Op& op = find_op("occlusion_query");
  std::vector<double> c(op.case_size());
  Rng rng(5);
  op.generate(0, rng, c.data());
  for (const std::size_t field : {std::size_t(12), std::size_t(13), std::size_t(14), std::size_t(15)}) {
    std::vector<double> bad = c;
    bad[field] = 0.5;  // not an index
    EXPECT_NO_THROW(op.check_invariants(bad.data())) << "field " << field;
    bad[field] = 1e6;  // out of range
    EXPECT_NO_THROW(op.check_invariants(bad.data())) << "field " << field;
  }
}

TEST(OcclusionQueryOp, JudgingEvalAnswersGivesTheCampaignsTags) {
  const Op& op = find_op("occlusion_query");
  Rng rng(4);
  std::vector<double> c(op.case_size());
  std::size_t tagged = 0;
  for (int i = 0; i < 48; ++i) {
    const std::size_t family = static_cast<std::size_t>(i) % op.families().size();
    op.generate(family, rng, c.data());
    for (const char* kernel : {"float", "exact"}) {
      json req = op.case_request(c.data());
      req["op"] = "occlusion_query";
      req["kernel"] = kernel;
      const json answer = eval(req);
      ASSERT_TRUE(answer.at("ok").get<bool>()) << answer.dump();
      std::uint32_t mask = 0;
      op.differential(parse_kernel(kernel), c.data(), 1, &mask);
      EXPECT_EQ(op.judge_answer(c.data(), answer, op.reference_answer(c.data())), mask) << req.dump();
      tagged += mask != 0;
    }
  }
  EXPECT_GT(tagged, 0u);
}

}  // namespace
}  // namespace sightline
