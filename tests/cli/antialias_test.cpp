// render --aa as a user runs it (cli/antialias.cpp): the PNG read back with libpng, judged
// by the test's own geometry. The picture's mapping comes from the camera metadata of the
// same render written as an SVG (--visible-only); the meshes lie in the plane z = 0 and
// are seen orthographically along −z, so every face projects by one affine map.
//  - Seams: a flat-coloured triangulated rectangle with jittered interior vertices (every
//    interior edge shared): under --aa exact every pixel whose square lies inside the
//    projected rectangle has exactly the face colour. The same regions drawn by cairo
//    (render --visible-only -o x.png, analytic coverage composited with OVER) show seams,
//    so the count can fail.
//  - Blend: one triangle; every pixel is round(255 (c a + (1 − a))) for the face colour c
//    and the area a of the triangle in the pixel, computed here by the test's own clipping
//    and shoelace in double.
//  - The sampling schemes measured against exact on a mesh coloured per face (printed;
//    asserted only for sanity), and their seams on the flat mesh counted.
#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <sightline/fuzz/rng.hpp>

#include "png_read.hpp"
#include "run.hpp"

namespace sightline {
namespace {

using V2 = std::array<double, 2>;
using V3 = std::array<double, 3>;

const std::string kView = " --ortho --eye 5,5,10 --target 5,5,0 --up 0,1,0 --size 200x200";

// A triangulated [0, 10]² with interior vertices jittered by up to 0.3, as an OFF file.
std::string write_grid_mesh(const std::filesystem::path& dir, std::uint64_t seed) {
  Rng rng(seed);
  const int n = 10;
  std::vector<V3> v;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const bool inner = i > 0 && i < n && j > 0 && j < n;
      v.push_back({i + (inner ? rng.uniform(-0.3, 0.3) : 0), j + (inner ? rng.uniform(-0.3, 0.3) : 0), 0});
    }
  const std::string path = (dir / "grid.off").string();
  std::ofstream out(path);
  out << "OFF\n" << v.size() << " " << 2 * n * n << " 0\n";
  char buf[96];
  for (const auto& p : v) std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g\n", p[0], p[1], p[2]), out << buf;
  auto at = [&](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
      if ((i + j) % 2)
        out << "3 " << a << " " << b << " " << c << "\n3 " << a << " " << c << " " << d << "\n";
      else
        out << "3 " << a << " " << b << " " << d << "\n3 " << b << " " << c << " " << d << "\n";
    }
  return path;
}

struct Camera {
  V3 eye, right, up;
  double focal = 0, cx = 0, cy = 0;
  V2 project(const V3& p) const {
    const V3 d{p[0] - eye[0], p[1] - eye[1], p[2] - eye[2]};
    return {cx + focal * (d[0] * right[0] + d[1] * right[1] + d[2] * right[2]), cy - focal * (d[0] * up[0] + d[1] * up[1] + d[2] * up[2])};
  }
};

V3 triple(const char* s) {
  V3 v{};
  if (s) std::sscanf(s, "%lf,%lf,%lf", &v[0], &v[1], &v[2]);
  return v;
}

// The camera and the fill colours (hex) of an SVG that render wrote.
Camera svg_camera(const std::string& svg, std::vector<std::string>* fills = nullptr) {
  tinyxml2::XMLDocument doc;
  EXPECT_EQ(doc.LoadFile(svg.c_str()), tinyxml2::XML_SUCCESS) << svg;
  Camera c;
  if (!doc.RootElement()) return c;
  for (const auto* e = doc.RootElement()->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string name = e->Name();
    if (name == "metadata") {
      EXPECT_EQ(e->IntAttribute("ortho"), 1);
      c.eye = triple(e->Attribute("eye")), c.right = triple(e->Attribute("right")), c.up = triple(e->Attribute("up"));
      c.focal = e->DoubleAttribute("focal"), c.cx = e->DoubleAttribute("cx"), c.cy = e->DoubleAttribute("cy");
    }
    if (fills && (name == "polygon" || name == "path")) fills->push_back(e->Attribute("fill"));
  }
  return c;
}

std::array<int, 3> hex_rgb(const std::string& hex) {
  return {std::stoi(hex.substr(1, 2), nullptr, 16), std::stoi(hex.substr(3, 2), nullptr, 16), std::stoi(hex.substr(5, 2), nullptr, 16)};
}

const unsigned char* pixel(const Image& img, int x, int y) { return &img.rgba[(static_cast<std::size_t>(y) * img.w + x) * 4]; }

// The test's own area of a polygon inside the pixel square [x, x + 1] × [y, y + 1]:
// clipped against the four sides in turn, then the shoelace formula.
double area_in_pixel(std::vector<V2> poly, int x, int y) {
  const double bounds[4] = {double(x), double(x + 1), double(y), double(y + 1)};
  for (int side = 0; side < 4 && !poly.empty(); ++side) {
    const int axis = side / 2;
    const bool keep_below = side % 2 == 1;
    auto inside = [&](const V2& p) { return keep_below ? p[axis] <= bounds[side] : p[axis] >= bounds[side]; };
    std::vector<V2> out;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const V2 a = poly[i], b = poly[(i + 1) % poly.size()];
      if (inside(a)) out.push_back(a);
      if (inside(a) != inside(b)) {
        const double t = (bounds[side] - a[axis]) / (b[axis] - a[axis]);
        out.push_back({a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])});
      }
    }
    poly = out;
  }
  double twice = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const V2 a = poly[i], b = poly[(i + 1) % poly.size()];
    twice += a[0] * b[1] - a[1] * b[0];
  }
  return std::fabs(twice) / 2;
}

