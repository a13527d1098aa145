// sightline pvs: the printed set agrees with the exact `pvs` op (run through sightline eval),
// the top view is well-formed SVG with one path per sector, wall, portal and kept sequence,
// the chapter's check holds in it (A → B → C drawn, A → B → C → D not), and bad input is a
// typed error.
#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <sightline/fuzz/indoor_scenes.hpp>

#include "run.hpp"

namespace {

using namespace sightline;
using namespace sightline::test;
using nlohmann::json;

const std::string kCli = SIGHTLINE_CLI;
const std::string kExample = std::string(SIGHTLINE_SOURCE_DIR) + "/examples/indoor/room_grid.obj";

std::vector<std::size_t> numbers(const std::string& text) {
  std::vector<std::size_t> out;
  std::istringstream in(text);
  for (std::size_t x; in >> x;) out.push_back(x);
  return out;
}

// The text after `prefix` on the first line that starts with it.
std::string line_after(const std::string& out, const std::string& prefix) {
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(prefix, 0) == 0) return line.substr(prefix.size());
  ADD_FAILURE() << "no line starting with \"" << prefix << "\" in:\n" << out;
  return {};
}

json walls_json(const gen::RoomGrid& g) {
  json polys = json::array();
  for (const auto& poly : gen::room_grid_walls(g)) {
    json p = json::array();
    for (const auto& v : poly) p.push_back({v[0], v[1], v[2]});
    polys.push_back(p);
  }
  return {{"polygons", polys}};
}

gen::RoomGrid chapter_grid() {
  gen::RoomGrid g;
  g.nx = g.ny = 3, g.w = g.d = 4, g.h = 3;
  g.openings.assign(gen::inner_walls(g).size(), {1.5, 2.5, 1, 2});
  return g;
}

// The exact kernel's answer of the pvs op (sightline eval) for `request`.
std::vector<std::size_t> op_pvs(const std::filesystem::path& dir, json request) {
  request["op"] = "pvs";
  request["kernel"] = "exact";
  if (!request.contains("targets")) request["targets"] = json::array();
  const auto in = dir / "request.jsonl";
  std::ofstream(in) << request.dump() << "\n";
  const ProcessResult r = run(kCli + " eval < " + in.string());
  const json answer = json::parse(r.out);
  EXPECT_TRUE(answer.value("ok", false)) << r.out;
  return answer.value("sectors", std::vector<std::size_t>{});
}

// The sector holding a point, as the command prints it.
std::size_t sector_at(const std::string& scene, const std::string& point) {
  const ProcessResult r = run(kCli + " pvs " + scene + " --from " + point);
  EXPECT_EQ(r.status, 0) << r.out;
  return numbers(line_after(r.out, "from " + point + ": source sector ")).at(0);
}

TEST(PvsCommand, ChaptersGridTopView) {
  const auto dir = temp_dir("pvs");
  const auto svg = dir / "top.svg";
  const ProcessResult r = run(kCli + " pvs " + kExample + " --from 2,2,1.5 -o " + svg.string());
  ASSERT_EQ(r.status, 0) << r.out;
  const std::vector<std::size_t> printed = numbers(line_after(r.out, "pvs: "));
  EXPECT_EQ(printed, op_pvs(dir, {{"scene", walls_json(chapter_grid())}, {"point", {2, 2, 1.5}}}));

  const std::size_t A = sector_at(kExample, "2,2,1.5"), B = sector_at(kExample, "2,6,1.5"), C = sector_at(kExample, "6,6,1.5"),
                    D = sector_at(kExample, "6,2,1.5");
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.LoadFile(svg.c_str()), tinyxml2::XML_SUCCESS);
  std::map<std::string, std::size_t> count;
  std::set<std::string> frusta;
  std::map<std::size_t, std::string> state;
  std::vector<const tinyxml2::XMLElement*> stack{doc.RootElement()};
  while (!stack.empty()) {
    const tinyxml2::XMLElement* e = stack.back();
    stack.pop_back();
    for (const tinyxml2::XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) stack.push_back(c);
    if (std::string(e->Name()) != "path") continue;
    const char* cls = e->Attribute("class");
    ASSERT_NE(cls, nullptr);
    ASSERT_NE(e->Attribute("d"), nullptr);
    ++count[cls];
    if (std::string(cls) == "frustum") frusta.insert(e->Attribute("data-sectors"));
    if (std::string(cls) == "sector") state[std::size_t(e->IntAttribute("data-sector"))] = e->Attribute("data-pvs");
  }
  EXPECT_EQ(count["sector"], 9u);
  EXPECT_EQ(count["wall"], 48u);   // 12 inner walls of four rectangles
  EXPECT_EQ(count["portal"], 12u);  // one window each
  EXPECT_EQ(count["frustum"], numbers(line_after(r.out, "top view -> " + svg.string() + ": 9 sectors, 48 walls, 12 portals, ")).at(0));
  EXPECT_EQ(count.size(), 4u);
  // North into B, then east into C; never on south into D.
  EXPECT_TRUE(frusta.count(std::to_string(B) + " " + std::to_string(C)));
  for (const auto& f : frusta) EXPECT_EQ(f.find(std::to_string(B) + " " + std::to_string(C) + " " + std::to_string(D)), 0u + std::string::npos) << f;
  const std::set<std::size_t> in(printed.begin(), printed.end());
  for (const auto& [s, st] : state) EXPECT_EQ(st, s == A ? "source" : in.count(s) ? "in" : "out") << "sector " << s;
}

