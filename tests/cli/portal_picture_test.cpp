// sightline render --portals: at every pixel centre of the picture, the wall drawn there is
// one the exact ray oracle (fuzz/portal_oracle.hpp, no code shared with geom/portal) sees
// first through that centre, and a centre whose ray meets a wall is drawn, on the chapter's
// grid (examples/indoor/room_grid.obj) from several viewers; the rectangle region covers at
// least the same pixels; bad option combinations are typed errors.
#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <sightline/fuzz/indoor_scenes.hpp>
#include <sightline/fuzz/ops/raster_ops.hpp>
#include <sightline/fuzz/portal_oracle.hpp>

#include "run.hpp"

namespace {

using namespace sightline;
using namespace sightline::test;
using Q = mpq_class;

const std::string kCli = SIGHTLINE_CLI;
const std::string kExample = std::string(SIGHTLINE_SOURCE_DIR) + "/examples/indoor/room_grid.obj";
constexpr int kW = 48, kH = 36;

struct Piece {
  std::size_t face;
  std::vector<std::array<double, 2>> ring;
};

std::vector<Piece> read_pieces(const std::string& svg) {
  tinyxml2::XMLDocument doc;
  EXPECT_EQ(doc.LoadFile(svg.c_str()), tinyxml2::XML_SUCCESS) << svg;
  std::vector<Piece> out;
  if (!doc.RootElement()) return out;
  for (const tinyxml2::XMLElement* e = doc.RootElement()->FirstChildElement("polygon"); e; e = e->NextSiblingElement("polygon")) {
    Piece p{std::size_t(e->Int64Attribute("data-face", -1)), {}};
    std::string pts = e->Attribute("points");
    for (char& c : pts) c = c == ',' ? ' ' : c;
    std::istringstream in(pts);
    for (double x, y; in >> x >> y;) p.ring.push_back({x, y});
    out.push_back(std::move(p));
  }
  return out;
}

// +1: strictly inside (farther than `margin` from every edge), 0: within the margin of the
// boundary, -1: outside. The SVG prints three decimals, so the margin is 0.002 pixels.
int inside(const std::vector<std::array<double, 2>>& ring, double x, double y) {
  const double margin = 0.002;
  bool pos = false, neg = false, near_edge = false;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const auto& a = ring[i];
    const auto& b = ring[(i + 1) % ring.size()];
    const double ex = b[0] - a[0], ey = b[1] - a[1], len = std::hypot(ex, ey);
    if (len == 0) continue;
    const double d = (ex * (y - a[1]) - ey * (x - a[0])) / len;  // signed distance to the edge's line
    if (std::fabs(d) < margin) near_edge = true;
    else (d > 0 ? pos : neg) = true;
  }
  if (pos && neg) return -1;
  return near_edge ? 0 : 1;
}

struct Tally {
  std::size_t walls = 0, shown = 0, ambiguous = 0, wrong = 0, holes = 0, phantom = 0;
};

