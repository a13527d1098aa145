// Rasterization through the depth buffer as an op of the differential oracle (docs/depth.md,
// "Rasterization"; docs/eval.md "raster"): which triangle wins each pixel centre.
//
// The exact answer is the exact kernel's coverage with the exact depth of each sample (the
// `exact` compute path and format): the first surface the pixel-centre ray meets, with the
// top-left rule on shared edges. A kernel's row in a campaign is its own rasterizer: its
// coverage decisions, its own arithmetic for the depth (float: binary32, double: binary64,
// every other kernel: exact) and the case's encoding, stored unrounded, so that the tags
// measure the rasterizer's arithmetic; what a depth format's storage adds is the business of
// depth_resolve, and of eval's "format" here.
#include <sightline/fuzz/ops/raster_ops.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include <sightline/fuzz/engine/json_io.hpp>
#include <sightline/fuzz/engine/limits.hpp>
#include <sightline/fuzz/engine/request.hpp>
#include <sightline/fuzz/engine/scene_io.hpp>
#include <sightline/fuzz/engine/spec_op.hpp>
#include <sightline/fuzz/engine/with_kernel.hpp>
#include <sightline/fuzz/generators.hpp>
#include <sightline/fuzz/hexfloat.hpp>
#include <sightline/fuzz/occlusion_oracle.hpp>
#include <sightline/fuzz/ops/depth_ops.hpp>
#include <sightline/fuzz/tags.hpp>
#include <sightline/geom/depth/hzb.hpp>
#include <sightline/geom/depth/llvmpipe_depth.hpp>
#include <sightline/geom/depth/raster.hpp>
#include <sightline/geom/depth/raycast_buffer.hpp>
#include <sightline/geom/kernel/double_kernel.hpp>
#include <sightline/geom/kernel/exact_kernel.hpp>
#include <sightline/geom/kernel/float_kernel.hpp>

using nlohmann::json;

