// Shadow acne and light leaks, to the eye: a sphere resting on a plane, lit by a point
// light, rendered with shadow rays spawned under each bumping policy, in float and double.
//
// The scene sits at (4096, 4096, 4096), where a float ulp is 2^-11 (about 5e-4): a hit
// point rounded there lies above or below its triangle by a few ulps, so an unbumped shadow
// ray re-hits its own surface about half the time (acne: speckled dark noise), while a fixed
// epsilon that is too large starts shadow rays beyond nearby geometry (the shadow under the
// sphere shrinks away from the contact point: a light leak). error-bound offsets by the hit
// point's own rounding error and shows neither. Under the exact kernel every policy is clean
// (the hit point is exact and shadow rays are open at their origin); it is not rendered
// here because it is slow, but tests/geom/ray/bump_test.cpp checks it.
//
// Output: one PNG, a grid of 128 x 96 tiles: columns none, absolute (eps 1e-4, a fifth of a
// float ulp here), relative (eps 2^-20 of the largest coordinate), normal (eps 0.2, too
// large for the contact), error-bound, ulp; rows float, double. Usage: shadow_acne [output.png]   (default shadow-acne.png)
#include <png.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <sightline/fuzz/meshes.hpp>
#include <sightline/geom/kernel/kernels.hpp>
#include <sightline/geom/ray/scene_queries.hpp>

using namespace sightline;

namespace {

constexpr int kW = 128, kH = 96, kGap = 4;
constexpr double kOffset = 4096;

struct Rgb {
  unsigned char r, g, b;
};

meshes::Mesh scene_mesh() {
  meshes::Mesh m = meshes::icosphere(3);
  for (auto& p : m.points) p = {p[0], p[1], p[2] + 1.0};  // resting on z = 0
  const std::size_t base = m.points.size();
  m.points.push_back({-6, -6, 0});
  m.points.push_back({6, -6, 0});
  m.points.push_back({6, 6, 0});
  m.points.push_back({-6, 6, 0});
  m.faces.push_back({base, base + 1, base + 2});
  m.faces.push_back({base, base + 2, base + 3});
  for (auto& p : m.points)
    for (double& c : p) c = static_cast<double>(static_cast<float>(c + kOffset));
  return m;
}

template <class K>
std::vector<Rgb> render(const K& k, BumpPolicy policy, double eps) {
  using FT = typename K::FT;
  const meshes::Mesh m = scene_mesh();
  Scene<FT> scene;
  for (const auto& f : m.faces) {
    Polygon3<FT> poly;
    for (std::size_t i : f) poly.push_back({k.number(m.points[i][0]), k.number(m.points[i][1]), k.number(m.points[i][2])});
    scene.polygons.push_back(std::move(poly));
  }
  const RayScene<K> rs(k, scene, {RayMethod::watertight, Traversal::bvh});
  const double light[3] = {kOffset + 3, kOffset - 2, kOffset + 5};
  const double eye[3] = {kOffset + 0.5, kOffset - 7, kOffset + 3.2};
  std::vector<Rgb> img(static_cast<std::size_t>(kW) * kH);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      // A pinhole camera looking at the sphere's foot, slightly down.
      const double sx = (x + 0.5) / kW * 2 - 1, sy = 1 - (y + 0.5) / kH * 2;
      const double dir[3] = {sx * 0.55, 1.0, sy * 0.42 - 0.3};
      const Ray3<FT> primary{{k.number(eye[0]), k.number(eye[1]), k.number(eye[2])}, {k.number(dir[0]), k.number(dir[1]), k.number(dir[2])}, {}};
      const FirstHit<FT> h = rs.first_hit(primary);
      Rgb c{235, 240, 248};
      if (h.hit) {
        const Point3<FT> L{k.number(light[0]), k.number(light[1]), k.number(light[2])};
        const Vector3<FT> n = h.normal;
        const Vector3<FT> to_light = L - h.point;
        // Lambert shading with the normal facing the camera (display only, in double).
        double nd[3] = {k.to_double(n.x), k.to_double(n.y), k.to_double(n.z)}, ld[3] = {k.to_double(to_light.x), k.to_double(to_light.y), k.to_double(to_light.z)};
        if (nd[0] * dir[0] + nd[1] * dir[1] + nd[2] * dir[2] > 0)
          for (double& v : nd) v = -v;
        const double nn = std::sqrt(nd[0] * nd[0] + nd[1] * nd[1] + nd[2] * nd[2]), ll = std::sqrt(ld[0] * ld[0] + ld[1] * ld[1] + ld[2] * ld[2]);
        const double lambert = std::max(0.0, (nd[0] * ld[0] + nd[1] * ld[1] + nd[2] * ld[2]) / (nn * ll));
        const bool floor = h.primitive + 2 >= scene.polygons.size();
        bool lit = lambert > 0;
        if (lit) {
          SegmentEnd<FT> pe;
          pe.normal = n;
          pe.error = h.error;
          SegmentEnd<FT> qe;  // the light: a point given exactly
          lit = rs.visible(h.point, L, policy, k.number(eps), pe, qe);
        }
        const double shade = 0.18 + (lit ? 0.82 * lambert : 0.0);
        const Rgb base = floor ? Rgb{200, 190, 170} : Rgb{90, 140, 220};
        c = {static_cast<unsigned char>(base.r * shade), static_cast<unsigned char>(base.g * shade), static_cast<unsigned char>(base.b * shade)};
      }
      img[static_cast<std::size_t>(y) * kW + x] = c;
    }
  return img;
}

bool write_png(const std::string& path, int w, int h, const std::vector<Rgb>& px) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    return false;
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, w, h, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < h; ++y) png_write_row(png, reinterpret_cast<png_const_bytep>(&px[static_cast<std::size_t>(y) * w]));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return std::fclose(f) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string out = argc > 1 ? argv[1] : "shadow-acne.png";
  struct Column {
    BumpPolicy policy;
    double eps;
  };
  const Column cols[] = {{BumpPolicy::none, 0},        {BumpPolicy::absolute, 1e-4},  {BumpPolicy::relative, 0x1p-20},
                         {BumpPolicy::normal, 0.2},   {BumpPolicy::error_bound, 0}, {BumpPolicy::ulp, 0}};
  const int ncols = 6, nrows = 2;
  const int W = ncols * kW + (ncols + 1) * kGap, H = nrows * kH + (nrows + 1) * kGap;
  std::vector<Rgb> sheet(static_cast<std::size_t>(W) * H, Rgb{255, 255, 255});
  for (int row = 0; row < nrows; ++row)
    for (int col = 0; col < ncols; ++col) {
      const auto tile = row == 0 ? render(FloatKernel{}, cols[col].policy, cols[col].eps) : render(DoubleKernel{}, cols[col].policy, cols[col].eps);
      const int x0 = kGap + col * (kW + kGap), y0 = kGap + row * (kH + kGap);
      for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) sheet[static_cast<std::size_t>(y0 + y) * W + x0 + x] = tile[static_cast<std::size_t>(y) * kW + x];
      std::printf("%s %s\n", row == 0 ? "float" : "double", std::string(to_string(cols[col].policy)).c_str());
    }
  if (!write_png(out, W, H, sheet)) {
    std::fprintf(stderr, "cannot write %s\n", out.c_str());
    return 1;
  }
  std::printf("wrote %s\n", out.c_str());
  return 0;
}
