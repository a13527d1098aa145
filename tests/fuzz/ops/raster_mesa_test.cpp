// The raster op's model against a real depth buffer: Mesa's software rasterizer through
// OSMesa (headless), 24-bit fixed-point depth, GL's default depth range. The z-fighting
// scenes of the raster campaign (family near-coplanar-pair: two triangles covering the
// frame, 2^-10 ... 2^-40 apart in relative depth and crossing) are drawn by Mesa and
// predicted by sightline's `float` rasterizer with the `hyperbolic-signed` encoding (GL's
// normalized z in [-1, 1], then 0.5 z + 0.5) and the unorm24 format, through two compute
// paths: `llvmpipe` (Mesa's own operation order, geom/depth/llvmpipe_depth.hpp), which must
// pick Mesa's surface on at least 99 % of the pixels, and `float32` (a GPU in general),
// whose agreement is printed. Each pixel is classed by the exact separation of the two
// surfaces in unorm24 steps: where it is 4 steps or more, every buffer must pick the exact
// winner; below that the arithmetic decides. docs/depth.md, "A real depth buffer", has the
// figures.
#include <gtest/gtest.h>

#include <GL/gl.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <sightline/fuzz/engine/eval.hpp>
#include <sightline/fuzz/engine/op.hpp>
#include <sightline/fuzz/engine/json_io.hpp>
#include <sightline/fuzz/rng.hpp>