namespace sightline {

namespace raster_camera {

Frame frame(const std::array<double, 3>& eye, const std::array<double, 3>& target, const std::array<double, 3>& up, double fov_degrees,
            int width, int height) {
  if (!(fov_degrees > 0 && fov_degrees < 180))
    throw Error(ErrorCode::bad_argument, "fov: the vertical field of view must lie strictly between 0 and 180 degrees");
  auto sub = [](auto a, auto b) { return std::array<double, 3>{a[0] - b[0], a[1] - b[1], a[2] - b[2]}; };
  auto crs = [](auto a, auto b) { return std::array<double, 3>{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; };
  auto unit = [](std::array<double, 3> a, const char* what) {
    const double l = std::hypot(a[0], a[1], a[2]);
    if (!(l > 0) || !std::isfinite(l)) throw Error(ErrorCode::degenerate, std::string("camera: ") + what);
    return std::array<double, 3>{a[0] / l, a[1] / l, a[2] / l};
  };
  Frame f;
  f.eye = eye;
  f.forward = unit(sub(target, eye), "the eye and the target coincide");
  f.right = unit(crs(f.forward, up), "the up vector is zero or parallel to the view direction");
  f.up = crs(f.right, f.forward);
  f.tan_y = std::tan(fov_degrees * std::numbers::pi / 360);
  f.tan_x = f.tan_y * width / height;
  f.width = width, f.height = height;
  return f;
}

static std::array<double, 3> double_point(const json& v, std::string_view what) {
  const auto q = io::parse_coordinates(v, 3, what);
  std::array<double, 3> d{};
  for (int i = 0; i < 3; ++i) {
    d[i] = q[i].get_d();
    if (mpq_class(d[i]) != q[i])
      throw Error(ErrorCode::bad_argument, std::string(what) + ": camera coordinates must be doubles (the camera frame is computed in double)");
  }
  return d;
}

// The camera and picture of a request: eye, target, up, fov and size, as `sightline render`.
Frame read_frame(io::Args& req) {
  const auto eye = double_point(req.input("eye"), "eye"), target = double_point(req.input("target"), "target");
  const auto up = double_point(req.param("up", json::array({0, 1, 0})), "up");
  const double fov = io::parse_number(req.param("fov", 60), "fov").get_d();
  const json& size = req.input("size");
  if (!size.is_array() || size.size() != 2 || !size[0].is_number_integer() || !size[1].is_number_integer())
    throw Error(ErrorCode::bad_argument, "size: expected [width, height], two positive integers");
  const long long w = size[0].get<long long>(), h = size[1].get<long long>();
  if (w < 1 || h < 1) throw Error(ErrorCode::bad_argument, "size: width and height must be at least 1");
  if (w > limits::raster_side || h > limits::raster_side)
    throw Error(ErrorCode::limit_exceeded, "size: at most " + std::to_string(limits::raster_side) + " pixels per side");
  return frame(eye, target, up, fov, static_cast<int>(w), static_cast<int>(h));
}

}  // namespace raster_camera

namespace {

constexpr const char* kSection = "Depth buffer";

template <Kernel K>
RasterCamera<typename K::FT> kernel_camera(const K& k, const raster_camera::Frame& f) {
  auto p = [&](const std::array<double, 3>& a) { return Point3<typename K::FT>{k.number(a[0]), k.number(a[1]), k.number(a[2])}; };
  auto v = [&](const std::array<double, 3>& a) { return Vector3<typename K::FT>{k.number(a[0]), k.number(a[1]), k.number(a[2])}; };
  return {p(f.eye), v(f.right), v(f.up), v(f.forward), k.number(f.tan_x), k.number(f.tan_y), f.width, f.height};
}

// A scene, camera and depth range as exact inputs: what every kernel converts.
struct RasterInput {
  io::SceneInput scene;
  raster_camera::Frame frame;
  depth::Setup setup;  // encoding, format, compute, near, far
};

template <Kernel K, Kernel C>
RasterResult run_raster(const K& k, const C& c, const RasterInput& in, bool* inexact) {
  io::Converter<K> ck{k};
  io::Converter<C> cc{c};
  const auto scene = io::to_kernel(ck, in.scene);
  const auto scene_c = io::to_kernel(cc, in.scene);
  if (inexact) *inexact = ck.inexact;
  const RasterDepth<typename C::FT> range{in.setup.encoding, cc(in.setup.near_), is_infinite(in.setup.encoding) ? cc(in.setup.near_ + 1) : cc(in.setup.far_)};
  RasterOptions options;
  options.max_work = limits::raster_work;
  const auto cam = kernel_camera(k, in.frame);
  const auto cam_c = kernel_camera(c, in.frame);
  const auto storage_and_model = [&](const auto& storage) {
    if (in.setup.compute == depth::Compute::llvmpipe)
      return raster<LlvmpipeTriangleDepth>(k, c, scene, scene_c, cam, cam_c, range, ck(in.setup.near_), storage, options);
    return raster(k, c, scene, scene_c, cam, cam_c, range, ck(in.setup.near_), storage, options);
  };
  if (in.setup.format == DepthFormat::exact) return storage_and_model(UnroundedDepthStorage<C>{c});
  return storage_and_model(FormatDepthStorage<C>{c, in.setup.format});
}

// The compute path's arithmetic, as a kernel.
template <class F>
decltype(auto) with_compute(depth::Compute compute, F&& f) {
  switch (compute) {
    case depth::Compute::float32:
    case depth::Compute::llvmpipe: return f(FloatKernel{});
    case depth::Compute::double_: return f(DoubleKernel{});
    case depth::Compute::exact: break;
  }
  return f(ExactKernel{});
}

// The arithmetic a kernel's own rasterizer uses for depth (its campaign row).
template <class K>
depth::Compute own_compute() {
  if constexpr (std::is_same_v<K, FloatKernel>) return depth::Compute::float32;
  else if constexpr (std::is_same_v<K, DoubleKernel>) return depth::Compute::double_;
  else return depth::Compute::exact;
}

// ---- Cases ------------------------------------------------------------------------------------
// eye (3), target (3), up (3), fov, near, far, encoding index, triangle count, 8 triangles (72).
constexpr std::size_t kMaxTriangles = 8;
constexpr int kCaseSize = 16;  // pixels per side of a campaign picture

// A case's index field: Error(bad_argument), which blames no kernel, unless it is one of
// 0 ... count - 1 (a case that no generator made: libFuzzer's bytes, a shrunk case).
int index_in(double x, int count, const char* what) {
  if (!(x >= 0 && x < count) || x != std::floor(x)) throw Error(ErrorCode::bad_argument, std::string(what) + ": not an index");
  return static_cast<int>(x);
}

// The documented examples' camera: the origin looking down -z, 90 degrees, near 1, far 100.
json example_camera(int side) {
  return {{"eye", {0, 0, 0}}, {"target", {0, 0, -1}}, {"up", {0, 1, 0}}, {"fov", 90}, {"near", 1}, {"far", 100}, {"size", {side, side}}};
}

// A case's camera (eye, target, up, fov, near: c[0 ... 10]) and picture size as a request's keys.
json case_camera(const double* c) {
  return {{"eye", spec::hex_point(c, 3)},   {"target", spec::hex_point(c + 3, 3)}, {"up", spec::hex_point(c + 6, 3)},
          {"fov", hexfloat(c[9])},          {"near", hexfloat(c[10])},          {"size", {kCaseSize, kCaseSize}}};
}

struct RasterSpec {
  struct Answer {
    std::vector<long> ids;
    std::optional<std::vector<int>> coverage;  // external subjects may omit it
  };
  static constexpr std::size_t case_size = 14 + 9 * kMaxTriangles;
  static constexpr auto tags =
      spec::tag_table(tags::pixel_gap, tags::double_cover, tags::z_fight, tags::wrong_visible_pixel, tags::non_finite);

  std::string name() const { return "raster"; }
  std::string summary() const {
    return "which triangle wins each pixel centre: edge functions with the top-left rule, near-plane clipping, the depth test of an encoding and format";
  }
  spec::Metadata metadata() const {
    spec::Metadata m;
    m.section = kSection;
    return m;
  }
  json example() const {
    json r = example_camera(4);
    r["scene"] = {{"polygons", {{{-1, -1, -3}, {1, -1, -3}, {0, 1, -3}}, {{-1, 1, -4}, {1, 1, -4}, {0, -1, -4}}}}};
    r["encoding"] = "hyperbolic", r["format"] = "unorm24", r["compute"] = "float32";
    return r;
  }

  static RasterInput read(io::Args& req, const KernelSpec& kernel) {
    RasterInput in;
    in.scene = io::parse_scene(req, "scene", limits::raster_polygons);
    for (std::size_t i = 0; i < in.scene.polygons.size(); ++i)
      if (in.scene.polygons[i].size() != 3)
        throw Error(ErrorCode::bad_argument, "scene: polygon " + std::to_string(i) + " has " + std::to_string(in.scene.polygons[i].size()) +
                                                 " vertices; raster takes triangles (its answer names triangles)");
    in.frame = raster_camera::read_frame(req);
    in.setup = depth::read_setup(req, kernel, true);
    return in;
  }

