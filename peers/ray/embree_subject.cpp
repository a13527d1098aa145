// Embree 3 as a subject of the ray ops (docs/peers.md): ray_triangle, first_hit,
// depth_complexity and the watertightness ops leak_moller_trumbore, leak_watertight and
// leak_exact (a count of the triangles a ray crosses in a closed mesh; embree issue 188:
// a ray through an edge two triangles share can hit both), and occlusion_query's
// raycast-buffer method (Godot 4's RaycastOcclusionCull, which casts its rays with Embree).
//
// Embree works in single precision: the request's coordinates are rounded to float, as a
// renderer that hands Embree its vertex buffers does. Scene polygons (convex) are fanned
// into triangles; `primitive` is the polygon's index. first_hit is rtcIntersect1 with
// tnear 0; a count is rtcIntersect1 with an intersection filter that counts every
// triangle it is called with (once per triangle) and rejects the hit, so traversal goes on.
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include <embree3/rtcore.h>

#include "../peer_io.hpp"

namespace {

using peers::json;
using peers::Point3;
using peers::Refusal;

RTCDevice device = nullptr;

struct Mesh {
  std::vector<Point3> vertices;
  std::vector<std::array<unsigned, 3>> triangles;
  std::vector<std::size_t> polygon_of;  // the scene polygon each triangle comes from
  std::size_t polygon_count = 0;
};

// A scene {"triangles": [[a, b, c]...]} or {"polygons": [[p...]...]}, the request's `key`.
Mesh scene_mesh(const json& request, const char* key = "scene") {
  const auto s = request.find(key);
  if (s == request.end() || !s->is_object()) throw Refusal("bad_argument", std::string(key) + ": expected an object");
  Mesh m;
  for (const auto& [key, polys] : s->items()) {
    if (key != "triangles" && key != "polygons") throw Refusal("bad_argument", "scene: unknown key \"" + key + "\"");
    if (!polys.is_array()) throw Refusal("bad_argument", "scene." + key + ": expected an array");
    for (std::size_t k = 0; k < polys.size(); ++k) {
      const json& poly = polys[k];
      if (!poly.is_array() || poly.size() < 3 || (key == "triangles" && poly.size() != 3))
        throw Refusal("wrong_arity", "scene." + key + ": a polygon needs at least three points (a triangle exactly three)");
      const auto first = static_cast<unsigned>(m.vertices.size());
      for (const auto& p : poly) m.vertices.push_back(peers::point<3>(p, "scene"));
      for (unsigned i = 1; i + 1 < poly.size(); ++i) {
        m.triangles.push_back({first, first + i, first + i + 1});
        m.polygon_of.push_back(m.polygon_count + k);
      }
    }
    m.polygon_count += polys.size();
  }
  if (m.triangles.empty()) throw Refusal("bad_argument", "scene: no polygons");
  return m;
}

// The hits one ray's filter saw: distinct triangles, and the ones to skip (backfaces).
struct Counter {
  std::set<unsigned> triangles;
  std::vector<bool> skip;
};
Counter* counting = nullptr;

void count_filter(const RTCFilterFunctionNArguments* args) {
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const unsigned prim = RTCHitN_primID(args->hit, args->N, i);
    if (!counting->skip[prim]) counting->triangles.insert(prim);
    args->valid[i] = 0;  // reject: traversal goes on to the next hit
  }
}

struct Scene {
  RTCScene scene = nullptr;
  explicit Scene(const Mesh& m, bool counting_filter) {
    scene = rtcNewScene(device);
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), m.vertices.size()));
    for (std::size_t i = 0; i < m.vertices.size(); ++i)
      for (int j = 0; j < 3; ++j) v[3 * i + j] = static_cast<float>(m.vertices[i][j]);
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), m.triangles.size()));
    for (std::size_t i = 0; i < m.triangles.size(); ++i)
      for (int j = 0; j < 3; ++j) idx[3 * i + j] = m.triangles[i][j];
    if (counting_filter) rtcSetGeometryIntersectFilterFunction(g, count_filter);
    rtcCommitGeometry(g);
    rtcAttachGeometry(scene, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(scene);
    if (rtcGetDeviceError(device) != RTC_ERROR_NONE) throw Refusal("internal", "Embree could not build the scene");
  }
  ~Scene() { rtcReleaseScene(scene); }
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  RTCRayHit cast(const Point3& o, const Point3& d) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh{};
    rh.ray.org_x = static_cast<float>(o[0]), rh.ray.org_y = static_cast<float>(o[1]), rh.ray.org_z = static_cast<float>(o[2]);
    rh.ray.dir_x = static_cast<float>(d[0]), rh.ray.dir_y = static_cast<float>(d[1]), rh.ray.dir_z = static_cast<float>(d[2]);
    rh.ray.tnear = 0;
    rh.ray.tfar = std::numeric_limits<float>::infinity();
    rh.ray.mask = ~0u;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene, &context, &rh);
    return rh;
  }
};

void only_keys(const json& r, std::initializer_list<const char*> keys) {
  for (const auto& [key, value] : r.items()) {
    bool known = key == "op";
    for (const char* k : keys) known = known || key == k;
    if (!known) throw Refusal("bad_argument", "unknown key \"" + key + "\"");
  }
}