// Pixels whose square lies inside the projected rectangle [0, 10]² (by a margin of 1e-6 pixel).
std::vector<std::array<int, 2>> pixels_inside_rectangle(const Camera& cam, int w, int h) {
  const V2 a = cam.project({0, 0, 0}), b = cam.project({10, 10, 0});
  const double x0 = std::min(a[0], b[0]), x1 = std::max(a[0], b[0]), y0 = std::min(a[1], b[1]), y1 = std::max(a[1], b[1]);
  std::vector<std::array<int, 2>> r;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (x >= x0 + 1e-6 && x + 1 <= x1 - 1e-6 && y >= y0 + 1e-6 && y + 1 <= y1 - 1e-6) r.push_back({x, y});
  return r;
}

std::size_t seams(const Image& img, const std::vector<std::array<int, 2>>& inside, const std::array<int, 3>& colour) {
  std::size_t n = 0;
  for (const auto& [x, y] : inside) {
    const unsigned char* p = pixel(img, x, y);
    n += p[0] != colour[0] || p[1] != colour[1] || p[2] != colour[2];
  }
  return n;
}

std::string render(const std::string& mesh, const std::string& out, const std::string& extra) {
  const auto r = test::run(std::string(SIGHTLINE_CLI) + " render " + mesh + " -o " + out + kView + " " + extra);
  EXPECT_EQ(r.status, 0) << r.out;
  return r.out;
}

TEST(RenderAa, ExactLeavesNoSeamOnAFlatColouredMesh) {
  const auto dir = test::temp_dir("aa-seams");
  const std::string mesh = write_grid_mesh(dir, 18);
  std::vector<std::string> fills;
  render(mesh, (dir / "v.svg").string(), "--visible-only");
  const Camera cam = svg_camera((dir / "v.svg").string(), &fills);
  ASSERT_GE(fills.size(), 200u);  // every face visible: one region each
  for (const auto& f : fills) ASSERT_EQ(f, fills[0]) << "the mesh is flat-coloured";
  const auto colour = hex_rgb(fills[0]);
  const auto inside = pixels_inside_rectangle(cam, 200, 200);
  ASSERT_GT(inside.size(), 10000u);
  for (const std::string kernel : {"filtered", "exact"}) {
    render(mesh, (dir / "exact.png").string(), "--aa exact --kernel " + kernel);
    const Image img = read_png((dir / "exact.png").string());
    ASSERT_EQ(img.w, 200);
    EXPECT_EQ(seams(img, inside, colour), 0u) << kernel;
  }
  // The same regions through cairo (OVER): seams where shared edges cross pixels.
  render(mesh, (dir / "cairo.png").string(), "--visible-only");
  const std::size_t cairo = seams(read_png((dir / "cairo.png").string()), inside, colour);
  std::printf("seam pixels among %zu inside the silhouette: --aa exact 0, cairo (OVER) %zu\n", inside.size(), cairo);
  EXPECT_GT(cairo, 100u);
  for (const std::string scheme : {"ssaa:16", "msaa:4", "abuffer", "csaa"}) {
    render(mesh, (dir / "s.png").string(), "--aa " + scheme);
    std::printf("  --aa %s: %zu seam pixels\n", scheme.c_str(), seams(read_png((dir / "s.png").string()), inside, colour));
  }
  std::filesystem::remove_all(dir);
}