// Renders the example from eye towards target and judges every pixel centre by the oracle.
Tally judge(const std::array<double, 3>& eye, const std::array<double, 3>& target, const std::string& clip, const std::string& kernel) {
  const auto dir = temp_dir("portals");
  const std::string svg = (dir / "p.svg").string();
  auto triple = [](const std::array<double, 3>& p) {
    std::ostringstream s;
    s.precision(17);
    s << p[0] << "," << p[1] << "," << p[2];
    return s.str();
  };
  const ProcessResult r = run(kCli + " render " + kExample + " --portals --eye " + triple(eye) + " --target " + triple(target) +
                              " --up 0,0,1 --fov 60 --size " + std::to_string(kW) + "x" + std::to_string(kH) + " --clip " + clip + " --kernel " +
                              kernel + " -o " + svg);
  EXPECT_EQ(r.status, 0) << r.out;
  const std::vector<Piece> pieces = read_pieces(svg);
  gen::RoomGrid g;
  g.nx = g.ny = 3, g.w = g.d = 4, g.h = 3;
  g.openings.assign(gen::inner_walls(g).size(), {1.5, 2.5, 1, 2});
  std::vector<Polygon3<Q>> walls;
  for (const auto& w : gen::room_grid_walls(g)) {
    Polygon3<Q> p;
    for (const auto& v : w) p.push_back({v[0], v[1], v[2]});
    walls.push_back(std::move(p));
  }
  const raster_camera::Frame f = raster_camera::frame(eye, target, {0, 0, 1}, 60, kW, kH);
  const oracle::ExactCamera cam{{f.eye[0], f.eye[1], f.eye[2]}, {f.right[0], f.right[1], f.right[2]}, {f.up[0], f.up[1], f.up[2]},
                                {f.forward[0], f.forward[1], f.forward[2]}, f.tan_x, f.tan_y, Q(1, 100)};
  const auto hits = oracle::pixel_first_hits(walls, cam, kW, kH);
  Tally t;
  for (int j = 0; j < kH; ++j)
    for (int i = 0; i < kW; ++i) {
      const auto& h = hits[std::size_t(j) * kW + std::size_t(i)];
      t.walls += !h.empty();
      bool ambiguous = false;
      std::vector<std::size_t> in;
      for (const Piece& p : pieces) {
        const int s = inside(p.ring, i + 0.5, j + 0.5);
        ambiguous = ambiguous || s == 0;
        if (s > 0) in.push_back(p.face);
      }
      if (ambiguous) {
        ++t.ambiguous;
        continue;
      }
      if (h.empty()) {
        t.phantom += !in.empty();
        continue;
      }
      if (in.empty()) {
        ++t.holes;
        continue;
      }
      bool all_seen = true;
      for (std::size_t face : in) all_seen = all_seen && std::find(h.begin(), h.end(), face) != h.end();
      (all_seen ? t.shown : t.wrong) += 1;
    }
  return t;
}

// The polygon region under the exact kernel is exact visibility: every unambiguous pixel
// centre shows the wall the exact ray meets first, and nothing where the ray meets none.
// The first viewer is the chapter's, in A looking north-east along the line through the
// windows A|B and B|C. Filtered and double are measured, not asserted: their rounded cut
// points let the region's line pruning drop a line that bounds it (docs/portals.md).
TEST(PortalPicture, PolygonRegionIsTheExactFirstHitAtPixelCentres) {
  const std::array<std::array<double, 3>, 2> views[] = {
      {{{1.2, 2.8, 1.5}, {4, 5.6, 1.5}}}, {{{2, 2, 1.5}, {2.2, 8, 1.6}}}, {{{6.3, 1, 1.2}, {0.5, 11, 1.9}}}, {{{10, 10, 2.5}, {1, 3, 0.5}}}};
  for (const std::string kernel : {"exact", "filtered", "double"}) {
    Tally sum;
    for (const auto& [eye, target] : views) {
      const Tally t = judge(eye, target, "polygon", kernel);
      if (kernel == "exact") {
        EXPECT_EQ(t.wrong, 0u) << "from " << eye[0] << "," << eye[1];
        EXPECT_EQ(t.holes, 0u) << "from " << eye[0] << "," << eye[1];
        EXPECT_EQ(t.phantom, 0u) << "from " << eye[0] << "," << eye[1];
        EXPECT_LT(t.ambiguous, std::size_t(kW * kH / 10));
      }
      sum.walls += t.walls, sum.shown += t.shown, sum.ambiguous += t.ambiguous, sum.wrong += t.wrong, sum.holes += t.holes, sum.phantom += t.phantom;
    }
    if (kernel == "exact") EXPECT_GT(sum.shown, sum.walls / 2) << "too few pixels judged";
    std::printf("%s: pixel centres with a wall %zu; judged and showing the oracle's wall %zu, another wall %zu, nothing %zu; "
                "a wall where the ray meets none %zu; near an edge %zu\n",
                kernel.c_str(), sum.walls, sum.shown, sum.wrong, sum.holes, sum.phantom, sum.ambiguous);
  }
}

