// The exact oracle of occlusion queries (docs/depth.md, "Occlusion queries"): at every
// full-resolution pixel centre, the rational ray from the eye meets the object and the
// occluders; the object is visible at the centre when its nearest hit within [near, far]
// is strictly nearer than every occluder's hit there. Everything is GMP rationals on the
// request's numbers (the camera frame as the rasterizer receives it), and it shares no code
// with the culling methods: the line through the eye along d = (sx, sy, -1) in camera space
// meets the closed triangle (a, b, c) exactly when det(a, b, d), det(b, c, d), det(c, a, d)
// have no two opposite signs (and are not all zero), at distance D = n.a / n.d with
// n = (b - a) x (c - a); a line in the triangle's plane (n.d = 0) meets nothing, as the
// rasterizers (which skip edge-on triangles) agree.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include <gmpxx.h>

#include <sightline/fuzz/engine/scene_io.hpp>
#include <sightline/fuzz/ops/raster_ops.hpp>

namespace sightline::occlusion_oracle {

using Q = mpq_class;

struct Truth {
  bool visible = false;
  std::size_t visible_samples = 0;  // pixel centres where the object is visible
};

struct V3 {
  Q x, y, z;
};

inline Q det3(const V3& a, const V3& b, const V3& c) {
  return a.x * (b.y * c.z - b.z * c.y) - a.y * (b.x * c.z - b.z * c.x) + a.z * (b.x * c.y - b.y * c.x);
}

// Fan triangles of every polygon, in camera space: (p - eye).right, (p - eye).up, -(p - eye).forward.
inline std::vector<std::array<V3, 3>> camera_triangles(const io::SceneInput& scene, const raster_camera::Frame& f) {
  auto to_cam = [&](const std::vector<mpq_class>& p) {
    const Q wx = p[0] - Q(f.eye[0]), wy = p[1] - Q(f.eye[1]), wz = p[2] - Q(f.eye[2]);
    auto d = [&](const std::array<double, 3>& a) { return Q(wx * Q(a[0]) + wy * Q(a[1]) + wz * Q(a[2])); };
    return V3{d(f.right), d(f.up), Q(-d(f.forward))};
  };
  std::vector<std::array<V3, 3>> out;
  for (const auto& poly : scene.polygons)
    for (std::size_t i = 1; i + 1 < poly.size(); ++i) out.push_back({to_cam(poly[0]), to_cam(poly[i]), to_cam(poly[i + 1])});
  return out;
}

// The nearest distance D in [near, far] at which the line along d meets one of the triangles.
inline std::optional<Q> nearest_hit(const std::vector<std::array<V3, 3>>& tris, const V3& d, const Q& near_, const Q& far_) {
  std::optional<Q> best;
  for (const auto& t : tris) {
    const int s1 = sgn(det3(t[0], t[1], d)), s2 = sgn(det3(t[1], t[2], d)), s3 = sgn(det3(t[2], t[0], d));
    const bool has_pos = s1 > 0 || s2 > 0 || s3 > 0, has_neg = s1 < 0 || s2 < 0 || s3 < 0;
    if ((has_pos && has_neg) || (!has_pos && !has_neg)) continue;
    const V3 e1{t[1].x - t[0].x, t[1].y - t[0].y, t[1].z - t[0].z}, e2{t[2].x - t[0].x, t[2].y - t[0].y, t[2].z - t[0].z};
    const V3 n{e1.y * e2.z - e1.z * e2.y, e1.z * e2.x - e1.x * e2.z, e1.x * e2.y - e1.y * e2.x};
    const Q den = n.x * d.x + n.y * d.y + n.z * d.z;
    if (sgn(den) == 0) continue;
    const Q dist = (n.x * t[0].x + n.y * t[0].y + n.z * t[0].z) / den;
    if (dist < near_ || dist > far_) continue;
    if (!best || dist < *best) best = dist;
  }
  return best;
}

inline Q fraction(long num, long den) {
  Q q(num, den);
  q.canonicalize();
  return q;
}

// Per pixel centre of the frame's picture: the object visible strictly in front of every occluder.
inline Truth exact_occlusion(const io::SceneInput& occluders, const io::SceneInput& object, const raster_camera::Frame& f, const Q& near_,
                             const Q& far_) {
  const auto occ = camera_triangles(occluders, f), obj = camera_triangles(object, f);
  Truth truth;
  for (int j = 0; j < f.height; ++j)
    for (int i = 0; i < f.width; ++i) {
      const V3 d{fraction(2 * i + 1 - f.width, f.width) * Q(f.tan_x), fraction(f.height - 2 * j - 1, f.height) * Q(f.tan_y), Q(-1)};
      const auto o = nearest_hit(obj, d, near_, far_);
      if (!o) continue;
      const auto b = nearest_hit(occ, d, near_, far_);
      if (!b || *o < *b) ++truth.visible_samples;
    }
  truth.visible = truth.visible_samples > 0;
  return truth;
}

}  // namespace sightline::occlusion_oracle