namespace sightline {
namespace {

using nlohmann::json;

double number(const json& v) { return io::parse_number(v, "test").get_d(); }

std::string g_renderer = "?";  // Mesa's GL_RENDERER, read while a context is current

// Draws the request's scene with Mesa (triangle i in colour i + 1) and returns the winners,
// row-major from the top row, -1 where nothing was drawn.
std::vector<long> mesa_ids(const json& req, int w, int h, double tan_x, double tan_y) {
  OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (!ctx) return {};
  std::vector<unsigned char> rgba(static_cast<std::size_t>(w * h * 4));
  if (!OSMesaMakeCurrent(ctx, rgba.data(), GL_UNSIGNED_BYTE, w, h)) {
    OSMesaDestroyContext(ctx);
    return {};
  }
  const double n = number(req.at("near")), f = number(req.at("far"));
  glViewport(0, 0, w, h);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glClearColor(0, 0, 0, 0);
  glClearDepth(1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  // The frustum's extents as binary32 products, as the llvmpipe path forms them (n tan in the
  // compute arithmetic): glFrustum converts its arguments to binary32 anyway.
  const float r = float(n) * float(tan_x), t = float(n) * float(tan_y);
  glFrustum(-r, r, -t, t, n, f);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  glBegin(GL_TRIANGLES);
  const auto& polys = req.at("scene").at("polygons");
  for (std::size_t t = 0; t < polys.size(); ++t) {
    glColor3ub(static_cast<GLubyte>(t + 1), 0, 0);
    for (const auto& v : polys[t]) glVertex3d(number(v[0]), number(v[1]), number(v[2]));
  }
  glEnd();
  glFinish();
  if (const GLubyte* r = glGetString(GL_RENDERER)) g_renderer = reinterpret_cast<const char*>(r);
  std::vector<long> ids(static_cast<std::size_t>(w * h), -1);
  for (int y = 0; y < h; ++y)  // OSMesa's row 0 is the bottom one
    for (int x = 0; x < w; ++x) {
      const unsigned char r = rgba[static_cast<std::size_t>(4 * (y * w + x))];
      ids[static_cast<std::size_t>((h - 1 - y) * w + x)] = static_cast<long>(r) - 1;
    }
  OSMesaDestroyContext(ctx);
  return ids;
}

// The exact distance at which the ray through (sx, sy, -1) meets the plane of triangle t.
mpq_class exact_distance(const json& tri, const mpq_class& sx, const mpq_class& sy) {
  auto pt = [&](int i) {
    return std::array<mpq_class, 3>{io::parse_number(tri[i][0], "x"), io::parse_number(tri[i][1], "y"), io::parse_number(tri[i][2], "z")};
  };
  const auto a = pt(0), b = pt(1), c = pt(2);
  const mpq_class u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const mpq_class n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  return mpq_class((n[0] * a[0] + n[1] * a[1] + n[2] * a[2]) / (n[0] * sx + n[1] * sy - n[2]));
}

TEST(RasterMesa, LlvmpipePathPredictsMesasWinnerOnNearlyEveryPixel) {
  const Op& op = find_op("raster");
  const auto families = op.families();
  const std::size_t pair = static_cast<std::size_t>(std::find(families.begin(), families.end(), "near-coplanar-pair") - families.begin());
  ASSERT_LT(pair, families.size());
  Rng rng(21);
  std::vector<double> c(op.case_size());
  const int w = 64, h = 64;
  struct Bucket {
    std::size_t pixels = 0, mesa_exact = 0;
    std::size_t agree[2] = {0, 0}, exact[2] = {0, 0};  // per compute path: llvmpipe, float32
  } ties, close, apart;  // exact separations below 1, from 1 to 4, and 4 or more unorm24 steps
  const char* paths[2] = {"llvmpipe", "float32"};
  for (int scene = 0; scene < 40; ++scene) {
    op.generate(pair, rng, c.data());
    json req = op.case_request(c.data());
    if (!req.contains("far")) continue;  // the infinite encodings: glFrustum has a far plane
    req["size"] = {w, h};
    req["encoding"] = "hyperbolic-signed";
    req["format"] = "unorm24";
    req["kernel"] = "float";
    std::vector<long> ids[2];
    for (int path = 0; path < 2; ++path) {
      req["compute"] = paths[path];
      const json predicted = eval_line(req.dump());
      ASSERT_TRUE(predicted.at("ok").get<bool>()) << predicted.dump();
      ids[path] = predicted.at("ids").get<std::vector<long>>();
    }
    req["format"] = "exact";
    req["compute"] = "exact";
    req["kernel"] = "exact";
    const json exact = eval_line(req.dump());
    // The camera frame of the op (eye at the origin looking down -z, 90 degrees): the
    // frustum's half extents are the tangent double computes, as the op's frame has it.
    const double t = std::tan(number(req.at("fov")) * 3.14159265358979323846 / 360);
    const std::vector<long> mesa = mesa_ids(req, w, h, t * w / h, t);
    ASSERT_EQ(mesa.size(), static_cast<std::size_t>(w * h)) << "OSMesa could not make a context";
    const auto truth = exact.at("ids").get<std::vector<long>>();
    // Per pixel, the exact separation of the two surfaces in unorm24 steps: the window
    // depth f (D - n) / (D (f - n)) of each, their difference times 2^24 - 1.
    const mpq_class n = io::parse_number(req.at("near"), "near"), f = io::parse_number(req.at("far"), "far");
    const mpq_class tq(t), steps_per_unit((1 << 24) - 1);
    const auto& polys = req.at("scene").at("polygons");
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i) {
        const std::size_t p = static_cast<std::size_t>(j * w + i);
        const mpq_class sx = mpq_class(2 * i + 1 - w, w) * tq * w / h, sy = mpq_class(h - 2 * j - 1, h) * tq;
        mpq_class v[2];
        for (int k = 0; k < 2; ++k) {
          const mpq_class d = exact_distance(polys[k], sx, sy);
          v[k] = f * (d - n) / (d * (f - n));
        }
        const double separation = mpq_class(abs(mpq_class((v[0] - v[1]) * steps_per_unit))).get_d();
        Bucket& b = separation < 1 ? ties : (separation < 4 ? close : apart);
        ++b.pixels;
        b.mesa_exact += mesa[p] == truth[p];
        for (int path = 0; path < 2; ++path) {
          b.agree[path] += mesa[p] == ids[path][p];
          b.exact[path] += ids[path][p] == truth[p];
        }
      }
  }
  const Bucket* buckets[3] = {&ties, &close, &apart};
  const char* names[3] = {"below 1 step", "1 to 4 steps", "4 steps or more"};
  const std::size_t pixels = ties.pixels + close.pixels + apart.pixels;
  ASSERT_GT(pixels, 20u * 4096u);
  std::size_t agree[2] = {0, 0};
  for (int path = 0; path < 2; ++path) {
    for (const Bucket* b : buckets) agree[path] += b->agree[path];
    std::printf("sightline's %s/unorm24 prediction and Mesa (OSMesa, %s) pick the same surface on %zu of %zu pixels (%.2f %%)\n",
                paths[path], g_renderer.c_str(), agree[path], pixels, 100.0 * double(agree[path]) / double(pixels));
    for (int b = 0; b < 3; ++b)
      std::printf("  surfaces %s apart: %zu pixels, agree %zu, Mesa exact %zu, sightline exact %zu\n", names[b], buckets[b]->pixels,
                  buckets[b]->agree[path], buckets[b]->mesa_exact, buckets[b]->exact[path]);
  }
  // The llvmpipe path is Mesa's arithmetic: it picks Mesa's surface on at least 99 % of the
  // pixels (the rest: coverage of the clipped pieces' shared edges, which llvmpipe decides
  // in 1/256-pixel fixed point, and half-way float-to-unorm24 conversions).
  EXPECT_GE(double(agree[0]), 0.99 * double(pixels));
  // Where storage separates the surfaces by 4 steps or more, both depth buffers and both
  // paths pick the exact surface on every pixel but a few (a wrong format in the model,
  // unorm16 say, fails it).
  ASSERT_GT(apart.pixels, 10000u);
  EXPECT_GE(double(apart.mesa_exact), 0.999 * double(apart.pixels));
  for (int path = 0; path < 2; ++path) EXPECT_GE(double(apart.agree[path]), 0.999 * double(apart.pixels)) << paths[path];
  EXPECT_GT(ties.pixels, 1000u) << "the scenes z-fight in a real depth buffer: otherwise the comparison shows nothing";
  EXPECT_LT(ties.mesa_exact, ties.pixels) << "Mesa fights on the near-ties";
}

}  // namespace
}  // namespace sightline
