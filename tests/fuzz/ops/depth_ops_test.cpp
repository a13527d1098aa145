// fuzz/ops/depth_ops.cpp: depth_encode, depth_resolve, depth_precision through eval, with
// hand-derived expectations (see tests/geom/depth/encoding_test.cpp for the binary32 steps).
#include <gtest/gtest.h>

#include <cmath>

#include <sightline/fuzz/engine/campaign.hpp>
#include <sightline/fuzz/engine/eval.hpp>
#include <sightline/fuzz/ops/depth_ops.hpp>

namespace sightline {
namespace {

using nlohmann::json;

json eval(const json& request) { return eval_line(request.dump()); }

std::string code_of(const json& a) { return a.at("ok").get<bool>() ? "" : a.at("error").at("code").get<std::string>(); }

TEST(DepthEncode, ExactAndBinary32Values) {
  // Exercise 36.4: 101/11 stores 9/10 exactly; in unorm24 9/10 * (2^24 - 1) is a tie, to even.
  json a = eval({{"op", "depth_encode"}, {"encoding", "hyperbolic"}, {"format", "exact"}, {"near", 1}, {"far", 101}, {"depth", "101/11"}});
  EXPECT_EQ(a.at("value"), "9/10") << a.dump();
  EXPECT_FALSE(a.contains("code"));
  a = eval({{"op", "depth_encode"}, {"encoding", "hyperbolic"}, {"format", "exact"}, {"near", "1/10"}, {"far", 101}, {"depth", "1010/1019"}});
  EXPECT_EQ(a.at("value"), "9/10");
  a = eval({{"op", "depth_encode"}, {"encoding", "hyperbolic"}, {"format", "unorm24"}, {"near", 1}, {"far", 101}, {"depth", "101/11"}});
  EXPECT_EQ(a.at("code"), 15099494u) << a.dump();
  EXPECT_EQ(a.at("value"), "15099494/16777215");
  // n = 1/10, f = 1000, D = 500: exact then rounded 0x3f7ff972; the binary32 pipeline 0x3f7ff973;
  // in unorm24 16775537 against 16775538.
  json r = {{"op", "depth_encode"}, {"encoding", "hyperbolic"}, {"format", "float32"}, {"near", "1/10"}, {"far", 1000}, {"depth", 500}};
  EXPECT_EQ(eval(r).at("code"), 0x3f7ff972u);
  r["compute"] = "float32";
  EXPECT_EQ(eval(r).at("code"), 0x3f7ff973u);
  r["format"] = "unorm24";
  EXPECT_EQ(eval(r).at("code"), 16775538u);
  r["compute"] = "exact";
  EXPECT_EQ(eval(r).at("code"), 16775537u);
  // A float value is answered as a JSON number, and the kernel picks the default path.
  r.erase("compute");
  r["format"] = "float32";
  r["kernel"] = "float";
  const json f = eval(r);
  EXPECT_EQ(f.at("code"), 0x3f7ff973u);
  EXPECT_TRUE(f.at("value").is_number());
  EXPECT_EQ(f.at("params").at("compute"), "float32");
}

TEST(DepthResolve, TheTestSuitsTheEncodingAndTiesAreTies) {
  json r = {{"op", "depth_resolve"}, {"encoding", "hyperbolic"}, {"format", "unorm16"}, {"compute", "exact"},
            {"near", "1/10"},        {"far", 1000},               {"a", 500},              {"b", 500.5}};
  // unorm16 codes: 500 -> 65528, 500.5 -> 65528 (tie), 520 -> 65529.
  EXPECT_EQ(eval(r).at("nearer"), "tie");
  r["b"] = 520;
  EXPECT_EQ(eval(r).at("nearer"), "a");
  r["a"] = 520, r["b"] = 500;
  EXPECT_EQ(eval(r).at("nearer"), "b");
  // reversed float32 resolves 500 from 500.5 (0x38d1bc76 against 0x38d1512f) with `greater`.
  r = {{"op", "depth_resolve"}, {"encoding", "reversed"}, {"format", "float32"}, {"near", "1/10"}, {"far", 1000}, {"a", 500}, {"b", 500.5}};
  EXPECT_EQ(eval(r).at("nearer"), "a");
  r["a"] = 500.5, r["b"] = 500;
  EXPECT_EQ(eval(r).at("nearer"), "b");
  for (const char* e : {"linear-complementary", "reversed-infinite", "hyperbolic", "linear", "w", "hyperbolic-infinite"}) {
    json x = {{"op", "depth_resolve"}, {"encoding", e}, {"format", "float64"}, {"near", 1}, {"a", 3}, {"b", 2}};
    if (std::string(e).find("infinite") == std::string::npos) x["far"] = 10;
    EXPECT_EQ(eval(x).at("nearer"), "b") << e << " " << eval(x).dump();
  }
}

TEST(DepthPrecision, ExactStepsAreTheCellEdges) {
  // hyperbolic unorm16, n = 1, f = 101, at D = 1: code 0, whose cell ends at 1/(2 * 65535);
  // the distance mapping there is 101 / (101 - 50/65535), so the step is 50/6618985 = 10/1323797.
  json r = {{"op", "depth_precision"}, {"encoding", "hyperbolic"}, {"format", "unorm16"}, {"near", 1}, {"far", 101}, {"depth", 1}};
  EXPECT_EQ(eval(r).at("step"), "10/1323797") << eval(r).dump();
  // reversed: code 65535 at D = 1, its lower edge 65534.5/65535; the same step by symmetry.
  r["encoding"] = "reversed";
  EXPECT_EQ(eval(r).at("step"), "10/1323797");
  // The exact format resolves every separation; at the far plane nothing farther is in range.
  r["format"] = "exact";
  EXPECT_EQ(eval(r).at("step"), 0);
  r["format"] = "unorm16";
  r["depth"] = 101;
  EXPECT_TRUE(eval(r).at("step").is_null()) << eval(r).dump();
}

TEST(DepthPrecision, RoundedStepsSeparateStoredValues) {
  // Whatever the path, just past depth + step is stored differently from depth, and depth + step/2 is not.
  for (const char* compute : {"exact", "float32", "double"})
    for (const char* format : {"unorm16", "unorm24", "float16", "float32"})
      for (const char* encoding : {"hyperbolic", "reversed", "hyperbolic-signed", "linear"})
        for (const double d : {0.75, 3.0, 40.0}) {
          SCOPED_TRACE(std::string(compute) + " " + format + " " + encoding + " " + std::to_string(d));
          json r = {{"op", "depth_precision"}, {"encoding", encoding}, {"format", format}, {"compute", compute},
                    {"near", 0.5},             {"far", 50},           {"depth", d}};
          const json a = eval(r);
          ASSERT_TRUE(a.at("ok").get<bool>()) << a.dump();
          if (a.at("step").is_null()) continue;
          mpq_class step(a.at("step").is_string() ? a.at("step").get<std::string>() : "0");
          if (a.at("step").is_number()) step = a.at("step").get<double>();
          ASSERT_GT(step, 0);
          json e = {{"op", "depth_encode"}, {"encoding", encoding}, {"format", format}, {"compute", compute},
                    {"near", 0.5},          {"far", 50},           {"depth", d}};
          const json here = eval(e).at("code");
          // Just past the edge (the edge itself may round back, ties to even). For the rounded
          // paths the step ends half-way to the first representable distance stored
          // differently: that distance itself, not the reals beyond it (the rounded window
          // depth is not monotone there).
          const mpq_class edge = mpq_class(d) + step;
          mpq_class past = edge + step / mpq_class(1L << 30);
          if (std::string(compute) == "double") {
            double x = edge.get_d();
            if (mpq_class(x) <= edge) x = std::nextafter(x, INFINITY);
            past = x;
          } else if (std::string(compute) == "float32") {
            float x = static_cast<float>(edge.get_d());
            if (mpq_class(x) <= edge) x = std::nextafter(x, INFINITY);
            past = x;
          }
          e["depth"] = past.get_str();
          EXPECT_NE(eval(e).at("code"), here);
          e["depth"] = mpq_class(mpq_class(d) + step / 2).get_str();
          EXPECT_EQ(eval(e).at("code"), here);
        }
}

TEST(DepthOps, TypedErrorsNameTheProblem) {
  const json base = {{"op", "depth_encode"}, {"encoding", "hyperbolic"}, {"format", "unorm16"}, {"near", 1}, {"far", 10}, {"depth", 2}};
  auto with = [&](const char* key, json v) {
    json r = base;
    if (v.is_null()) r.erase(key);
    else r[key] = v;
    return eval(r);
  };
  json a = with("near", 0);
  EXPECT_EQ(code_of(a), "bad_argument");
  EXPECT_EQ(a.at("error").at("message").get<std::string>().rfind("near:", 0), 0u);
  a = with("far", 1);
  EXPECT_EQ(code_of(a), "bad_argument");
  EXPECT_EQ(a.at("error").at("message").get<std::string>().rfind("far:", 0), 0u);
  a = with("encoding", "reverse-z");
  EXPECT_EQ(code_of(a), "bad_argument");
  EXPECT_NE(a.at("error").at("message").get<std::string>().find("linear-complementary"), std::string::npos);
  a = with("format", "d24s8");
  EXPECT_NE(a.at("error").at("message").get<std::string>().find("unorm24"), std::string::npos);
  EXPECT_EQ(code_of(with("compute", "half")), "bad_argument");
  EXPECT_EQ(code_of(with("depth", "1/2")), "out_of_range");
  EXPECT_EQ(code_of(with("depth", 11)), "out_of_range");
  EXPECT_EQ(code_of(with("far", nullptr)), "bad_argument");
  json inf = base;
  inf["encoding"] = "reversed-infinite";
  EXPECT_EQ(code_of(eval(inf)), "bad_argument") << "far given for an infinite encoding";
  inf.erase("far");
  inf["depth"] = 1000000;
  EXPECT_TRUE(eval(inf).at("ok").get<bool>());
  json w = base;
  w["encoding"] = "w";
  EXPECT_EQ(code_of(eval(w)), "bad_argument");
  w["format"] = "float16";
  w["far"] = 100000, w["depth"] = 70000;
  EXPECT_EQ(code_of(eval(w)), "out_of_range") << "70000 overflows binary16";
  EXPECT_EQ(code_of(with("dpeth", 2)), "bad_argument");
}

TEST(DepthOps, CampaignsFindZFightingInFloat32AndNeverInTheExactFormat) {
  CampaignConfig c;
  c.op = &find_op("depth_resolve");
  c.kernels = parse_kernel_list("float,exact");
  c.cases = 4000;
  c.seed = 3;
  const CampaignResult r = run_campaign(c);
  const auto zf = static_cast<std::size_t>(std::find(r.tag_names.begin(), r.tag_names.end(), "z-fight") - r.tag_names.begin());
  ASSERT_LT(zf, r.tag_names.size());
  EXPECT_GT(r.tag_total(0, zf), 0u);
  EXPECT_GT(r.tag_total(1, zf), 0u) << "storage alone makes near-coplanar surfaces fight";
  // The exact path into the exact format never fights: the libFuzzer invariant.
  std::vector<double> cs(6);
  Rng rng(5);
  for (int i = 0; i < 2000; ++i) {
    c.op->generate(static_cast<std::size_t>(i % 3), rng, cs.data());
    (void)c.op->check_invariants(cs.data());
  }
  // A case no generator made (an index naming nothing) replays as a request eval refuses.
  const double bad[6] = {9.5, -1, 1, 2, 1.5, 1.5};
  std::uint32_t mask = 7;
  c.op->differential(parse_kernel("float"), bad, 1, &mask);
  EXPECT_EQ(mask, 0u);
  // The report's picture of a fighting pair shows both surfaces and the verdicts.
  const double pair[6] = {0, 0, 0.1, 1000, 500, 500.5};
  const std::string svg = c.op->picture(pair, parse_kernel("float"), 320, 120);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("float: tie"), std::string::npos) << svg;
  EXPECT_NE(svg.find("exact: a nearer"), std::string::npos);
  EXPECT_TRUE(c.op->picture(bad, parse_kernel("float"), 320, 120).empty());
  json req = c.op->case_request(bad);
  EXPECT_EQ(code_of(eval(req)), "bad_argument") << req.dump();
}

}  // namespace
}  // namespace sightline
