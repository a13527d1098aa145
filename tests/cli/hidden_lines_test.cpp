// render --lines (cli/hidden_lines.hpp) as a user runs it: every drawn segment's midpoint
// must be exactly visible when drawn solid and exactly hidden when drawn dashed, judged by
// an exact ray cast of this test's own: the open segment from the eye (the SVG's camera
// metadata; orthographic: the open ray from the midpoint against the view direction) to
// the midpoint (from the segment's data-edge vertices of the mesh file and its
// exact data-t parameters) against every face of the file, fan-triangulated, with the
// exact ray/triangle test by an array scan (geom/ray; no code of the command's).
#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <array>
#include <sstream>
#include <string>
#include <vector>

#include <sightline/fuzz/meshes.hpp>
#include <sightline/geom/kernel/exact_kernel.hpp>
#include <sightline/geom/ray/scene_queries.hpp>

#include "run.hpp"

namespace sightline {
namespace {

using Q = mpq_class;
using meshes::Mesh;

struct Verdict {
  int visible = 0, hidden = 0, wrong = 0;
  std::string log;
};

// Renders `m` with --lines visible+hidden and `extra`, then judges every segment.
Verdict render_and_judge(const Mesh& m, const std::string& name, const std::string& extra) {
  Verdict v;
  const auto dir = test::temp_dir("lines");
  const std::string mesh = (dir / (name + ".off")).string(), svg = (dir / (name + ".svg")).string();
  std::ofstream(mesh) << meshes::off_text(m);
  const auto r = test::run(std::string(SIGHTLINE_CLI) + " render " + mesh + " -o " + svg + " --lines visible+hidden " + extra);
  v.log = r.out;
  EXPECT_EQ(r.status, 0) << r.out;
  tinyxml2::XMLDocument doc;
  EXPECT_EQ(doc.LoadFile(svg.c_str()), tinyxml2::XML_SUCCESS);
  const auto* root = doc.RootElement();
  if (!root) return v;
  const auto* camera = root->FirstChildElement("metadata");
  EXPECT_NE(camera, nullptr);
  if (!camera) return v;
  std::array<double, 3> eye{}, fw{};
  std::sscanf(camera->Attribute("eye"), "%lf,%lf,%lf", &eye[0], &eye[1], &eye[2]);
  std::sscanf(camera->Attribute("forward"), "%lf,%lf,%lf", &fw[0], &fw[1], &fw[2]);
  const bool ortho = camera->IntAttribute("ortho") == 1;
  const ExactKernel k;
  Scene<Q> scene;
  for (const auto& f : m.faces) {
    Polygon3<Q> p;
    for (std::size_t i : f) p.push_back({Q(m.points[i][0]), Q(m.points[i][1]), Q(m.points[i][2])});
    scene.polygons.push_back(p);
  }
  const RayScene<ExactKernel> rays(k, scene, {RayMethod::exact, Traversal::scan});
  const Point3<Q> o{Q(eye[0]), Q(eye[1]), Q(eye[2])};
  for (const auto* g = root->FirstChildElement("g"); g; g = g->NextSiblingElement("g")) {
    const bool drawn_visible = std::string(g->Attribute("data-lines")) == "visible";
    for (const auto* l = g->FirstChildElement("line"); l; l = l->NextSiblingElement("line")) {
      std::size_t a = 0, b = 0;
      std::istringstream(l->Attribute("data-edge")) >> a >> b;
      std::string t0, t1;
      std::istringstream(l->Attribute("data-t")) >> t0 >> t1;
      const Q tm = (Q(t0) + Q(t1)) / 2;
      const auto &pa = m.points.at(a), &pb = m.points.at(b);
      const Point3<Q> p{Q(pa[0]) + tm * (Q(pb[0]) - Q(pa[0])), Q(pa[1]) + tm * (Q(pb[1]) - Q(pa[1])), Q(pa[2]) + tm * (Q(pb[2]) - Q(pa[2]))};
      // Perspective: the open segment from the eye to p; orthographic: the open ray from p
      // towards the viewer.
      const bool hidden = ortho ? rays.first_hit(Ray3<Q>{p, Vector3<Q>{-Q(fw[0]), -Q(fw[1]), -Q(fw[2])}, std::nullopt}).hit
                                : rays.first_hit(Ray3<Q>{o, p - o, p}).hit;
      (drawn_visible ? v.visible : v.hidden) += 1;
      if (hidden == drawn_visible) ++v.wrong;
    }
  }
  std::filesystem::remove_all(dir);
  return v;
}

TEST(RenderLines, EverySegmentsMidpointIsJudgedExactly) {
  const Mesh cube = meshes::box({-1, -1, -1}, {1, 1, 1});
  const Mesh boxes = meshes::joined(meshes::box({-1, -1, -1}, {1, 1, 1}), meshes::box({0.3, -0.55, 0.4}, {2.2, 0.7, 1.9}));
  const Mesh torus_box = meshes::joined(meshes::torus(16, 8), meshes::box({-0.5, -0.5, -2}, {0.5, 0.5, -1}));
  struct Case {
    std::string name;
    const Mesh* mesh;
    std::string extra;
  };
  for (const Case& c : std::vector<Case>{{"cube", &cube, ""},
                                         {"cube-near", &cube, "--eye 2.5,1.7,3.1 --fov 70"},
                                         {"boxes", &boxes, ""},
                                         {"boxes-side", &boxes, "--eye 7,0.2,1.1"},
                                         {"torus-box", &torus_box, ""},
                                         {"torus-box-ortho", &torus_box, "--ortho --eye 0.4,3,2.5"}}) {
    const Verdict v = render_and_judge(*c.mesh, c.name, c.extra);
    EXPECT_GT(v.visible, 3) << c.name << ": " << v.log;
    EXPECT_GT(v.hidden, 0) << c.name << ": " << v.log;  // back edges at least
    EXPECT_EQ(v.wrong, 0) << c.name << ": " << v.log;
  }
}

// visible: no hidden group; the cube shows 9 of its 12 edges (three faces seen), whole.
TEST(RenderLines, VisibleOnlyDrawsNoDashes) {
  const auto dir = test::temp_dir("lines-visible");
  const std::string mesh = (dir / "cube.off").string(), svg = (dir / "cube.svg").string();
  std::ofstream(mesh) << meshes::off_text(meshes::box({-1, -1, -1}, {1, 1, 1}));
  const auto r = test::run(std::string(SIGHTLINE_CLI) + " render " + mesh + " -o " + svg + " --lines visible");
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string text = test::read_file(svg);
  EXPECT_EQ(text.find("stroke-dasharray"), std::string::npos);
  std::size_t lines = 0;
  for (std::size_t at = text.find("<line"); at != std::string::npos; at = text.find("<line", at + 1)) ++lines;
  EXPECT_EQ(lines, 9u) << text;
  EXPECT_NE(r.out.find("12 feature edges"), std::string::npos) << r.out;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace sightline