// The hit's distance; null for a miss, and for a hit that Embree reports at an infinite
// distance (it does, for rays from near 2^48 in float), which the protocol cannot write:
// the hit itself is still Embree's answer and is judged.
json hit_t(const RTCRayHit& rh) {
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID || !std::isfinite(rh.ray.tfar)) return json(nullptr);
  return peers::hex(rh.ray.tfar);
}

json ray_triangle(const json& r) {
  only_keys(r, {"method", "origin", "direction", "triangle"});
  const auto tri = peers::points<3>(r, "triangle", 3);
  if (tri.size() != 3) throw Refusal("wrong_arity", "triangle: expected three points");
  const Mesh m{tri, {{0, 1, 2}}, {0}};
  const Scene scene(m, false);
  const auto rh = scene.cast(peers::point<3>(r.at("origin"), "origin"), peers::point<3>(r.at("direction"), "direction"));
  const bool hit = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
  return {{"ok", true}, {"hit", hit}, {"t", hit_t(rh)}};
}

json first_hit(const json& r) {
  only_keys(r, {"scene", "origin", "direction", "method"});
  const Mesh m = scene_mesh(r);
  const Scene scene(m, false);
  const Point3 o = peers::point<3>(r.at("origin"), "origin"), d = peers::point<3>(r.at("direction"), "direction");
  const auto rh = scene.cast(o, d);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return {{"ok", true}, {"hit", false}, {"primitive", nullptr}, {"t", nullptr}, {"point", nullptr}};
  json point = json::array();
  for (int j = 0; j < 3; ++j) point.push_back(peers::hex(static_cast<float>(o[j]) + rh.ray.tfar * static_cast<float>(d[j])));  // in float, as Embree's users do
  return {{"ok", true}, {"hit", true}, {"primitive", m.polygon_of[rh.hit.primID]}, {"t", hit_t(rh)}, {"point", point}};
}

json count(const json& r) {
  only_keys(r, {"scene", "origin", "direction", "method", "backfaces"});
  const Mesh m = scene_mesh(r);
  Counter c;
  c.skip.assign(m.triangles.size(), false);
  const Point3 d = peers::point<3>(r.at("direction"), "direction");
  if (const auto b = r.find("backfaces"); b != r.end()) {
    if (*b != "count" && *b != "ignore") throw Refusal("bad_argument", "backfaces: expected \"count\" or \"ignore\"");
    if (*b == "ignore")  // the geometric normal (b - a) x (c - a) along the ray, of the float vertices, in double
      for (std::size_t i = 0; i < m.triangles.size(); ++i) {
        double p[3][3];
        for (int v = 0; v < 3; ++v)
          for (int j = 0; j < 3; ++j) p[v][j] = static_cast<float>(m.vertices[m.triangles[i][v]][j]);
        const double u[3] = {p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]}, w[3] = {p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]};
        const double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
        c.skip[i] = n[0] * d[0] + n[1] * d[1] + n[2] * d[2] > 0;
      }
  }
  const Scene scene(m, true);
  counting = &c;
  scene.cast(peers::point<3>(r.at("origin"), "origin"), d);
  counting = nullptr;
  return {{"ok", true}, {"count", c.triangles.size()}};
}

