// fuzz/ops/portal_ops.cpp: eval's `sectors`, `pvs` and `portal_render` on the documented
// example (two rooms and a window, answers worked out by hand), typed errors for bad
// requests, the seed corpus replays with no tag under the exact kernel, and seeded campaigns
// of every kernel on every family: the exact and filtered kernels never miss a visible room
// or wall (judged by the sampled or pixel-ray oracle, not by the exact kernel), float and
// double measured.
#include <gtest/gtest.h>

#include <algorithm>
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

// "method": "stabbing-lines" adds Teller's LP (its tightening is measured in
// tests/geom/portal/pvs_test.cpp): the same sets here, where a line passes the window; an
// unknown method is a bad argument.
TEST(PortalOps, PvsMethodStabbingLines) {
  json req = with_op("pvs", find_op("pvs").example_request());
  req["targets"] = json::parse("[[6, 2, 1.5], [1, 1, 1]]");
  req["method"] = "stabbing-lines";
  const json a = eval(req);
  ASSERT_TRUE(a.value("ok", false)) << a.dump();
  EXPECT_EQ(a["sectors"], json::parse("[0, 1]"));
  EXPECT_EQ(a["potentially_visible"], json::parse("[true, true]"));
  req["method"] = "teller";
  const json b = eval(req);
  EXPECT_EQ(b["error"]["code"], "bad_argument") << b.dump();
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

// Two rooms and a window, the eye in the first looking at the window wall: the four pieces
// of the wall around the window are drawn from the eye's sector, nothing from the room
// behind (it has no wall facing the eye; the bounds are not walls), one portal passed.
// Looking away, nothing is drawn.
TEST(PortalOps, PortalRenderOfTwoRoomsAndAWindow) {
  for (const char* clip : {"polygon", "rectangle"}) {
    json req = with_op("portal_render", find_op("portal_render").example_request());
    req["clip"] = clip;
    const json a = eval(req);
    ASSERT_TRUE(a.value("ok", false)) << a.dump();
    ASSERT_EQ(a["drawn"].size(), 4u) << a.dump();
    for (std::size_t i = 0; i < 4; ++i) {
      EXPECT_EQ(a["drawn"][i]["face"], i);
      EXPECT_EQ(a["drawn"][i]["sector"], a["drawn"][0]["sector"]);
    }
    EXPECT_EQ(a["depth"], 1);
    EXPECT_EQ(a["visits"], 2);
    req["target"] = json::parse("[0, 2, 1.5]");
    const json b = eval(req);
    ASSERT_TRUE(b.value("ok", false)) << b.dump();
    EXPECT_EQ(b["drawn"], json::array());
    EXPECT_EQ(b["depth"], 0);
  }
  // A narrow view through the window: the wall pieces above and below it (faces 2 and 3)
  // only, since the side pieces start 0.5 to the side at 3 units (atan 1/6 < 10 degrees).
  json req = with_op("portal_render", find_op("portal_render").example_request());
  req["fov"] = 40, req["size"] = json::parse("[10, 40]");
  const json c = eval(req);
  ASSERT_TRUE(c.value("ok", false)) << c.dump();
  ASSERT_EQ(c["drawn"].size(), 2u) << c.dump();
  EXPECT_EQ(c["drawn"][0]["face"], 2);
  EXPECT_EQ(c["drawn"][1]["face"], 3);
}

TEST(PortalOps, PortalRenderBadRequestsAreTypedErrors) {
  const json base = with_op("portal_render", find_op("portal_render").example_request());
  auto error_of = [](const json& req) {
    const json a = eval(req);
    return a.contains("error") ? a["error"]["code"].get<std::string>() + ": " + a["error"]["message"].get<std::string>() : std::string("none");
  };
  auto expect = [&](const char* key, const json& value, const char* code, const char* word) {
    json r = base;
    r[key] = value;
    const std::string e = error_of(r);
    EXPECT_EQ(e.substr(0, e.find(':')), code) << key << ": " << e;
    EXPECT_NE(e.find(word), std::string::npos) << key << ": " << e;
  };
  expect("eye", json::parse("[20, 2, 1.5]"), "bad_argument", "eye");
  expect("size", json::parse("[0, 48]"), "bad_argument", "size");
  expect("clip", "circle", "bad_argument", "clip");
  expect("near", 0, "bad_argument", "near");
  expect("target", json::parse("[1, 2, 1.5]"), "degenerate", "eye and the target");
  expect("fov", 180, "bad_argument", "fov");
  json missing = base;
  missing.erase("size");
  EXPECT_EQ(error_of(missing).substr(0, 12), "bad_argument");
}

// A room of four walls in wider bounds, the wall x = 4 a mirror, the viewer facing it: the
// wall behind the viewer (0) is drawn through mirror 1 and not directly; "max_reflections" 0
// makes the mirror opaque. Bad "mirrors" are typed errors naming the entry.
json mirror_room_request() {
  return {{"op", "portal_render"},
          {"scene", {{"polygons", json::parse("[[[0,0,0],[0,4,0],[0,4,3],[0,0,3]],[[4,0,0],[4,4,0],[4,4,3],[4,0,3]],"
                                               "[[0,0,0],[4,0,0],[4,0,3],[0,0,3]],[[0,4,0],[4,4,0],[4,4,3],[0,4,3]]]")}}},
          {"bounds", json::parse("[[-1,-1,0],[5,5,3]]")},
          {"eye", json::parse("[1,2,1.5]")},
          {"target", json::parse("[4,2,1.5]")},
          {"up", json::parse("[0,0,1]")},
          {"fov", 60},
          {"size", json::parse("[32,24]")},
          {"mirrors", json::parse("[1]")}};
}

TEST(PortalOps, PortalRenderWithAMirror) {
  const json a = eval(mirror_room_request());
  ASSERT_TRUE(a.value("ok", false)) << a.dump();
  bool behind_reflected = false, behind_direct = false;
  for (const auto& d : a["drawn"]) {
    if (d["face"] != 0) continue;
    (d["mirrors"] == json::parse("[1]") ? behind_reflected : behind_direct) = true;
    if (d["mirrors"] != json::parse("[1]")) EXPECT_EQ(d["mirrors"], json::array()) << d.dump();
  }
  EXPECT_TRUE(behind_reflected) << a.dump();
  EXPECT_FALSE(behind_direct) << a.dump();
  EXPECT_EQ(a["reflections"], 1);
  EXPECT_EQ(a["params"]["max_reflections"], 4);
  json opaque = mirror_room_request();
  opaque["max_reflections"] = 0;
  const json b = eval(opaque);
  ASSERT_TRUE(b.value("ok", false)) << b.dump();
  EXPECT_EQ(b["reflections"], 0);
  for (const auto& d : b["drawn"]) EXPECT_EQ(d["mirrors"], json::array());
  auto error_of = [](const json& req) {
    const json e = eval(req);
    return e.contains("error") ? e["error"]["code"].get<std::string>() + ": " + e["error"]["message"].get<std::string>() : std::string("none");
  };
  for (const auto& [value, words] : std::vector<std::pair<json, std::string>>{{json::parse("[1, 9]"), "mirrors[1]: wall 9 does not exist"},
                                                                              {json::parse("[1, 1]"), "mirrors[1]: wall 1 is listed twice"},
                                                                              {json::parse("[-1]"), "mirrors[0]"},
                                                                              {json::parse("[0.5]"), "mirrors[0]"},
                                                                              {json(3), "mirrors"}}) {
    json r = mirror_room_request();
    r["mirrors"] = value;
    const std::string e = error_of(r);
    EXPECT_EQ(e.substr(0, 12), "bad_argument") << e;
    EXPECT_NE(e.find(words), std::string::npos) << e;
  }
  json deep = mirror_room_request();
  deep["max_reflections"] = 17;
  EXPECT_EQ(error_of(deep).substr(0, 12), "bad_argument");
}

// `count` cases of portal_render's family `name` (seeds from `first`), each untagged under the
// exact kernel (judged by the pixel-ray oracle, not by portal_render); `each` gets the case
// and the exact answer.
template <class F>
void exact_family_cases(const char* name, std::uint64_t first, std::uint64_t count, F each) {
  const Op& op = find_op("portal_render");
  const auto families = op.families();
  const std::size_t family = std::size_t(std::find(families.begin(), families.end(), name) - families.begin());
  ASSERT_LT(family, families.size()) << name;
  for (std::uint64_t seed = first; seed < first + count; ++seed) {
    Rng rng(seed);
    std::vector<double> c(op.case_size());
    op.generate(family, rng, c.data());
    std::uint32_t mask = 0;
    op.differential(KernelSpec{KernelFamily::exact, 0}, c.data(), 1, &mask);
    EXPECT_EQ(mask, 0u) << name << " seed " << seed << ": " << op.case_request(c.data()).dump().substr(0, 300);
    const json exact = op.reference_answer(c.data());
    ASSERT_FALSE(exact.contains("error")) << exact.dump();
    each(op, c.data(), exact);
  }
}

// The mirrors family: no missed-visible on 40 cases; the judge tags an answer that leaves out
// what is seen through the mirrors.
TEST(PortalOps, MirrorsFamilyExactNeverMissesAndTheJudgeSeesReflections) {
  std::size_t reflected_cases = 0;
  exact_family_cases("mirrors", 500, 40, [&](const Op& op, const double* c, const json& exact) {
    json direct = exact;
    direct["ok"] = true;
    direct["drawn"] = json::array();
    for (const auto& d : exact["drawn"])
      if (d["mirrors"].empty()) direct["drawn"].push_back(d);
    if (direct["drawn"].size() == exact["drawn"].size()) return;
    // Drawn through a mirror: an answer without those entries misses them, unless no pixel
    // centre shows them.
    reflected_cases += (op.judge_answer(c, direct, exact) & 1u) != 0;
  });
  EXPECT_GE(reflected_cases, 20u) << "the judge tags answers without the reflections";
}

// "details": a crate in front of the mirror room's viewer is drawn as {"sector", "detail"},
// directly and through the mirror; the walls are drawn all the same (no depth buffer). A
// detail that leaves the bounds is a typed error naming it. The details family under the
// exact kernel is never tagged, judged by the pixel rays that meet details too.
TEST(PortalOps, PortalRenderWithDetails) {
  json req = mirror_room_request();
  req["details"] = {{"polygons", json::parse("[[[2.5,1.5,1],[2.5,2.5,1],[2.5,2.5,2],[2.5,1.5,2]]]")}};
  const json a = eval(req);
  ASSERT_TRUE(a.value("ok", false)) << a.dump();
  bool direct = false, reflected = false, wall_behind = false;
  for (const auto& d : a["drawn"]) {
    if (d.contains("detail")) {
      EXPECT_FALSE(d.contains("face")) << d.dump();
      EXPECT_EQ(d["detail"], 0);
      (d["mirrors"].empty() ? direct : reflected) = true;
    }
    wall_behind = wall_behind || (d.contains("face") && d["face"] == 0 && d["mirrors"] == json::parse("[1]"));
  }
  EXPECT_TRUE(direct) << a.dump();
  EXPECT_TRUE(reflected) << a.dump();
  EXPECT_TRUE(wall_behind) << "drawn although the crate hides part of it";
  req["details"] = {{"polygons", json::parse("[[[1,1,1],[2,1,1],[2,1,9]]]")}};
  const json b = eval(req);
  ASSERT_TRUE(b.contains("error")) << b.dump();
  EXPECT_EQ(b["error"]["code"], "bad_argument");
  EXPECT_NE(b["error"]["message"].get<std::string>().find("details polygon 0"), std::string::npos) << b.dump();
  std::size_t with_details = 0;
  exact_family_cases("details", 900, 30, [&](const Op&, const double*, const json& exact) {
    for (const auto& d : exact["drawn"]) with_details += d.contains("detail");
  });
  EXPECT_GT(with_details, 10u) << "the family's details are drawn";
}

// The turned family (walls at atan(3/4), no cut snapped): the exact kernel is never tagged,
// and its requests' walls are not axis-aligned.
TEST(PortalOps, TurnedFamilyExactNeverMisses) {
  std::size_t with_walls = 0, slanted = 0;
  exact_family_cases("turned", 1300, 30, [&](const Op& op, const double* c, const json&) {
    const json polys = op.case_request(c)["scene"]["polygons"];
    if (polys.empty()) return;  // a single room has no inner walls
    ++with_walls;
    std::size_t n = 0;
    for (const auto& w : polys) n += w[0][0] != w[1][0] && w[0][1] != w[1][1];
    slanted += n == polys.size();
  });
  EXPECT_GE(with_walls, 20u);
  EXPECT_EQ(slanted, with_walls) << "every wall of a turned grid is slanted";
}

std::vector<double> read_case(const std::string& path, std::size_t n) {
  std::ifstream in(path, std::ios::binary);
  std::vector<float> f(n);
  in.read(reinterpret_cast<char*>(f.data()), std::streamsize(n * sizeof(float)));
  EXPECT_TRUE(in.good()) << path;
  return std::vector<double>(f.begin(), f.end());
}

TEST(PortalOps, SeedCorpusReplaysWithoutTags) {
  for (const char* name : {"sectors", "pvs", "portal_render"}) {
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

// portal_render's judge: an answer that draws nothing misses the walls the pixel rays of the
// chapter's grid seed meet; one that draws only the walls of one other sector too; the exact
// answer passes.
TEST(PortalOps, PortalRenderJudgeTagsMissingWalls) {
  const Op& op = find_op("portal_render");
  const auto c = read_case(std::string(SIGHTLINE_SOURCE_DIR) + "/fuzz/corpus/portal_render/rooms", op.case_size());
  const json exact = op.reference_answer(c.data());
  ASSERT_FALSE(exact.contains("error")) << exact.dump();
  ASSERT_GE(exact["depth"].get<int>(), 2) << "the seed looks north, then east";
  ASSERT_EQ(op.tags()[0], tags::missed_visible.id);
  json right = exact;
  right["ok"] = true;
  EXPECT_EQ(op.judge_answer(c.data(), right, exact), 0u);
  json none = right;
  none["drawn"] = json::array();
  EXPECT_EQ(op.judge_answer(c.data(), none, exact) & 1u, 1u);
  json shallow = right;  // the eye's sector only
  shallow["drawn"] = json::array();
  for (const auto& d : right["drawn"])
    if (d["sector"] == right["drawn"][0]["sector"]) shallow["drawn"].push_back(d);
  EXPECT_LT(shallow["drawn"].size(), right["drawn"].size());
  EXPECT_EQ(op.judge_answer(c.data(), shallow, exact) & 1u, 1u);
}

// What the libFuzzer target runs on each input (Op::check_invariants: the exact kernel and
// cgal-epeck judged by the pixel-ray oracle, abort on a tag), on the seeds and on a seed with
// the eye moved against a window, where the near plane cuts the portal and the case is not
// held to the exact-kernel invariant.
TEST(PortalOps, PortalRenderFuzzerInvariantsOnSeeds) {
  const Op& op = find_op("portal_render");
  for (const char* seed : {"rooms", "corridor", "zigzag", "solid-walls"}) {
    const auto c = read_case(std::string(SIGHTLINE_SOURCE_DIR) + "/fuzz/corpus/portal_render/" + seed, op.case_size());
    EXPECT_GE(op.check_invariants(c.data()), 0) << seed;
  }
  auto c = read_case(std::string(SIGHTLINE_SOURCE_DIR) + "/fuzz/corpus/portal_render/corridor", op.case_size());
  c[101] = 4 - 1.0 / 1024;  // the eye 1/1024 from the wall x = 4, looking through its opening
  EXPECT_GE(op.check_invariants(c.data()), 0);
}

// Seeded campaigns: exact and filtered never tagged; float and double counted (printed).
TEST(PortalOps, CampaignsPerKernel) {
  for (const char* name : {"sectors", "pvs", "portal_render"}) {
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