// The rectangle region draws a superset: no pixel whose ray meets a wall is left empty.
TEST(PortalPicture, RectangleRegionLeavesNoHoles) {
  const Tally t = judge({1.2, 2.8, 1.5}, {4, 5.6, 1.5}, "rectangle", "exact");
  EXPECT_EQ(t.holes, 0u);
  EXPECT_GT(t.shown + t.wrong, 0u);
}

// The same picture through cairo: a PNG file.
TEST(PortalPicture, WritesPng) {
  const std::string png = (temp_dir("portals-png") / "p.png").string();
  const ProcessResult r = run(kCli + " render " + kExample + " --portals --eye 1.2,2.8,1.5 --target 4,5.6,1.5 --up 0,0,1 --size 64x48 -o " + png);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(read_file(png).substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
}

// Mirrors and details reach portal rendering: the chapter's grid with a mirror at x = 3.5
// in room (0, 0), facing the viewer, and a detail quad beside it. The picture holds pieces
// seen through the mirror (data-reflections) and the detail's piece (data-detail).
TEST(PortalPicture, MirrorsAndDetailsAreDrawn) {
  const auto dir = temp_dir("portals-mirror");
  const std::string scene = (dir / "mirror.obj").string(), svg = (dir / "m.svg").string();
  std::string text = read_file(kExample);
  std::size_t vertices = 0;
  for (std::size_t at = 0; (at = text.find("\nv ", at)) != std::string::npos; ++at) ++vertices;
  if (text.rfind("v ", 0) == 0) ++vertices;
  const auto idx = [&](int k) { return std::to_string(vertices + static_cast<std::size_t>(k)); };
  text += "\nv 3.5 1 0.5\nv 3.5 3 0.5\nv 3.5 3 2.5\nv 3.5 1 2.5\ng mirror_east\nf " + idx(1) + " " + idx(2) + " " + idx(3) + " " + idx(4) + "\n";
  text += "v 2.5 3.2 0.2\nv 2.5 3.6 0.2\nv 2.5 3.6 0.6\nv 2.5 3.2 0.6\ng detail_crate\nf " + idx(5) + " " + idx(6) + " " + idx(7) + " " + idx(8) + "\n";
  std::ofstream(scene) << text;
  const ProcessResult r = run(kCli + " render " + scene + " --portals --eye 1.2,2,1.5 --target 4,2,1.2 --up 0,0,1 --fov 70 --size 96x72 -o " + svg);
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string out = read_file(svg);
  EXPECT_NE(out.find("data-reflections=\"1\""), std::string::npos) << "nothing drawn through the mirror";
  EXPECT_NE(out.find("data-detail=\"true\""), std::string::npos) << "the detail is not drawn";
}

TEST(PortalPicture, BadOptionsAreTypedErrors) {
  const auto dir = temp_dir("portals-bad");
  const std::string out = " -o " + (dir / "p.svg").string();
  const std::string eye = " --eye 2,2,1.5 --target 2,8,1.5 --up 0,0,1";
  const std::pair<std::string, std::string> cases[] = {
      {" render " + kExample + " --portals" + out, "--portals needs --eye and --target"},
      {" render " + kExample + " --clip rectangle" + out, "--clip applies to --portals only"},
      {" render " + kExample + " --portals --clip round" + eye + out, "--clip \"round\""},
      {" render " + kExample + " --portals --lines visible" + eye + out, "--lines does not apply to --portals"},
      {" render " + kExample + " --portals --near 0" + eye + out, "--near must be a positive number"},
      {" render " + kExample + " --portals --eye 20,2,1.5 --target 2,8,1.5 --up 0,0,1" + out, "eye: outside every sector"},
  };
  for (const auto& [args, says] : cases) {
    const ProcessResult r = run(kCli + args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.out;
    EXPECT_NE(r.out.find(says), std::string::npos) << args << ": " << r.out;
  }
}

}  // namespace