  json eval(io::Args& req, const KernelSpec& kernel) const {
    const RasterInput in = read(req, kernel);
    return with_kernel(kernel, [&](const auto& k) {
      bool inexact = false;
      const RasterResult r = with_compute(in.setup.compute, [&](const auto& c) { return run_raster(k, c, in, &inexact); });
      json a = answer_json({r.ids, r.coverage});
      if (inexact) a["inexact_input"] = true;
      return a;
    });
  }

  std::vector<std::string> families() const { return {"shared-edge-fan", "near-coplanar-pair", "distant-mesh"}; }

  void generate(std::size_t family, Rng& rng, double* c) const {
    std::fill(c, c + case_size, 0.0);
    // The camera looks down -z from the origin; 90 degrees, so a sample's plane-at-1
    // coordinate is (2i + 1 - 16) / 16 times tan(45 degrees) as double rounds it.
    c[7] = 1;                  // up (0, 1, 0)
    c[5] = -1;                 // target (0, 0, -1)
    c[9] = 90, c[10] = 0.5;    // fov, near
    c[11] = 1e4;               // far
    c[12] = double(rng.uniform_int(0, 7));
    const double tan45 = std::tan(std::numbers::pi / 4);
    auto sample = [&](int i) { return double(2 * i + 1 - kCaseSize) / kCaseSize * tan45; };
    double* t = c + 14;
    auto put = [&](int tri, int v, double sx, double sy, double depth) {
      double* p = t + 9 * tri + 3 * v;
      p[0] = sx * depth, p[1] = sy * depth, p[2] = -depth;
    };
    // Every family covers the whole picture (its outer boundary lies outside the frame), so
    // the exact coverage count is the same at every sample and a count that differs is a
    // crack or a double cover, never a boundary moved by rounding.
    if (family == 0) {
      // A fan of eight triangles around a centre on a sample, each edge from the centre along
      // a lattice direction (through further samples), on a tilted plane; the ring lies far
      // outside the frame. The rounding of the coordinates puts the samples on the shared
      // edges within an ulp of them: the edge functions decide near-ties.
      const int depth_exponent = static_cast<int>(rng.uniform_int(0, 6));  // one draw per statement, exponent first (see generate_setup in depth_ops.cpp)
      const double depth = std::ldexp(1.0 + rng.uniform(0, 1), depth_exponent);
      const double tilt_x = rng.uniform(-0.04, 0.04), tilt_y = rng.uniform(-0.04, 0.04);  // every vertex stays beyond the near plane
      const int ci = static_cast<int>(rng.uniform_int(4, 11)), cj = static_cast<int>(rng.uniform_int(4, 11));
      static constexpr int dirs[8][2] = {{1, 0}, {2, 1}, {1, 1}, {-1, 2}, {-1, 0}, {-1, -1}, {1, -2}, {2, -1}};
      auto vertex = [&](int tri, int v, int di, int dj, int reach) {
        const double sx = sample(ci) + (sample(ci + 1) - sample(ci)) * di * reach;
        const double sy = sample(cj) + (sample(cj + 1) - sample(cj)) * dj * reach;
        put(tri, v, sx, sy, depth * (1 + tilt_x * sx + tilt_y * sy));
      };
      for (int f = 0; f < 8; ++f) {
        vertex(f, 0, 0, 0, 0);
        vertex(f, 1, dirs[f][0], dirs[f][1], 40);
        vertex(f, 2, dirs[(f + 1) % 8][0], dirs[(f + 1) % 8][1], 40);
      }
      c[13] = 8;
      return;
    }
    if (family == 1) {
      // Two triangles that each cover the frame, at nearly the same depth: the second one
      // ~2^-k farther (k from 10 to 40) and tilted the other way, drawn first or second.
      const int depth_exponent = static_cast<int>(rng.uniform_int(0, 12));  // one draw per statement, exponent first (see generate_setup in depth_ops.cpp)
      const double depth = std::ldexp(1.0 + rng.uniform(0, 1), depth_exponent);
      const double gap = std::ldexp(1.0, -static_cast<int>(rng.uniform_int(10, 40)));
      const double tilt = rng.uniform(-1e-3, 1e-3);
      const double s[3][2] = {{-4, -4}, {4, -4}, {0, 5}};
      const int near_first = static_cast<int>(rng.uniform_int(0, 1));
      for (int v = 0; v < 3; ++v) {
        put(1 - near_first, v, s[v][0], s[v][1], depth * (1 + tilt * s[v][0]));
        put(near_first, v, -s[v][0], -s[v][1], depth * (1 + gap) * (1 - tilt * s[v][0]));
      }
      c[13] = 2;
      return;
    }
    // A 2 x 2 grid of quads (8 triangles) spanning the frame, far away at a large offset from
    // the axis, seen from an eye moved there: coordinates whose rounding moves shared edges.
    const int depth_exponent = static_cast<int>(rng.uniform_int(8, 14));  // one draw per statement, exponent first (see generate_setup in depth_ops.cpp)
    const double depth = std::ldexp(1.0 + rng.uniform(0, 1), depth_exponent);
    const int ox_exponent = static_cast<int>(rng.uniform_int(10, 20));  // one draw per statement, exponent first (see generate_setup in depth_ops.cpp)
    const double ox = std::ldexp(rng.uniform(1, 2), ox_exponent);
    c[0] = ox, c[3] = ox;
    // 3 x 3 corners, computed once (shared by their quads); the inner grid lines run along a
    // sample column and a sample row, so the shared edges pass through samples.
    const double xs[3] = {-1.5, sample(static_cast<int>(rng.uniform_int(3, 12))), 1.5};
    const double ys[3] = {-1.5, sample(static_cast<int>(rng.uniform_int(3, 12))), 1.5};
    std::array<std::array<double, 2>, 9> grid;
    for (int gi = 0; gi < 3; ++gi)
      for (int gj = 0; gj < 3; ++gj) grid[3 * gi + gj] = {xs[gi], ys[gj]};
    int tri = 0;
    for (int gi = 0; gi < 2; ++gi)
      for (int gj = 0; gj < 2; ++gj) {
        const auto& p00 = grid[3 * gi + gj];
        const auto& p10 = grid[3 * (gi + 1) + gj];
        const auto& p01 = grid[3 * gi + gj + 1];
        const auto& p11 = grid[3 * (gi + 1) + gj + 1];
        const std::array<std::array<double, 2>, 3> tris[2] = {{p00, p10, p11}, {p00, p11, p01}};
        for (const auto& q : tris) {
          for (int v = 0; v < 3; ++v) put(tri, v, q[v][0], q[v][1], depth);
          ++tri;
        }
      }
    for (int i = 0; i < 8; ++i)
      for (int v = 0; v < 3; ++v) t[9 * i + 3 * v] += ox;  // the same sum for a shared corner: still shared
    c[13] = 8;
  }