TEST(RenderAa, EveryPixelOfATriangleIsTheExactBlend) {
  const auto dir = test::temp_dir("aa-blend");
  const std::string mesh = (dir / "tri.off").string();
  std::ofstream(mesh) << "OFF\n3 1 0\n0 0 0\n10 0 0\n1.25 10 0\n3 0 1 2\n";
  render(mesh, (dir / "t.svg").string(), "--visible-only --color-by id");
  std::vector<std::string> fills;
  const Camera cam = svg_camera((dir / "t.svg").string(), &fills);
  ASSERT_EQ(fills.size(), 1u);
  // --aa draws each face in the 8-bit colour the SVG writes.
  std::array<double, 3> c{};
  for (int i = 0; i < 3; ++i) c[i] = hex_rgb(fills[0])[i] / 255.0;
  const std::vector<V2> tri{cam.project({0, 0, 0}), cam.project({10, 0, 0}), cam.project({1.25, 10, 0})};
  for (const std::string kernel : {"exact", "filtered", "float"}) {
    render(mesh, (dir / "t.png").string(), "--aa exact --color-by id --kernel " + kernel);
    const Image img = read_png((dir / "t.png").string());
    ASSERT_EQ(img.w, 200);
    std::size_t partial = 0, wrong = 0;
    for (int y = 0; y < 200; ++y)
      for (int x = 0; x < 200; ++x) {
        const double a = area_in_pixel(tri, x, y);
        partial += a > 1e-9 && a < 1 - 1e-9;
        for (int i = 0; i < 3; ++i) {
          const long want = std::lround(255 * (c[i] * a + (1 - a)));
          if (pixel(img, x, y)[i] != want) {
            ++wrong;
            if (wrong < 5) ADD_FAILURE() << kernel << ": pixel " << x << "," << y << " channel " << i << " is " << int(pixel(img, x, y)[i]) << ", area " << a << " gives " << want;
          }
        }
      }
    EXPECT_EQ(wrong, 0u) << kernel;
    EXPECT_GT(partial, 250u);
  }
  std::filesystem::remove_all(dir);
}

TEST(RenderAa, SamplingSchemesMeasuredAgainstExact) {
  const auto dir = test::temp_dir("aa-measure");
  const std::string mesh = write_grid_mesh(dir, 7);
  render(mesh, (dir / "exact.png").string(), "--aa exact --color-by id");
  const Image exact = read_png((dir / "exact.png").string());
  ASSERT_EQ(exact.w, 200);
  std::printf("%-10s %14s %10s %22s\n", "--aa", "mean |error|", "max", "pixels differing");
  double first = 0, last = 0;
  for (const std::string scheme : {"msaa:1", "msaa:4", "ssaa:16", "msaa:16", "abuffer", "csaa", "ssaa:256"}) {
    render(mesh, (dir / "s.png").string(), "--aa " + scheme + " --color-by id");
    const Image img = read_png((dir / "s.png").string());
    ASSERT_EQ(img.w, 200);
    double sum = 0;
    int worst = 0;
    std::size_t differ = 0;
    for (int y = 0; y < 200; ++y)
      for (int x = 0; x < 200; ++x) {
        bool d = false;
        for (int i = 0; i < 3; ++i) {
          const int e = std::abs(int(pixel(img, x, y)[i]) - int(pixel(exact, x, y)[i]));
          sum += e, worst = std::max(worst, e), d = d || e > 0;
        }
        differ += d;
      }
    const double mean = sum / (3.0 * 200 * 200) / 255;
    std::printf("%-10s %14.5f %10.3f %22zu\n", scheme.c_str(), mean, worst / 255.0, differ);
    if (scheme == "msaa:1") first = mean;
    if (scheme == "ssaa:256") last = mean;
    EXPECT_GT(differ, 0u) << scheme;  // sampling is not exact coverage
  }
  EXPECT_LT(last, first / 4);  // 256 samples are much closer to exact than one
  std::filesystem::remove_all(dir);
}

TEST(RenderAa, BadSchemesAndOptionsThatDoNotApplyAreErrors) {
  const auto dir = test::temp_dir("aa-errors");
  const std::string mesh = write_grid_mesh(dir, 1), png = " -o " + (dir / "x.png").string();
  const std::string cli = std::string(SIGHTLINE_CLI) + " render " + mesh;
  const std::vector<std::pair<std::string, std::string>> cases{
      {png + " --aa fxaa", "unknown scheme"},
      {png + " --aa ssaa", "the number of samples is missing"},
      {png + " --aa ssaa:3", "ssaa takes a square number of samples from 1 to 256"},
      {png + " --aa ssaa:0", "ssaa takes a square number"},
      {png + " --aa ssaa:1024", "ssaa takes a square number"},
      {png + " --aa msaa:3", "msaa takes 1, 2, 4, 8 or 16 samples"},
      {png + " --aa msaa:four", "msaa takes 1, 2, 4, 8 or 16 samples"},
      {png + " --aa msaa:-4", "msaa takes 1, 2, 4, 8 or 16 samples"},
      {" -o " + (dir / "x.svg").string() + " --aa exact", "-o must name a .png file"},
      {" -o " + (dir / "x.pdf").string() + " --aa csaa", "-o must name a .png file"},
      {png + " --aa exact --outline", "--outline does not apply to --aa"},
      {png + " --aa exact --lines visible", "--aa does not apply to --lines"},
  };
  for (const auto& [args, message] : cases) {
    const auto r = test::run(cli + args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.out;
    EXPECT_NE(r.out.find(message), std::string::npos) << args << ": " << r.out;
  }
  const auto r = test::run(cli + png + " --aa msaa:8 --visible-only");  // redundant, not wrong
  EXPECT_EQ(r.status, 0) << r.out;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace sightline
