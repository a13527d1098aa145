// Occlusion culling through a coarse ray-cast depth buffer: the method Godot 4 ships
// (RaycastOcclusionCull, servers/rendering/renderer_scene_occlusion_cull.cpp: one Embree
// ray per pixel of a buffer `resolution` times smaller than the viewport, then an AABB
// test), modelled in sightline's kernels as the peer the occlusion_query op measures
// (docs/depth.md, "Occlusion queries").
//
// Buffer: ceil(w / r) x ceil(h / r) coarse pixels spanning the same frustum; each stores the
// distance D of the first occluder the ray through its centre meets, or nothing. The ray
// through a sample meets a triangle exactly when the triangle's projection covers the
// sample, so the buffer is the occluders rasterized (geom/depth/raster.hpp, `w` encoding)
// at the coarse size: one ray per coarse pixel.
// Test, as Godot does it: the object's axis-aligned box; when a corner is at or in front of
// the near plane the object is kept (visible); otherwise zmin = the smallest corner
// distance, and the object is culled when every coarse pixel its projected corners' screen
// rectangle overlaps stores a distance strictly smaller than zmin. (Beyond the far plane or
// outside the frustum it is culled, as Godot's frustum test does before.)
// Not conservative: a gap between occluders narrower than a coarse pixel, or one that no
// coarse centre falls in, is invisible to the buffer, so objects behind it are culled while
// full-resolution pixel centres see them (godotengine/godot issues 53288, 94210, 70516).
// With r = 1 and exact kernels it is conservative.
// Precision: comparisons and orient2d signs on constructed points (corners, samples, pixel
// bounds) in K; distances in C. Exact under exact kernels; rounded otherwise.
// Preconditions: resolution >= 1; far > near.
#pragma once

#include <cstddef>
#include <optional>
#include <type_traits>
#include <vector>

#include <sightline/geom/depth/hzb.hpp>
#include <sightline/geom/depth/raster.hpp>

namespace sightline {

template <Kernel K, Kernel C>
OcclusionAnswer raycast_buffer_query(const K& k, const C& c, const Scene<typename K::FT>& occluders, const Scene<typename C::FT>& occluders_c,
                                     const Scene<typename K::FT>& object, const Scene<typename C::FT>& object_c,
                                     const RasterCamera<typename K::FT>& camera, const RasterCamera<typename C::FT>& camera_c,
                                     const typename K::FT& near_k, const typename C::FT& near_c, const typename C::FT& far_c, int resolution,
                                     const RasterOptions& options = {}) {
  using FT = typename K::FT;
  using CT = typename C::FT;
  if (resolution < 1) throw Error(ErrorCode::bad_argument, "resolution: the coarse buffer's scale must be at least 1");
  if (c.compare(far_c, near_c) != Sign::positive) throw Error(ErrorCode::bad_argument, "far: the far distance must exceed the near distance");
  OcclusionAnswer answer{false, 0};

  // The object's axis-aligned box, its corners in K and in C.
  auto box_corners = [](const auto& kk, const auto& scene) {
    using P = std::decay_t<decltype(scene.polygons[0][0])>;
    std::optional<P> lo, hi;
    auto widen = [&](auto& l, auto& h, const auto& v) {
      if (kk.compare(v, l) == Sign::negative) l = v;
      if (kk.compare(v, h) == Sign::positive) h = v;
    };
    for (const auto& poly : scene.polygons)
      for (const auto& p : poly) {
        if (!lo) lo = p, hi = p;
        widen(lo->x, hi->x, p.x), widen(lo->y, hi->y, p.y), widen(lo->z, hi->z, p.z);
      }
    std::vector<P> corners;
    if (!lo) return corners;
    for (int m = 0; m < 8; ++m) corners.push_back({(m & 1 ? hi : lo)->x, (m & 2 ? hi : lo)->y, (m & 4 ? hi : lo)->z});
    return corners;
  };
  const auto corners = box_corners(k, object);
  const auto corners_c = box_corners(c, object_c);
  if (corners.empty()) return answer;
  std::optional<CT> zmin;
  for (const auto& p : corners_c) {
    const CT d = -detail::camera_point(camera_c, p).z;
    if (c.compare(d, near_c) != Sign::positive) return {true, 0};  // reaches the near plane: kept
    if (!zmin || c.compare(d, *zmin) == Sign::negative) zmin = d;
  }
  if (c.compare(*zmin, far_c) == Sign::positive) return answer;
  std::optional<FT> lo_x, hi_x, lo_y, hi_y;
  for (const auto& p : corners) {
    const Point3<FT> q = detail::camera_point(camera, p);
    const FT d = -q.z;
    if (k.sign(d) != Sign::positive) return {true, 0};  // K's arithmetic disagrees with C's: kept
    const FT x = q.x / d, y = q.y / d;
    if (!lo_x || k.compare(x, *lo_x) == Sign::negative) lo_x = x;
    if (!hi_x || k.compare(x, *hi_x) == Sign::positive) hi_x = x;
    if (!lo_y || k.compare(y, *lo_y) == Sign::negative) lo_y = y;
    if (!hi_y || k.compare(y, *hi_y) == Sign::positive) hi_y = y;
  }

  const int cw = (camera.width + resolution - 1) / resolution, ch = (camera.height + resolution - 1) / resolution;
  RasterCamera<FT> coarse = camera;
  RasterCamera<CT> coarse_c = camera_c;
  coarse.width = coarse_c.width = cw;
  coarse.height = coarse_c.height = ch;
  std::vector<std::optional<CT>> buffer;
  raster(k, c, occluders, occluders_c, coarse, coarse_c, RasterDepth<CT>{DepthEncoding::w, near_c, far_c}, near_k,
         UnroundedDepthStorage<C>{c}, options, &buffer);

  // Coarse pixel bounds on the plane at distance 1: column i spans [bx_i, bx_(i+1)] with
  // bx_i = (2i - cw) / cw tan_x; row j spans [by_(j+1), by_j] with by_j = (ch - 2j) / ch tan_y.
  auto bound = [&](int num, int count, const FT& half_extent) {
    return FT(FT(detail::small_integer(k, num) / detail::small_integer(k, count)) * half_extent);
  };
  for (int j = 0; j < ch; ++j) {
    if (k.compare(bound(ch - 2 * (j + 1), ch, camera.tan_y), *hi_y) == Sign::positive) continue;
    if (k.compare(bound(ch - 2 * j, ch, camera.tan_y), *lo_y) == Sign::negative) continue;
    for (int i = 0; i < cw; ++i) {
      if (k.compare(bound(2 * i - cw, cw, camera.tan_x), *hi_x) == Sign::positive) continue;
      if (k.compare(bound(2 * i + 2 - cw, cw, camera.tan_x), *lo_x) == Sign::negative) continue;
      ++answer.samples;
      const auto& stored = buffer[static_cast<std::size_t>(j) * static_cast<std::size_t>(cw) + static_cast<std::size_t>(i)];
      if (!stored || c.compare(*stored, *zmin) != Sign::negative) return {true, answer.samples};
    }
  }
  return answer;  // every overlapped coarse pixel is nearer (or the rectangle misses the frustum)
}

}  // namespace sightline