  json request(const double* c) const {
    json polys = json::array();
    const int n = std::clamp(std::isfinite(c[13]) ? static_cast<int>(std::clamp(c[13], 0.0, double(kMaxTriangles))) : 0, 0, int(kMaxTriangles));
    const int encoding = std::isfinite(c[12]) ? static_cast<int>(std::clamp(c[12], 0.0, 7.0)) : 0;
    for (int i = 0; i < n; ++i) polys.push_back(spec::hex_points(c + 14 + 9 * i, 3, 3));
    json r = case_camera(c);
    r["scene"] = {{"polygons", polys}};
    r["encoding"] = std::string(depth_encoding_names[static_cast<std::size_t>(encoding)]), r["format"] = "exact";
    if (!is_infinite(static_cast<DepthEncoding>(encoding))) r["far"] = hexfloat(c[11]);
    return r;
  }

  // A case that no generator made (libFuzzer's bytes, a shrunk case) is checked first:
  // Error(bad_argument), which blames no kernel, for an index or count out of range.
  static int triangle_count(const double* c) { return 1 + index_in(c[13] - 1, static_cast<int>(kMaxTriangles), "triangle count"); }

  static RasterInput case_input(const double* c) {
    RasterInput in;
    const int n = triangle_count(c);
    const int encoding = index_in(c[12], static_cast<int>(depth_encoding_names.size()), "encoding");
    for (int i = 0; i < n; ++i) {
      std::vector<std::vector<mpq_class>> poly;
      for (int v = 0; v < 3; ++v) {
        const double* p = c + 14 + 9 * i + 3 * v;
        poly.push_back({mpq_class(p[0]), mpq_class(p[1]), mpq_class(p[2])});
      }
      in.scene.polygons.push_back(std::move(poly));
    }
    in.frame = raster_camera::frame({c[0], c[1], c[2]}, {c[3], c[4], c[5]}, {c[6], c[7], c[8]}, c[9], kCaseSize, kCaseSize);
    in.setup.encoding = static_cast<DepthEncoding>(encoding);
    in.setup.format = DepthFormat::exact;
    in.setup.near_ = mpq_class(c[10]);
    in.setup.far_ = mpq_class(c[11]);
    depth::validate(in.setup);
    return in;
  }

  template <class K>
  Answer run(const K& k, const double* c) const {
    const RasterInput in = case_input(c);
    const RasterResult r = with_compute(own_compute<K>(), [&](const auto& cc) { return run_raster(k, cc, in, nullptr); });
    return {r.ids, r.coverage};
  }

  json answer_json(const Answer& a) const {
    json j = {{"ids", a.ids}};
    if (a.coverage) j["coverage"] = *a.coverage;
    return j;
  }
  Answer parse_answer(const json& a) const {
    Answer out;
    const json& ids = spec::answer_member(a, "ids");
    if (!ids.is_array()) throw Error(ErrorCode::bad_argument, "answer: \"ids\" must be an array");
    for (const auto& v : ids) {
      if (!v.is_number_integer()) throw Error(ErrorCode::bad_argument, "answer: \"ids\" holds integers");
      out.ids.push_back(v.get<long>());
    }
    if (a.contains("coverage") && a["coverage"].is_array()) {
      std::vector<int> cov;
      for (const auto& v : a["coverage"]) cov.push_back(v.is_number_integer() ? v.get<int>() : 0);
      if (cov.size() == out.ids.size()) out.coverage = std::move(cov);
    }
    return out;
  }

