// sightline render as a user runs it: the SVG is parsed with a real XML parser (tinyxml2),
// rasterized with rsvg-convert, and every sampled pixel away from edges must have the colour
// of the face that the exact ray through it meets first. The painter's sort fails that on
// the cyclic sticks (so the check can fail); bsp and newell pass it.
#include <gtest/gtest.h>
#include <png.h>
#include <tinyxml2.h>

#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <sightline/geom/split.hpp>
#include <sightline/geom/kernel/exact_kernel.hpp>

#include "run.hpp"

namespace sightline {
namespace {

using V3 = std::array<double, 3>;
using Q = mpq_class;

struct Image {
  int w = 0, h = 0;
  std::vector<unsigned char> rgba;
};

Image read_png(const std::string& path) {
  Image img;
  png_image p{};
  p.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&p, path.c_str())) return img;
  p.format = PNG_FORMAT_RGBA;
  img.w = int(p.width), img.h = int(p.height);
  img.rgba.resize(PNG_IMAGE_SIZE(p));
  if (!png_image_finish_read(&p, nullptr, img.rgba.data(), 0, nullptr)) img.w = img.h = 0;
  return img;
}

V3 triple(const char* s) {
  V3 v{};
  if (s) std::sscanf(s, "%lf,%lf,%lf", &v[0], &v[1], &v[2]);
  return v;
}

std::array<int, 3> rgb(const std::string& hex) {
  return {std::stoi(hex.substr(1, 2), nullptr, 16), std::stoi(hex.substr(3, 2), nullptr, 16), std::stoi(hex.substr(5, 2), nullptr, 16)};
}

// The faces of an OFF file (the test's own tiny reader of its own fixture files).
std::vector<std::vector<V3>> read_off(const std::string& path) {
  std::istringstream in(test::read_file(path));
  std::string magic;
  std::size_t nv, nf, ne;
  in >> magic >> nv >> nf >> ne;
  std::vector<V3> pts(nv);
  for (auto& p : pts) in >> p[0] >> p[1] >> p[2];
  std::vector<std::vector<V3>> faces(nf);
  for (auto& f : faces) {
    std::size_t n, i;
    in >> n;
    while (n--) in >> i, f.push_back(pts[i]);
  }
  return faces;
}

double segment_distance(double px, double py, double ax, double ay, double bx, double by) {
  const double dx = bx - ax, dy = by - ay, len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((px - ax) * dx + (py - ay) * dy) / len2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(px - ax - t * dx, py - ay - t * dy);
}

struct Check {
  int checked = 0, wrong = 0;
};

// Renders `scene` with `method`, then checks pixels on a grid.
Check render_and_check(const std::string& scene, const std::string& method, const std::string& extra) {
  Check c;
  const auto dir = test::temp_dir("render");
  const std::string svg = (dir / (method + ".svg")).string(), png = (dir / (method + ".png")).string();
  const auto r = test::run(std::string(SIGHTLINE_CLI) + " render " + SIGHTLINE_SCENES + "/" + scene + " -o " + svg + " --method " +
                           method + " --color-by id --size 240x240 " + extra);
  EXPECT_EQ(r.status, 0) << r.out;
  tinyxml2::XMLDocument doc;
  EXPECT_EQ(doc.LoadFile(svg.c_str()), tinyxml2::XML_SUCCESS);
  const auto* root = doc.RootElement();
  EXPECT_NE(root, nullptr);
  if (!root) return c;
  EXPECT_STREQ(root->Name(), "svg");
  EXPECT_EQ(root->IntAttribute("width"), 240);
  std::map<int, std::string> fill;  // face id → colour
  const tinyxml2::XMLElement* camera = nullptr;
  int polygons = 0;
  for (const auto* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
    if (std::string(e->Name()) == "metadata") camera = e;
    if (std::string(e->Name()) == "polygon") {
      ++polygons;
      fill[e->IntAttribute("data-face")] = e->Attribute("fill");
    }
  }
  EXPECT_GE(polygons, 3);
  EXPECT_NE(camera, nullptr);
  if (!camera) return c;
  const V3 eye = triple(camera->Attribute("eye")), fw = triple(camera->Attribute("forward")), rt = triple(camera->Attribute("right")),
           up = triple(camera->Attribute("up"));
  const double focal = camera->DoubleAttribute("focal"), cx = camera->DoubleAttribute("cx"), cy = camera->DoubleAttribute("cy");
  const auto conv = test::run(std::string(RSVG_CONVERT) + " " + svg + " -o " + png);
  EXPECT_EQ(conv.status, 0) << conv.out;
  const Image img = read_png(png);
  EXPECT_EQ(img.w, 240);
  if (img.w != 240) return c;

  const auto faces = read_off(std::string(SIGHTLINE_SCENES) + "/" + scene);
  auto project = [&](const V3& p) {
    const V3 d{p[0] - eye[0], p[1] - eye[1], p[2] - eye[2]};
    const double x = d[0] * rt[0] + d[1] * rt[1] + d[2] * rt[2], y = d[0] * up[0] + d[1] * up[1] + d[2] * up[2],
                 z = d[0] * fw[0] + d[1] * fw[1] + d[2] * fw[2];
    return std::array<double, 2>{cx + focal * x / z, cy - focal * y / z};
  };
  const ExactKernel k;
  std::vector<Polygon3<Q>> qfaces;
  for (const auto& f : faces) {
    Polygon3<Q> p;
    for (const auto& v : f) p.push_back({Q(v[0]), Q(v[1]), Q(v[2])});
    qfaces.push_back(p);
  }
  for (int py = 4; py < 240; py += 6)
    for (int px = 4; px < 240; px += 6) {
      const double sx = px + 0.5, sy = py + 0.5;
      bool near_edge = false;
      for (const auto& f : faces)
        for (std::size_t i = 0; i < f.size() && !near_edge; ++i) {
          const auto a = project(f[i]), b = project(f[(i + 1) % f.size()]);
          near_edge = segment_distance(sx, sy, a[0], a[1], b[0], b[1]) < 2.5;
        }
      if (near_edge) continue;
      // The exact ray from the eye through the pixel centre (its second point rounded to
      // double: an exact ray all the same).
      const double u = (sx - cx) / focal, v = -(sy - cy) / focal;
      const Point3<Q> o{Q(eye[0]), Q(eye[1]), Q(eye[2])};
      const Point3<Q> t{Q(eye[0] + fw[0] + u * rt[0] + v * up[0]), Q(eye[1] + fw[1] + u * rt[1] + v * up[1]),
                        Q(eye[2] + fw[2] + u * rt[2] + v * up[2])};
      std::optional<std::size_t> hit;
      Q best;
      for (std::size_t f = 0; f < qfaces.size(); ++f) {
        const auto& poly = qfaces[f];
        bool pos = false, neg = false;
        for (std::size_t i = 0; i < poly.size(); ++i) {
          const Sign s = k.orient3d(o, t, poly[i], poly[(i + 1) % poly.size()]);
          pos = pos || s == Sign::positive, neg = neg || s == Sign::negative;
        }
        if (pos && neg) continue;
        const auto h = source_plane(k, poly, f).equation;
        const Q fo = detail::plane_value(h, o), ft = detail::plane_value(h, t);
        if (fo == ft) continue;
        const Q tt = fo / (fo - ft);
        if (sgn(tt) > 0 && (!hit || tt < best)) hit = f, best = tt;
      }
      const unsigned char* pix = &img.rgba[(std::size_t(py) * img.w + px) * 4];
      std::array<int, 3> expect{255, 255, 255};
      if (hit) {
        if (!fill.count(int(*hit))) continue;
        expect = rgb(fill[int(*hit)]);
      }
      ++c.checked;
      if (std::abs(pix[0] - expect[0]) > 4 || std::abs(pix[1] - expect[1]) > 4 || std::abs(pix[2] - expect[2]) > 4) ++c.wrong;
    }
  std::filesystem::remove_all(dir);
  return c;
}

class RenderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::string(RSVG_CONVERT).empty() || std::string(RSVG_CONVERT).find("NOTFOUND") != std::string::npos)
      GTEST_SKIP() << "rsvg-convert is not installed (Debian librsvg2-bin)";
  }
};

TEST_F(RenderTest, BspAndNewellPixelsMatchExactRayCasts) {
  for (const std::string scene : {"cyclic.off", "interpenetrating.off"})
    for (const std::string method : {"bsp", "newell"}) {
      const Check c = render_and_check(scene, method, "--eye 20,-30,900 --fov 32");
      EXPECT_GT(c.checked, 200) << scene << " " << method;
      EXPECT_EQ(c.wrong, 0) << scene << " " << method;
    }
}

TEST_F(RenderTest, PainterIsCaughtOnTheCycle) {
  const Check c = render_and_check("cyclic.off", "painter", "--eye 20,-30,900 --fov 32");
  EXPECT_GT(c.checked, 200);
  EXPECT_GT(c.wrong, 0);
}

TEST(Render, ClearErrors) {
  const std::string cli = SIGHTLINE_CLI;
  const std::string scenes = SIGHTLINE_SCENES;
  auto err = [&](const std::string& args) { return test::run(cli + " render " + args + " -o /tmp/sightline-render-err.svg"); };
  auto r = err("/nonexistent.off");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("io_error"), std::string::npos) << r.out;
  r = err(scenes + "/cyclic.off --eye 0,0,0");  // inside the scene: part of it behind the eye
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("behind the eye"), std::string::npos) << r.out;
  r = err(scenes + "/cyclic.off --eye 1,2,3 --target 1,2,3");
  EXPECT_NE(r.out.find("coincide"), std::string::npos) << r.out;
  r = err(scenes + "/cyclic.off --eye 0,0,900 --target 0,0,0 --up 0,0,1");
  EXPECT_NE(r.out.find("parallel"), std::string::npos) << r.out;
  r = err(scenes + "/cyclic.off --method zbuffer");
  EXPECT_NE(r.out.find("bsp, newell or painter"), std::string::npos) << r.out;
  r = err(scenes + "/cyclic.off --size 10by10");
  EXPECT_NE(r.out.find("WxH"), std::string::npos) << r.out;
  r = err(scenes + "/cyclic.off --eye 1,2");
  EXPECT_NE(r.out.find("three numbers"), std::string::npos) << r.out;
  const auto empty = std::filesystem::temp_directory_path() / "sightline-empty.off";
  { std::ofstream(empty) << "OFF\n0 0 0\n"; }
  r = err(empty.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("no faces"), std::string::npos) << r.out;
  // Defaults: no flag but the file.
  const auto out = std::filesystem::temp_directory_path() / "sightline-default.svg";
  r = test::run(cli + " render " + scenes + "/interpenetrating.off -o " + out.string());
  EXPECT_EQ(r.status, 0) << r.out;
  tinyxml2::XMLDocument doc;
  EXPECT_EQ(doc.LoadFile(out.string().c_str()), tinyxml2::XML_SUCCESS);
}

}  // namespace
}  // namespace sightline