// occlusion_query with method raycast-buffer: Godot 4's RaycastOcclusionCull as it ships,
// one Embree ray per pixel of a buffer `resolution` times smaller (through each coarse
// pixel's centre, from the eye, hits kept between the near and far planes), then the
// object's axis-aligned box culled when every coarse pixel its projected corners' rectangle
// overlaps holds an occluder nearer than the box's nearest corner (a box reaching the near
// plane is kept). The camera frame is computed in double as sightline's requests define it
// (docs/eval.md, raster); distances are camera-space depths (along the view direction).
// hzb is sightline's own method: refused.
json occlusion_query(const json& r) {
  only_keys(r, {"occluders", "object", "eye", "target", "up", "fov", "near", "far", "size", "method", "resolution"});
  if (r.value("method", std::string("hzb")) != "raycast-buffer") throw Refusal("unsupported", "method: this peer is Godot's raycast-buffer only");
  const auto num = [&](const char* key, double fallback) { return r.contains(key) ? peers::number(r.at(key), key) : fallback; };
  const Point3 eye = peers::point<3>(r.at("eye"), "eye"), target = peers::point<3>(r.at("target"), "target");
  const Point3 up0 = r.contains("up") ? peers::point<3>(r.at("up"), "up") : Point3{0, 1, 0};
  const double fov = num("fov", 60), near_ = num("near", 0), far_ = num("far", 0);
  const int resolution = r.value("resolution", 1);
  const json& size = r.at("size");
  const int w = size.at(0).get<int>(), h = size.at(1).get<int>();
  if (w < 1 || h < 1 || resolution < 1 || !(near_ > 0) || !(far_ > near_) || !(fov > 0 && fov < 180))
    throw Refusal("bad_argument", "size, resolution, near, far or fov out of range");
  auto sub = [](Point3 a, Point3 b) { return Point3{a[0] - b[0], a[1] - b[1], a[2] - b[2]}; };
  auto dot = [](Point3 a, Point3 b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  auto cross = [](Point3 a, Point3 b) { return Point3{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; };
  auto unit = [&](Point3 a) {
    const double l = std::hypot(a[0], a[1], a[2]);
    if (!(l > 0)) throw Refusal("degenerate", "camera: degenerate frame");
    return Point3{a[0] / l, a[1] / l, a[2] / l};
  };
  const Point3 forward = unit(sub(target, eye)), right = unit(cross(forward, up0)), up = cross(right, forward);
  const double tan_y = std::tan(fov * 3.14159265358979323846 / 360), tan_x = tan_y * w / h;
  // The object's box.
  Point3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  const json& object = r.at("object");
  if (object.is_object() && object.contains("min")) {
    lo = peers::point<3>(object.at("min"), "object.min"), hi = peers::point<3>(object.at("max"), "object.max");
  } else {
    json wrapped = {{"object", object}};
    for (const auto& p : scene_mesh(wrapped, "object").vertices)
      for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], p[a]), hi[a] = std::max(hi[a], p[a]);
  }
  double zmin = INFINITY, lo_x = INFINITY, hi_x = -INFINITY, lo_y = INFINITY, hi_y = -INFINITY;
  for (int m = 0; m < 8; ++m) {
    const Point3 c = sub(Point3{(m & 1 ? hi : lo)[0], (m & 2 ? hi : lo)[1], (m & 4 ? hi : lo)[2]}, eye);
    const double d = dot(c, forward);
    if (d <= near_) return {{"ok", true}, {"visible", true}, {"samples", 0}};
    zmin = std::min(zmin, d);
    lo_x = std::min(lo_x, dot(c, right) / d), hi_x = std::max(hi_x, dot(c, right) / d);
    lo_y = std::min(lo_y, dot(c, up) / d), hi_y = std::max(hi_y, dot(c, up) / d);
  }
  if (zmin > far_) return {{"ok", true}, {"visible", false}, {"samples", 0}};
  const Mesh m = scene_mesh(r, "occluders");
  const Scene scene(m, false);
  const int cw = (w + resolution - 1) / resolution, ch = (h + resolution - 1) / resolution;
  std::size_t samples = 0;
  for (int j = 0; j < ch; ++j) {
    if ((ch - 2.0 * (j + 1)) / ch * tan_y > hi_y || (ch - 2.0 * j) / ch * tan_y < lo_y) continue;
    for (int i = 0; i < cw; ++i) {
      if ((2.0 * i - cw) / cw * tan_x > hi_x || (2.0 * i + 2 - cw) / cw * tan_x < lo_x) continue;
      ++samples;
      const double x = (2.0 * i + 1 - cw) / cw * tan_x, y = (ch - 2.0 * j - 1) / ch * tan_y;
      const Point3 d{forward[0] + x * right[0] + y * up[0], forward[1] + x * right[1] + y * up[1], forward[2] + x * right[2] + y * up[2]};
      const double along = dot(d, forward);  // camera depth per unit of t
      RTCIntersectContext context;
      rtcInitIntersectContext(&context);
      RTCRayHit rh{};
      rh.ray.org_x = static_cast<float>(eye[0]), rh.ray.org_y = static_cast<float>(eye[1]), rh.ray.org_z = static_cast<float>(eye[2]);
      rh.ray.dir_x = static_cast<float>(d[0]), rh.ray.dir_y = static_cast<float>(d[1]), rh.ray.dir_z = static_cast<float>(d[2]);
      rh.ray.tnear = static_cast<float>(near_ / along);
      rh.ray.tfar = static_cast<float>(far_ / along);
      rh.ray.mask = ~0u;
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rtcIntersect1(scene.scene, &context, &rh);
      if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID || !(rh.ray.tfar * along < zmin)) return {{"ok", true}, {"visible", true}, {"samples", samples}};
    }
  }
  return {{"ok", true}, {"visible", false}, {"samples", samples}};
}

json answer(const json& r) {
  const auto op = r.find("op");
  if (op == r.end() || !op->is_string()) throw Refusal("bad_argument", "op: expected a string");
  const std::string name = *op;
  if (name == "ray_triangle") return ray_triangle(r);
  if (name == "first_hit") return first_hit(r);
  if (name == "depth_complexity" || name == "leak_moller_trumbore" || name == "leak_watertight" || name == "leak_exact") return count(r);
  if (name == "occlusion_query") return occlusion_query(r);
  throw Refusal("unknown_op", "this peer answers ray_triangle, first_hit, depth_complexity, leak_* and occlusion_query (raycast-buffer) only");
}

}  // namespace

int main(int argc, char** argv) {
  device = rtcNewDevice("threads=1");
  const auto v = rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_VERSION);  // e.g. 31305 for 3.13.5
  if (peers::version_only(argc, argv, "Embree " + std::to_string(v / 10000) + "." + std::to_string(v / 100 % 100) + "." + std::to_string(v % 100))) return 0;
  const int rc = peers::serve(answer);
  rtcReleaseDevice(device);
  return rc;
}