  // Per pixel: fewer covering pieces than exact is a pixel-gap, more a double-cover; a
  // different winner is a wrong-visible-pixel, and also a z-fight when the coverage count
  // was right and at least two pieces covered the sample (the depth test chose among them
  // wrongly; with one piece, a different winner is a sample given to the neighbouring
  // triangle: coverage, not depth). Without coverage counts (a subject that omits them) an
  // empty pixel that the exact answer fills is a pixel-gap, and z-fight is not told apart.
  std::uint32_t judge(const double*, const Answer& got, const Answer& exact) const {
    if (got.ids.size() != exact.ids.size()) return tags.bit(tags::wrong_visible_pixel);
    std::uint32_t m = 0;
    for (std::size_t p = 0; p < exact.ids.size(); ++p) {
      bool coverage_right = true;
      if (got.coverage && exact.coverage) {
        const int g = (*got.coverage)[p], e = (*exact.coverage)[p];
        if (g < e) m |= tags.bit(tags::pixel_gap);
        if (g > e) m |= tags.bit(tags::double_cover);
        coverage_right = g == e;
      } else if (got.ids[p] < 0 && exact.ids[p] >= 0) {
        m |= tags.bit(tags::pixel_gap);
        coverage_right = false;
      }
      if (got.ids[p] != exact.ids[p]) {
        m |= tags.bit(tags::wrong_visible_pixel);
        // A depth test chose: at least two pieces covered the sample, as many as exactly.
        const bool depth_decided = got.coverage && exact.coverage && (*exact.coverage)[p] >= 2;
        if (coverage_right && depth_decided && got.ids[p] >= 0 && exact.ids[p] >= 0) m |= tags.bit(tags::z_fight);
      }
    }
    return m;
  }
};

// ---- occlusion_query ----------------------------------------------------------------------------
// The exact answer is fuzz/occlusion_oracle.hpp (a rational ray per pixel centre). A kernel's
// row runs the case's method with coverage in the kernel and distances in its own arithmetic
// (as raster's rows do); `hzb` must never false-cull under exact kernels (the libFuzzer
// invariant), `raycast-buffer` false-culls by design, and both are measured for missed-cull.

enum class OcclusionMethod { hzb, raycast_buffer };
constexpr std::array<const char*, 2> occlusion_method_names = {"hzb", "raycast-buffer"};

struct OcclusionInput {
  io::SceneInput occluders, object;
  raster_camera::Frame frame;
  mpq_class near_, far_;
  OcclusionMethod method = OcclusionMethod::hzb;
  int resolution = 1;
};

// An axis-aligned box as six quads (each face's corners in cyclic order; corner m has the
// high x when bit 0 is set, the high y for bit 1, the high z for bit 2).
io::SceneInput box_scene(const std::vector<mpq_class>& lo, const std::vector<mpq_class>& hi) {
  static constexpr int faces[6][4] = {{0, 2, 6, 4}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 5, 7, 6}};
  io::SceneInput s;
  for (const auto& f : faces) {
    std::vector<std::vector<mpq_class>> quad;
    for (int m : f) quad.push_back({(m & 1 ? hi : lo)[0], (m & 2 ? hi : lo)[1], (m & 4 ? hi : lo)[2]});
    s.polygons.push_back(std::move(quad));
  }
  return s;
}

template <Kernel K, Kernel C>
OcclusionAnswer run_occlusion(const K& k, const C& c, const OcclusionInput& in, bool* inexact) {
  io::Converter<K> ck{k};
  io::Converter<C> cc{c};
  const auto occ = io::to_kernel(ck, in.occluders), obj = io::to_kernel(ck, in.object);
  const auto occ_c = io::to_kernel(cc, in.occluders), obj_c = io::to_kernel(cc, in.object);
  const auto near_k = ck(in.near_);
  const auto near_c = cc(in.near_), far_c = cc(in.far_);
  if (inexact) *inexact = ck.inexact;
  RasterOptions options;
  options.max_work = limits::raster_work;
  const auto cam = kernel_camera(k, in.frame);
  const auto cam_c = kernel_camera(c, in.frame);
  if (in.method == OcclusionMethod::raycast_buffer)
    return raycast_buffer_query(k, c, occ, occ_c, obj, obj_c, cam, cam_c, near_k, near_c, far_c, in.resolution, options);
  const auto pyramid = build_hzb(k, c, occ, occ_c, cam, cam_c, near_k, near_c, far_c, options);
  return hzb_query(k, c, pyramid, obj, obj_c, cam, cam_c, near_k, near_c, far_c);
}

constexpr std::size_t kMaxOccluders = 8, kMaxObjectTriangles = 4;

struct OcclusionQuerySpec {
  using Answer = OcclusionAnswer;
  // eye, target, up (9), fov, near, far, method, resolution, occluder count, object triangle
  // count (0: the box), occluders (72), box min and max (6), object triangles (36).
  static constexpr std::size_t kOccluders = 16, kBox = kOccluders + 9 * kMaxOccluders, kObject = kBox + 6;
  static constexpr std::size_t case_size = kObject + 9 * kMaxObjectTriangles;
  static constexpr auto tags = spec::tag_table(tags::false_cull, tags::missed_cull, tags::non_finite);

  std::string name() const { return "occlusion_query"; }
  std::string summary() const {
    return "whether an object may be visible past occluders: sightline's conservative hierarchical Z (hzb) or Godot 4's coarse ray-cast buffer";
  }
  spec::Metadata metadata() const {
    spec::Metadata m;
    m.section = kSection;
    m.cost = Op::Cost::scene;
    m.exact_under_exact_kernels = false;  // raycast-buffer false-culls and hzb misses culls in exact arithmetic
    return m;
  }
  json example() const {
    auto quad = [](double x0, double x1, double d) {
      return json::array({json::array({{x0 * d, -2 * d, -d}, {x1 * d, -2 * d, -d}, {x1 * d, 2 * d, -d}}),
                          json::array({{x0 * d, -2 * d, -d}, {x1 * d, 2 * d, -d}, {x0 * d, 2 * d, -d}})});
    };
    // A gap 0.02 wide (on the plane at distance 1) around x = 1/8, the centres of column 4.
    json polys = quad(-2, 0.115, 4);
    for (auto& t : quad(0.135, 2, 4)) polys.push_back(t);
    json r = example_camera(8);
    r["occluders"] = {{"polygons", polys}};
    r["object"] = {{"min", {-2, -2, -12}}, {"max", {2, 2, -10}}};
    r["method"] = "raycast-buffer", r["resolution"] = 2;
    return r;
  }