// Every sector's set, from a JSON scene with solid walls under the filtered kernel, is the
// exact op's.
TEST(PvsCommand, EverySectorAgreesWithTheOp) {
  const auto dir = temp_dir("pvs-every");
  gen::RoomGrid g = chapter_grid();
  for (std::size_t w : {1u, 4u, 7u, 8u}) g.openings[w] = {};  // solid walls: some rooms out of sight
  const auto scene = dir / "scene.json";
  std::ofstream(scene) << json{{"op", "sectors"}, {"scene", walls_json(g)}}.dump();
  const ProcessResult r = run(kCli + " pvs " + scene.string() + " --kernel filtered");
  ASSERT_EQ(r.status, 0) << r.out;
  std::size_t smaller = 0;
  for (std::size_t s = 0; s < 9; ++s) {
    const std::string rest = line_after(r.out, "sector " + std::to_string(s) + " [");
    const std::vector<std::size_t> printed = numbers(rest.substr(rest.rfind(':') + 1));
    EXPECT_EQ(printed, op_pvs(dir, {{"scene", walls_json(g)}, {"sector", s}})) << "sector " << s;
    smaller += printed.size() < 9;
  }
  EXPECT_GT(smaller, 0u) << "every set is every sector: the test shows nothing";
}

// --stabbing-lines: every sector's set is the op's under "method": "stabbing-lines", within
// the clips' set, and the refutations are counted.
TEST(PvsCommand, StabbingLinesAgreeWithTheOp) {
  const auto dir = temp_dir("pvs-stabbing");
  gen::RoomGrid g;
  for (std::uint64_t seed = 0; g.nx * g.ny < 6; ++seed) {  // the first random grid of six rooms or more
    Rng rng(seed);
    g = gen::random_room_grid(rng, 0, 24);
  }
  const auto scene = dir / "scene.json";
  std::ofstream(scene) << json{{"scene", walls_json(g)}}.dump();
  const ProcessResult clips = run(kCli + " pvs " + scene.string() + " --kernel filtered");
  const ProcessResult lines = run(kCli + " pvs " + scene.string() + " --kernel filtered --stabbing-lines");
  ASSERT_EQ(clips.status, 0) << clips.out;
  ASSERT_EQ(lines.status, 0) << lines.out;
  EXPECT_NE(lines.out.find("sequences kept by the clips refuted by the stabbing-line test"), std::string::npos) << lines.out;
  EXPECT_EQ(clips.out.find("stabbing-line"), std::string::npos) << clips.out;
  const std::string header = line_after(lines.out, "sightline pvs: " + scene.string() + ": ");
  const std::size_t n = numbers(header.substr(header.find(", ") + 2)).at(0);  // "W walls, N sectors, ..."
  EXPECT_GE(n, 4u);
  for (std::size_t s = 0; s < n; ++s) {
    auto set = [&](const std::string& out) {
      const std::string rest = line_after(out, "sector " + std::to_string(s) + " [");
      return numbers(rest.substr(rest.rfind(':') + 1));
    };
    const std::vector<std::size_t> with = set(lines.out), without = set(clips.out);
    EXPECT_EQ(with, op_pvs(dir, {{"scene", walls_json(g)}, {"sector", s}, {"method", "stabbing-lines"}})) << "sector " << s;
    EXPECT_TRUE(std::includes(without.begin(), without.end(), with.begin(), with.end())) << "sector " << s;
  }
}

TEST(PvsCommand, BadInputIsATypedError) {
  const auto dir = temp_dir("pvs-bad");
  const std::string txt = (dir / "scene.txt").string();
  std::ofstream(txt) << "v 0 0 0\n";
  const std::string mirrors = (dir / "mirrors.json").string();
  std::ofstream(mirrors) << json{{"scene", walls_json(chapter_grid())}, {"mirrors", {48}}}.dump();
  const std::pair<std::string, std::string> cases[] = {
      {" pvs " + kExample + " -o " + (dir / "a.svg").string(), "(bad_argument): -o draws the frusta from one source"},
      {" pvs " + kExample + " --from 2,2,1.5 --sector 0", "(bad_argument): give --from or --sector, not both"},
      {" pvs " + kExample + " --from 20,2,1.5", "(bad_argument): --from: the point is outside every sector"},
      {" pvs " + kExample + " --sector 9", "(bad_argument): --sector 9: no such sector (9 sectors"},
      {" pvs " + kExample + " --sector 0 -o " + (dir / "a.png").string(), "(bad_argument): -o"},
      {" pvs " + txt, "(io_error): scene"},
      {" pvs " + mirrors, "(bad_argument): mirrors: 48 is not the index of a wall (48 walls)"},
      {" pvs " + kExample + " --kernel nope", "(unknown_kernel)"},
  };
  for (const auto& [args, says] : cases) {
    const ProcessResult r = run(kCli + args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.out;
    EXPECT_NE(r.out.find(says), std::string::npos) << args << ": " << r.out;
  }
}

}  // namespace
