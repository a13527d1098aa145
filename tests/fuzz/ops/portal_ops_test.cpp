// fuzz/ops/portal_ops.cpp: eval's `sectors` and `pvs` on the documented example (two rooms
// and a window, counts worked out by hand), typed errors for bad requests, the seed corpus
// replays with no tag under the exact kernel, and seeded campaigns of every kernel on every
// family: the exact and filtered kernels never miss a visible room (judged by the sampled
// oracle, not by the exact kernel), float and double measured.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <sightline/fuzz/engine/eval.hpp>
#include <sightline/fuzz/engine/op.hpp>
#include <sightline/fuzz/rng.hpp>
#include <sightline/fuzz/tags.hpp>

namespace {

using namespace sightline;
using nlohmann::json;

json eval(json req) { return eval_line(req.dump()); }

json with_op(const char* op, json req) {
  req["op"] = op;
  return req;
}

TEST(PortalOps, SectorsOfTwoRoomsAndAWindow) {
  const Op& op = find_op("sectors");
  const json a = eval(with_op("sectors", op.example_request()));
  ASSERT_TRUE(a.value("ok", false)) << a.dump();
  EXPECT_EQ(a["sectors"], 2);
  EXPECT_EQ(a["portals"], 1);
  EXPECT_EQ(a["adjacency"], json::parse("[[0, 1]]"));
  EXPECT_EQ(a["portal_areas"][0], 1.0);
  EXPECT_EQ(a["sector_faces"], json::parse("[6, 6]"));
}

TEST(PortalOps, PvsOfTwoRoomsAndAWindow) {
  json req = with_op("pvs", find_op("pvs").example_request());
  req["targets"] = json::parse("[[6, 2, 1.5], [1, 1, 1]]");
  const json a = eval(req);
  ASSERT_TRUE(a.value("ok", false)) << a.dump();
  EXPECT_EQ(a["sectors"], json::parse("[0, 1]"));
  EXPECT_EQ(a["potentially_visible"], json::parse("[true, true]"));
  // Without the window the far room is not visible.
  json solid = req;
  solid["scene"]["polygons"] = json::parse("[[[4, 0, 0], [4, 4, 0], [4, 4, 3], [4, 0, 3]]]");
  const json b = eval(solid);
  ASSERT_TRUE(b.value("ok", false)) << b.dump();
  EXPECT_EQ(b["potentially_visible"], json::parse("[false, true]"));
  EXPECT_EQ(b["sectors"].size(), 1u);
}

// A viewer on the window's plane inside the window belongs to both rooms: the union of
// their sets. "sector" names a source sector directly.
TEST(PortalOps, PointOnAPortalAndSectorByIndex) {
  json req = with_op("pvs", find_op("pvs").example_request());
  req["point"] = json::parse("[4, 2, 1.5]");
  req["targets"] = json::parse("[[1, 1, 1], [7, 3, 2]]");
  const json a = eval(req);
  ASSERT_TRUE(a.value("ok", false)) << a.dump();
  EXPECT_EQ(a["sectors"], json::parse("[0, 1]"));
  json solid = req;
  solid["scene"]["polygons"] = json::parse("[[[4, 0, 0], [4, 4, 0], [4, 4, 3], [4, 0, 3]]]");
  const json b = eval(solid);  // on the wall itself: both sides touch the point
  ASSERT_TRUE(b.value("ok", false)) << b.dump();
  EXPECT_EQ(b["potentially_visible"], json::parse("[true, true]"));
  solid.erase("point");
  solid["sector"] = 0;
  const json c = eval(solid);
  ASSERT_TRUE(c.value("ok", false)) << c.dump();
  EXPECT_EQ(c["sectors"], json::parse("[0]"));
  EXPECT_NE(c["potentially_visible"][0], c["potentially_visible"][1]);
}

TEST(PortalOps, BadRequestsAreTypedErrors) {
  const json base = with_op("pvs", find_op("pvs").example_request());
  auto error_of = [](const json& req) {
    const json a = eval(req);
    return a.contains("error") ? a["error"]["code"].get<std::string>() : std::string("none");
  };
  json both = base;
  both["sector"] = 0;
  EXPECT_EQ(error_of(both), "bad_argument");
  json outside = base;
  outside["targets"] = json::parse("[[60, 2, 1.5]]");
  EXPECT_EQ(error_of(outside), "bad_argument");
  json no_sector = base;
  no_sector.erase("point");
  no_sector["sector"] = 7;
  EXPECT_EQ(error_of(no_sector), "bad_argument");
  json flat = with_op("sectors", find_op("sectors").example_request());
  flat["bounds"] = json::parse("[[0, 0, 0], [8, 0, 3]]");
  EXPECT_EQ(error_of(flat), "degenerate");
  json empty = with_op("sectors", json{{"scene", {{"polygons", json::array()}}}});
  EXPECT_EQ(error_of(empty), "bad_argument");
}

std::vector<double> read_case(const std::string& path, std::size_t n) {
  std::ifstream in(path, std::ios::binary);
  std::vector<float> f(n);
  in.read(reinterpret_cast<char*>(f.data()), std::streamsize(n * sizeof(float)));
  EXPECT_TRUE(in.good()) << path;
  return std::vector<double>(f.begin(), f.end());
}

TEST(PortalOps, SeedCorpusReplaysWithoutTags) {
  for (const char* name : {"sectors", "pvs"}) {
    const Op& op = find_op(name);
    for (const char* seed : {"rooms", "corridor", "zigzag", "solid-walls"}) {
      const auto c = read_case(std::string(SIGHTLINE_SOURCE_DIR) + "/fuzz/corpus/" + name + "/" + seed, op.case_size());
      std::uint32_t mask = 1;
      op.differential(KernelSpec{KernelFamily::exact, 0}, c.data(), 1, &mask);
      EXPECT_EQ(mask, 0u) << name << " " << seed;
      const json a = eval(op.case_request(c.data()));
      EXPECT_TRUE(a.value("ok", false)) << name << " " << seed << ": " << a.dump().substr(0, 300);
    }
  }
}

// The judges tag wrong answers: a PVS that leaves out every target misses the rooms the
// sampled segments see (the chapter's grid: the viewer's own room and its neighbours at
// least), and a sector graph with a portal less is wrong-adjacency.
TEST(PortalOps, JudgesTagWrongAnswers) {
  const Op& pvs = find_op("pvs");
  const auto c = read_case(std::string(SIGHTLINE_SOURCE_DIR) + "/fuzz/corpus/pvs/rooms", pvs.case_size());
  const json exact = pvs.reference_answer(c.data());
  json wrong = exact;
  wrong["ok"] = true;
  for (auto& v : wrong["potentially_visible"]) v = false;
  const auto missed = std::uint32_t(1) << 0;  // missed-visible is the first tag
  ASSERT_EQ(pvs.tags()[0], tags::missed_visible.id);
  EXPECT_EQ(pvs.judge_answer(c.data(), wrong, exact) & missed, missed);
  json right = exact;
  right["ok"] = true;
  EXPECT_EQ(pvs.judge_answer(c.data(), right, exact), 0u);
  const Op& sectors = find_op("sectors");
  const json sx = sectors.reference_answer(c.data());
  json fewer = sx;
  fewer["ok"] = true;
  fewer["portals"] = sx["portals"].get<std::size_t>() - 1;
  ASSERT_EQ(sectors.tags()[0], tags::wrong_adjacency.id);
  EXPECT_EQ(sectors.judge_answer(c.data(), fewer, sx) & 1u, 1u);
  json same = sx;
  same["ok"] = true;
  EXPECT_EQ(sectors.judge_answer(c.data(), same, sx), 0u);
}

// Seeded campaigns: exact and filtered never tagged; float and double counted (printed).
TEST(PortalOps, CampaignsPerKernel) {
  for (const char* name : {"sectors", "pvs"}) {
    const Op& op = find_op(name);
    for (const KernelSpec kernel : {KernelSpec{KernelFamily::exact, 0}, KernelSpec{KernelFamily::filtered, 0}, KernelSpec{KernelFamily::double_, 0},
                                    KernelSpec{KernelFamily::float_, 0}}) {
      std::size_t tagged = 0, cases = 0;
      for (std::size_t family = 0; family < op.families().size(); ++family)
        for (std::uint64_t seed = 0; seed < 6; ++seed) {
          Rng rng(seed * 7 + family);
          std::vector<double> c(op.case_size());
          op.generate(family, rng, c.data());
          std::uint32_t mask = 0;
          op.differential(kernel, c.data(), 1, &mask);
          ++cases;
          tagged += mask != 0;
          if (kernel.family == KernelFamily::exact || kernel.family == KernelFamily::filtered)
            EXPECT_EQ(mask, 0u) << name << " " << kernel.name() << " family " << family << " seed " << seed << ": "
                                << op.case_request(c.data()).dump().substr(0, 200);
        }
      std::printf("%s %s: %zu of %zu cases tagged\n", name, kernel.name().c_str(), tagged, cases);
    }
  }
}

}  // namespace