  static OcclusionInput read(io::Args& req) {
    OcclusionInput in;
    in.occluders = io::parse_scene(req, "occluders", limits::raster_polygons);
    const json& object = req.input("object");
    if (object.is_object() && (object.contains("min") || object.contains("max"))) {
      io::Args& box = req.object("object");
      const auto lo = io::parse_coordinates(box.input("min"), 3, "object.min"), hi = io::parse_coordinates(box.input("max"), 3, "object.max");
      for (int a = 0; a < 3; ++a)
        if (lo[a] > hi[a]) throw Error(ErrorCode::bad_argument, "object: the box's min exceeds its max in coordinate " + std::to_string(a));
      in.object = box_scene(lo, hi);
    } else {
      in.object = io::parse_scene(req, "object", limits::raster_polygons);
    }
    in.frame = raster_camera::read_frame(req);
    in.near_ = io::parse_number(req.input("near"), "near");
    in.far_ = io::parse_number(req.input("far"), "far");
    if (sgn(in.near_) <= 0) throw Error(ErrorCode::bad_argument, "near: the near distance must be positive");
    if (in.far_ <= in.near_) throw Error(ErrorCode::bad_argument, "far: the far distance must exceed the near distance");
    in.method = req.choice("method", "hzb", {"hzb", "raycast-buffer"}) == "hzb" ? OcclusionMethod::hzb : OcclusionMethod::raycast_buffer;
    in.resolution = static_cast<int>(req.integer("resolution", 1, 1, limits::raster_side));
    if (in.method == OcclusionMethod::hzb && in.resolution != 1)
      throw Error(ErrorCode::bad_argument,
                  "resolution: hzb reads the full-resolution buffer (it is conservative only there); a coarser buffer is the raycast-buffer method's");
    return in;
  }

  json eval(io::Args& req, const KernelSpec& kernel) const {
    const OcclusionInput in = read(req);
    return with_kernel(kernel, [&](const auto& k) {
      bool inexact = false;
      using K = std::decay_t<decltype(k)>;
      const Answer a = with_compute(own_compute<K>(), [&](const auto& c) { return run_occlusion(k, c, in, &inexact); });
      json j = answer_json(a);
      if (inexact) j["inexact_input"] = true;
      return j;
    });
  }

  // Each geometry under each method (method/geometry), so that a campaign's table gives
  // every method's false-cull and missed-cull rates apart.
  static constexpr std::array<const char*, 4> geometries = {"sub-pixel-gap", "grazing-silhouette", "near-coplanar", "unbroken-occluder"};
  std::vector<std::string> families() const {
    std::vector<std::string> f;
    for (const char* m : occlusion_method_names)
      for (const char* g : geometries) f.push_back(std::string(m) + "/" + g);
    return f;
  }

  void generate(std::size_t method_and_family, Rng& rng, double* c) const {
    std::fill(c, c + case_size, 0.0);
    // The camera looks down -z from the origin, 90 degrees: a sample's plane-at-1 coordinate
    // is (2i + 1 - 16) / 16 times tan(45 degrees) as double rounds it.
    c[5] = -1, c[7] = 1, c[9] = 90, c[10] = 0.5, c[11] = 1e4;
    const bool raycast = method_and_family >= geometries.size();
    const std::size_t family = method_and_family % geometries.size();
    c[12] = raycast ? 1 : 0;
    c[13] = raycast ? double(rng.uniform_int(2, 4)) : 1;
    const double tan45 = std::tan(std::numbers::pi / 4);
    const double pixel = 2.0 / kCaseSize * tan45;
    auto sample = [&](int i) { return double(2 * i + 1 - kCaseSize) / kCaseSize * tan45; };
    // Rows instead of columns for half of the cases (x and y swapped throughout).
    const bool transpose = family != 3 && rng.uniform_int(0, 1) == 1;
    int occluders = 0;
    auto put = [&](double* p, double sx, double sy, double depth) {
      if (transpose) std::swap(sx, sy);
      p[0] = sx * depth, p[1] = sy * depth, p[2] = -depth;
    };
    auto triangle = [&](const std::array<std::array<double, 3>, 3>& t) {  // screen x, screen y, depth
      double* p = c + kOccluders + 9 * occluders++;
      for (int v = 0; v < 3; ++v) put(p + 3 * v, t[v][0], t[v][1], t[v][2]);
    };
    auto quad = [&](double x0, double x1, double y0, double y1, double depth) {
      triangle({{{x0, y0, depth}, {x1, y0, depth}, {x1, y1, depth}}});
      triangle({{{x0, y0, depth}, {x1, y1, depth}, {x0, y1, depth}}});
    };
    // The object's box: its front face (at `front`) spans the screen rectangle given.
    auto box = [&](double x0, double x1, double y0, double y1, double front, double back) {
      double lo[3], hi[3];
      put(lo, x0, y0, front), put(hi, x1, y1, front);
      for (int a = 0; a < 2; ++a)
        if (lo[a] > hi[a]) std::swap(lo[a], hi[a]);
      lo[2] = -back, hi[2] = -front;
      std::copy(lo, lo + 3, c + kBox), std::copy(hi, hi + 3, c + kBox + 3);
    };
    const double depth = std::ldexp(1.0 + rng.uniform(0, 1), static_cast<int>(rng.uniform_int(0, 6)));
    if (family == 0) {
      // Two occluders with a gap narrower than a pixel between them, near a sample column
      // (containing it or not); a box behind, seen (or not) through the gap.
      const double centre = sample(static_cast<int>(rng.uniform_int(2, 13))) + pixel * rng.uniform(-0.6, 0.6);
      const double half = pixel * rng.uniform(0.05, 0.95) / 2;
      quad(-3, centre - half, -3, 3, depth);
      quad(centre + half, 3, -3, 3, depth);
      const double behind = depth * rng.uniform(1.5, 4);
      box(centre - 0.3, centre + 0.3, -0.3, 0.3, behind, behind * 1.5);
    } else if (family == 1) {
      // An occluder whose right edge runs within 2^-k pixel of a sample column; a box behind
      // whose right silhouette is within 2^-k pixel of it: a sliver that holds a centre or not.
      auto near_zero = [&] {
        const int pick = static_cast<int>(rng.uniform_int(0, 2));
        return pick == 0 ? 0.0 : (pick == 1 ? 1 : -1) * pixel * std::ldexp(1.0, -static_cast<int>(rng.uniform_int(1, 40)));
      };
      const double edge = sample(static_cast<int>(rng.uniform_int(8, 13))) + near_zero();
      quad(-3, edge, -3, 3, depth);
      const double behind = depth * rng.uniform(1.5, 4);
      box(edge - 0.5, edge + near_zero(), -0.3, 0.3, behind, behind * 1.5);
    } else if (family == 2) {
      // An occluder over the frame, tilted by ~2^-k, and an object whose front face is 2^-k
      // nearer or farther (a box, or the face alone as two triangles).
      const double tilt = rng.uniform(-1, 1) * std::ldexp(1.0, -static_cast<int>(rng.uniform_int(8, 40)));
      triangle({{{-3, -3, depth * (1 - 3 * tilt)}, {3, -3, depth * (1 + 3 * tilt)}, {3, 3, depth * (1 + 3 * tilt)}}});
      triangle({{{-3, -3, depth * (1 - 3 * tilt)}, {3, 3, depth * (1 + 3 * tilt)}, {-3, 3, depth * (1 - 3 * tilt)}}});
      const double front = depth * (1 + (rng.uniform_int(0, 1) ? 1 : -1) * std::ldexp(1.0, -static_cast<int>(rng.uniform_int(8, 40))));
      const double bx = rng.uniform(-0.6, 0.6), by = rng.uniform(-0.6, 0.6), r = rng.uniform(0.1, 0.3);
      if (rng.uniform_int(0, 1) == 0) {
        box(bx - r, bx + r, by - r, by + r, front, front * 1.5);
      } else {
        double* t = c + kObject;
        const double s[4][2] = {{bx - r, by - r}, {bx + r, by - r}, {bx + r, by + r}, {bx - r, by + r}};
        for (int v = 0; v < 3; ++v) put(t + 3 * v, s[v][0], s[v][1], front);
        for (int v = 0; v < 3; ++v) put(t + 9 + 3 * v, s[v == 0 ? 0 : v + 1][0], s[v == 0 ? 0 : v + 1][1], front);
        c[15] = 2;
      }
    } else {
      // A 2 x 2 grid of quads (8 triangles sharing edges along a sample column and row) over
      // the frame on a slightly tilted plane; a box behind it: hidden everywhere.
      const double tx = rng.uniform(-0.04, 0.04), ty = rng.uniform(-0.04, 0.04);
      const double xs[3] = {-2, sample(static_cast<int>(rng.uniform_int(3, 12))), 2};
      const double ys[3] = {-2, sample(static_cast<int>(rng.uniform_int(3, 12))), 2};
      auto corner = [&](int gi, int gj) { return std::array<double, 3>{xs[gi], ys[gj], depth * (1 + tx * xs[gi] + ty * ys[gj])}; };
      for (int gi = 0; gi < 2; ++gi)
        for (int gj = 0; gj < 2; ++gj) {
          triangle({corner(gi, gj), corner(gi + 1, gj), corner(gi + 1, gj + 1)});
          triangle({corner(gi, gj), corner(gi + 1, gj + 1), corner(gi, gj + 1)});
        }
      const double behind = depth * rng.uniform(1.3, 3);
      const double bx = rng.uniform(-0.8, 0.8), by = rng.uniform(-0.8, 0.8), r = rng.uniform(0.05, 0.4);
      box(bx - r, bx + r, by - r, by + r, behind, behind * 1.5);
    }
    c[14] = occluders;
  }

  // A case that no generator made (libFuzzer's bytes, a shrunk case) is checked first:
  // Error(bad_argument), which blames no kernel, for a count, index or box out of range.

  static OcclusionInput case_input(const double* c) {
    OcclusionInput in;
    in.method = static_cast<OcclusionMethod>(index_in(c[12], 2, "method"));
    in.resolution = 1 + index_in(c[13] - 1, 8, "resolution");
    if (in.method == OcclusionMethod::hzb && in.resolution != 1) throw Error(ErrorCode::bad_argument, "resolution: hzb takes 1");
    const int occluders = index_in(c[14], int(kMaxOccluders) + 1, "occluder count");
    const int object = index_in(c[15], int(kMaxObjectTriangles) + 1, "object triangle count");
    auto triangles = [](const double* t, int n) {
      io::SceneInput s;
      for (int i = 0; i < n; ++i) {
        std::vector<std::vector<mpq_class>> poly;
        for (int v = 0; v < 3; ++v) {
          const double* p = t + 9 * i + 3 * v;
          if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) throw Error(ErrorCode::bad_argument, "vertex: not finite");
          poly.push_back({mpq_class(p[0]), mpq_class(p[1]), mpq_class(p[2])});
        }
        s.polygons.push_back(std::move(poly));
      }
      return s;
    };
    in.occluders = triangles(c + kOccluders, occluders);
    if (object > 0) {
      in.object = triangles(c + kObject, object);
    } else {
      std::vector<mpq_class> lo, hi;
      for (int a = 0; a < 3; ++a) {
        if (!std::isfinite(c[kBox + a]) || !std::isfinite(c[kBox + 3 + a]) || c[kBox + a] > c[kBox + 3 + a])
          throw Error(ErrorCode::bad_argument, "object: not a box");
        lo.push_back(mpq_class(c[kBox + a])), hi.push_back(mpq_class(c[kBox + 3 + a]));
      }
      in.object = box_scene(lo, hi);
    }
    for (int i = 0; i < 12; ++i)
      if (!std::isfinite(c[i])) throw Error(ErrorCode::bad_argument, "camera: not finite");
    in.frame = raster_camera::frame({c[0], c[1], c[2]}, {c[3], c[4], c[5]}, {c[6], c[7], c[8]}, c[9], kCaseSize, kCaseSize);
    in.near_ = mpq_class(c[10]), in.far_ = mpq_class(c[11]);
    if (!(c[10] > 0) || !(c[11] > c[10])) throw Error(ErrorCode::bad_argument, "near, far: not a depth range");
    return in;
  }

  json request(const double* c) const {
    const int occluders = std::isfinite(c[14]) ? static_cast<int>(std::clamp(c[14], 0.0, double(kMaxOccluders))) : 0;
    const int object = std::isfinite(c[15]) ? static_cast<int>(std::clamp(c[15], 0.0, double(kMaxObjectTriangles))) : 0;
    json occ = json::array(), obj = json::array();
    for (int i = 0; i < occluders; ++i) occ.push_back(spec::hex_points(c + kOccluders + 9 * i, 3, 3));
    for (int i = 0; i < object; ++i) obj.push_back(spec::hex_points(c + kObject + 9 * i, 3, 3));
    const int method = std::isfinite(c[12]) ? static_cast<int>(std::clamp(c[12], 0.0, 1.0)) : 0;
    const long long resolution = std::isfinite(c[13]) ? static_cast<long long>(std::clamp(c[13], 1.0, 8.0)) : 1;
    json r = case_camera(c);
    r["occluders"] = {{"polygons", occ}};
    r["far"] = hexfloat(c[11]);
    r["method"] = occlusion_method_names[static_cast<std::size_t>(method)], r["resolution"] = resolution;
    if (object > 0) r["object"] = {{"polygons", obj}};
    else r["object"] = {{"min", spec::hex_point(c + kBox, 3)}, {"max", spec::hex_point(c + kBox + 3, 3)}};
    return r;
  }

  template <class K>
  Answer run(const K& k, const double* c) const {
    const OcclusionInput in = case_input(c);
    return with_compute(own_compute<K>(), [&](const auto& cc) { return run_occlusion(k, cc, in, nullptr); });
  }

  // The exact oracle; its `samples` is the number of pixel centres that see the object.
  Answer reference(const double* c) const {
    const OcclusionInput in = case_input(c);
    const auto truth = occlusion_oracle::exact_occlusion(in.occluders, in.object, in.frame, in.near_, in.far_);
    return {truth.visible, truth.visible_samples};
  }

  // The invariant libFuzzer asserts: hzb under the exact kernel, and under filtered (its
  // coverage certified, its distances exact), never culls what the oracle sees. A case's
  // numbers are doubles, so filtered receives them exactly. A case that no generator made (libFuzzer's bytes: an index out of range, a box
  // inside out) has no answer to check: its Error is the answer, as in a campaign.
  std::optional<std::string> invariant_violation(const double* c) const {
    const auto in = spec::attempt([&] { return case_input(c); });
    if (!in || in->method != OcclusionMethod::hzb) return std::nullopt;
    const ExactKernel e;
    const auto got = spec::attempt([&] { return run_occlusion(e, e, *in, nullptr); });
    const auto truth = spec::attempt([&] { return reference(c); });
    if (got && truth && !got->visible && truth->visible) return std::string("hzb culled an object that a pixel centre sees");
    const FilteredKernel f;
    const auto filtered = spec::attempt([&] { return run_occlusion(f, e, *in, nullptr); });
    if (filtered && truth && !filtered->visible && truth->visible)
      return std::string("hzb under filtered culled an object that a pixel centre sees");
    return std::nullopt;
  }

  json answer_json(const Answer& a) const { return {{"visible", a.visible}, {"samples", a.samples}}; }
  Answer parse_answer(const json& a) const {
    const json& v = spec::answer_member(a, "visible");
    if (!v.is_boolean()) throw Error(ErrorCode::bad_argument, "answer: \"visible\" must be a boolean");
    Answer out{v.get<bool>(), 0};
    if (a.contains("samples") && a["samples"].is_number_unsigned()) out.samples = a["samples"].get<std::size_t>();
    return out;
  }

  std::uint32_t judge(const double*, const Answer& got, const Answer& exact) const {
    if (!got.visible && exact.visible) return tags.bit(tags::false_cull);
    if (got.visible && !exact.visible) return tags.bit(tags::missed_cull);
    return 0;
  }
};

}  // namespace

void add_raster_ops(std::vector<OpPtr>& ops) {
  ops.push_back(make_spec_op(RasterSpec{}));
  ops.push_back(make_spec_op(OcclusionQuerySpec{}));
}

}  // namespace sightline
