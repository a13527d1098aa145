// Hierarchical Z occlusion culling (Greene, Kass & Miller 1993; docs/depth.md, "Occlusion
// queries"): a min/max pyramid over the occluders' full-resolution depth buffer, queried
// hierarchically with an object's screen footprint, answering `hidden` only when no pixel
// centre sees the object.
//
// Coverage, for occluders and objects alike, is geom/depth/certified_coverage.hpp's: the
// edge functions of the rasterizer (geom/depth/raster.hpp) with its top-left rule, filtered
// on K's rounded projections and decided in the compute kernel C where the filter cannot,
// so it is exact for the input whenever C is exact (every kernel's compute arithmetic but
// float's and double's: `filtered` included). A polygon with a vertex nearer than `near` is
// clipped at the near plane in C and decided in C alone.
//
// Build: each pixel stores the camera-space distance D, in C, of the nearest occluder whose
// triangle covers its centre by the top-left rule (the `w` encoding's depth), or nothing
// (infinitely far). Level l + 1 holds, per 2 x 2 block of level l, the nearest and the
// farthest stored distance (the farthest is "nothing" when some pixel below is empty). The
// pyramid only selects stored values: it adds no rounding.
//
// Query, for an object given as convex polygons:
//   - its triangles' screen rectangles (in C) bound the centres it can cover;
//   - zmin = max(near, the smallest vertex distance) and zmax = the largest vertex distance
//     bound the distance of every point of the object in front of the near plane (D is
//     affine in camera space, and a point of a polygon is a convex combination of vertices);
//   - from the 1 x 1 level down, a texel whose pixels in the rectangle are all nearer than
//     zmin (its farthest < zmin) hides the object there; a texel whose nearest is beyond zmax
//     (or that holds no occluder) shows it wherever it covers a sample; otherwise its four
//     children are visited, and at a pixel the object is visible when one of its pieces
//     covers the centre (closed edge test: a centre on the object's boundary counts) at a
//     distance strictly smaller than the stored one, or where nothing is stored.
//
// Conservative whenever C is exact: a stored distance is the exact distance of the occluder
// at that centre (a centre that no occluder covers by the top-left rule stores nothing, so a
// centre on an occluder's right or bottom edge is never taken as occluded); every texel test
// compares bounds that hold exactly; the pixel test is the exact comparison at the centre.
// So `hidden` implies that no pixel centre sees the object strictly in front of every
// occluder, and an unbroken occluder (a mesh whose shared edges the top-left rule covers
// once) nearer than zmin culls it. With C = double or float32 (the double and float rows)
// the distances and the fallback signs are rounded: measured by the occlusion_query op
// (false-cull).
// Precision: decisions are certified_coverage.hpp's signs and C's comparisons of C's
// distances; exact when C is exact (inputs exact in K: the op's inexact-input flag says
// when they are not), rounded otherwise (measured, not bounded).
// Preconditions: 0 < near < far (a finite depth range); the samples, pyramid and cameras
// of one picture.
#pragma once

#include <algorithm>
#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

#include <sightline/geom/depth/certified_coverage.hpp>
#include <sightline/geom/depth/raster.hpp>

namespace sightline {

template <class FT>
struct DepthPyramid {
  struct Level {
    int width = 0, height = 0;
    // Per texel. farthest: nothing when a pixel below stores nothing (infinitely far);
    // nearest: nothing when every pixel below stores nothing.
    std::vector<std::optional<FT>> nearest, farthest;
  };
  std::vector<Level> levels;  // levels[0] is the full-resolution buffer, the last one is 1 x 1
};

// What an occlusion query answers: whether the object may be visible, and how many depth
// samples (texels and pixels) it read to decide.
struct OcclusionAnswer {
  bool visible = true;
  std::size_t samples = 0;
};

// The pyramid over a full-resolution buffer of distances (row-major from the top row).
template <Kernel C>
DepthPyramid<typename C::FT> build_depth_pyramid(const C& c, int width, int height, std::vector<std::optional<typename C::FT>> depths) {
  using CT = typename C::FT;
  if (width < 1 || height < 1 || depths.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height))
    throw Error(ErrorCode::bad_argument, "hzb: the depth buffer does not match the picture size");
  DepthPyramid<CT> p;
  p.levels.push_back({width, height, depths, std::move(depths)});
  while (p.levels.back().width > 1 || p.levels.back().height > 1) {
    const auto& below = p.levels.back();
    typename DepthPyramid<CT>::Level up;
    up.width = (below.width + 1) / 2, up.height = (below.height + 1) / 2;
    const std::size_t n = static_cast<std::size_t>(up.width) * static_cast<std::size_t>(up.height);
    up.nearest.resize(n), up.farthest.resize(n);
    for (int y = 0; y < up.height; ++y)
      for (int x = 0; x < up.width; ++x) {
        std::optional<CT> nearest, farthest;
        bool any_empty = false;
        for (int dy = 0; dy < 2; ++dy)
          for (int dx = 0; dx < 2; ++dx) {
            const int bx = 2 * x + dx, by = 2 * y + dy;
            if (bx >= below.width || by >= below.height) continue;  // beyond the picture: no pixel
            const std::size_t i = static_cast<std::size_t>(by) * static_cast<std::size_t>(below.width) + static_cast<std::size_t>(bx);
            if (const auto& v = below.nearest[i]; v && (!nearest || c.compare(*v, *nearest) == Sign::negative)) nearest = v;
            if (const auto& v = below.farthest[i]; !v) any_empty = true;
            else if (!farthest || c.compare(*v, *farthest) == Sign::positive) farthest = v;
          }
        const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(up.width) + static_cast<std::size_t>(x);
        up.nearest[i] = std::move(nearest);
        up.farthest[i] = any_empty ? std::nullopt : std::move(farthest);
      }
    p.levels.push_back(std::move(up));
  }
  return p;
}

// The centres and polygons of an occlusion test, in both arithmetics (certified_coverage.hpp):
// computed once per camera and reused by every query (bench/depth_bench.cpp descends a BVH).
template <Kernel K, Kernel C>
using HzbSamples = CertifiedSamples<K, C>;

template <Kernel K, Kernel C>
HzbSamples<K, C> hzb_samples(const K& k, const C& c, const RasterCamera<typename K::FT>& camera, const RasterCamera<typename C::FT>& camera_c) {
  if (camera.width < 1 || camera.height < 1 || camera.width != camera_c.width || camera.height != camera_c.height)
    throw Error(ErrorCode::bad_argument, "size: the picture needs at least one pixel");
  return certified_samples(k, c, camera, camera_c);
}

namespace detail {

// Whether the near distance is positive and the far one beyond it (both arithmetics), and
// the samples are those of a w x h picture.
template <Kernel K, Kernel C>
void check_hzb_input(const K& k, const C& c, const HzbSamples<K, C>& samples, int w, int h, const typename K::FT& near_k,
                     const typename C::FT& near_c, const typename C::FT& far_c) {
  if (samples.xs.size() != static_cast<std::size_t>(w) || samples.ys.size() != static_cast<std::size_t>(h))
    throw Error(ErrorCode::bad_argument, "hzb: the samples were made for another picture size");
  if (k.sign(near_k) != Sign::positive || c.sign(near_c) != Sign::positive)
    throw Error(ErrorCode::bad_argument, "near: the near distance must be positive");
  if (c.compare(far_c, near_c) != Sign::positive) throw Error(ErrorCode::bad_argument, "far: the far distance must exceed the near distance");
}

}  // namespace detail

// The pyramid of the occluders as `camera` sees them: each pixel stores the distance of the
// nearest occluder whose triangle covers its centre by the top-left rule, decided by
// certified_coverage.hpp (exact for the input when C is exact), the distance in C.
// Throws Error(limit_exceeded) beyond options.max_work sample tests.
template <Kernel K, Kernel C>
DepthPyramid<typename C::FT> build_hzb(const K& k, const C& c, const HzbSamples<K, C>& samples, const Scene<typename K::FT>& occluders,
                                       const Scene<typename C::FT>& occluders_c, const RasterCamera<typename K::FT>& camera,
                                       const RasterCamera<typename C::FT>& camera_c, const typename K::FT& near_k, const typename C::FT& near_c,
                                       const typename C::FT& far_c, const RasterOptions& options = {}) {
  using CT = typename C::FT;
  const int w = camera.width, h = camera.height;
  detail::check_hzb_input(k, c, samples, w, h, near_k, near_c, far_c);
  if (occluders.polygons.size() != occluders_c.polygons.size()) throw Error(ErrorCode::internal, "hzb: the two scenes differ");
  const RasterDepth<CT> range{DepthEncoding::w, near_c, far_c};
  const DepthRow<CT> row = depth_row(c, DepthEncoding::w, near_c, far_c);
  std::vector<std::optional<CT>> depths(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  std::vector<CertifiedTriangle<K, C>> triangles;
  std::size_t work = 0;
  for (std::size_t id = 0; id < occluders.polygons.size(); ++id) {
    const auto& poly_c = occluders_c.polygons[id];
    if (poly_c.size() < 3) continue;
    triangles.clear();
    certified_fan(k, c, camera, camera_c, occluders.polygons[id], poly_c, near_c, id, triangles);
    if (triangles.empty()) continue;
    const detail::TriangleDepth<C> depth_of(c, row, range, detail::camera_point(camera_c, poly_c[0]), detail::camera_point(camera_c, poly_c[1]),
                                            detail::camera_point(camera_c, poly_c[2]));
    for (const auto& t : triangles) {
      std::size_t i0, i1, j0, j1;
      certified_sample_range(c, samples, t, i0, i1, j0, j1);
      for (std::size_t j = j0; j < j1; ++j)
        for (std::size_t i = i0; i < i1; ++i) {
          if (++work > options.max_work)
            throw Error(ErrorCode::limit_exceeded, "hzb: more than " + std::to_string(options.max_work) +
                                                       " sample tests (occluder triangles times the pixels they span)");
          if (!t.covers(k, c, {samples.xs[i], samples.ys[j]}, k.max(samples.rx[i], samples.ry[j]), {samples.xs_c[i], samples.ys_c[j]}, false))
            continue;
          const auto v = depth_of.at(samples.xs_c[i], samples.ys_c[j]);
          if (!v) continue;  // beyond the far plane
          auto& held = depths[j * static_cast<std::size_t>(w) + i];
          if (!held || c.compare(*v, *held) == Sign::negative) held = *v;
        }
    }
  }
  return build_depth_pyramid(c, w, h, std::move(depths));
}

template <Kernel K, Kernel C>
DepthPyramid<typename C::FT> build_hzb(const K& k, const C& c, const Scene<typename K::FT>& occluders, const Scene<typename C::FT>& occluders_c,
                                       const RasterCamera<typename K::FT>& camera, const RasterCamera<typename C::FT>& camera_c,
                                       const typename K::FT& near_k, const typename C::FT& near_c, const typename C::FT& far_c,
                                       const RasterOptions& options = {}) {
  return build_hzb(k, c, hzb_samples(k, c, camera, camera_c), occluders, occluders_c, camera, camera_c, near_k, near_c, far_c, options);
}

struct HzbQueryOptions {
  // False: test every pixel of the footprint against the full-resolution buffer (the same
  // answer, without the pyramid: the baseline of bench/depth_bench.cpp).
  bool hierarchical = true;
};

// Whether `object` (convex polygons) may be visible past the occluders of `pyramid`, built
// by build_hzb with the same cameras, samples and range. Throws Error(non_finite_result) when
// C's arithmetic has no finite distance at a sample the object covers.
template <Kernel K, Kernel C>
OcclusionAnswer hzb_query(const K& k, const C& c, const DepthPyramid<typename C::FT>& pyramid, const HzbSamples<K, C>& samples,
                          const Scene<typename K::FT>& object, const Scene<typename C::FT>& object_c, const RasterCamera<typename K::FT>& camera,
                          const RasterCamera<typename C::FT>& camera_c, const typename K::FT& near_k, const typename C::FT& near_c,
                          const typename C::FT& far_c, const HzbQueryOptions& options = {}) {
  using CT = typename C::FT;
  const int w = camera.width, h = camera.height;
  detail::check_hzb_input(k, c, samples, w, h, near_k, near_c, far_c);
  if (pyramid.levels.empty() || pyramid.levels[0].width != w || pyramid.levels[0].height != h)
    throw Error(ErrorCode::bad_argument, "hzb: the pyramid was built for another picture size");
  if (object.polygons.size() != object_c.polygons.size()) throw Error(ErrorCode::internal, "hzb: the two objects differ");
  OcclusionAnswer answer{false, 0};

  const RasterDepth<CT> range{DepthEncoding::w, near_c, far_c};
  const DepthRow<CT> row = depth_row(c, DepthEncoding::w, near_c, far_c);
  std::vector<CertifiedTriangle<K, C>> pieces;
  std::vector<detail::TriangleDepth<C>> planes;
  std::optional<CT> zmin, zmax;
  for (std::size_t id = 0; id < object.polygons.size(); ++id) {
    const auto& poly_c = object_c.polygons[id];
    if (poly_c.size() < 3) continue;
    for (const auto& p : poly_c) {
      const CT d = -detail::camera_point(camera_c, p).z;
      if (!zmin || c.compare(d, *zmin) == Sign::negative) zmin = d;
      if (!zmax || c.compare(d, *zmax) == Sign::positive) zmax = d;
    }
    const std::size_t before = pieces.size();
    certified_fan(k, c, camera, camera_c, object.polygons[id], poly_c, near_c, planes.size(), pieces);
    if (pieces.size() == before) continue;
    planes.emplace_back(c, row, range, detail::camera_point(camera_c, poly_c[0]), detail::camera_point(camera_c, poly_c[1]),
                        detail::camera_point(camera_c, poly_c[2]));
  }
  if (pieces.empty()) return answer;  // nothing in front of the near plane
  if (c.compare(*zmin, near_c) == Sign::negative) zmin = near_c;
  if (c.compare(*zmin, far_c) == Sign::positive) return answer;  // wholly beyond the far plane

  // The centres inside the pieces' screen rectangle: columns [i0, i1), rows [j0, j1).
  std::size_t i0 = samples.xs.size(), i1 = 0, j0 = samples.ys.size(), j1 = 0;
  for (const auto& piece : pieces) {
    std::size_t a0, a1, b0, b1;
    certified_sample_range(c, samples, piece, a0, a1, b0, b1);
    if (a0 >= a1 || b0 >= b1) continue;
    i0 = std::min(i0, a0), i1 = std::max(i1, a1), j0 = std::min(j0, b0), j1 = std::max(j1, b1);
  }
  if (i0 >= i1 || j0 >= j1) return answer;  // no centre inside the footprint

  const auto& full = pyramid.levels[0];
  // At pixel (i, j): a piece covers the centre (closed) at a distance within the far plane
  // and, when `against_stored`, strictly nearer than the stored occluder (or nothing is stored).
  auto pixel_visible = [&](std::size_t i, std::size_t j, bool against_stored) {
    ++answer.samples;
    const auto& stored = full.farthest[j * static_cast<std::size_t>(w) + i];
    const auto rs = k.max(samples.rx[i], samples.ry[j]);
    for (const auto& piece : pieces) {
      if (!piece.covers(k, c, {samples.xs[i], samples.ys[j]}, rs, {samples.xs_c[i], samples.ys_c[j]}, true)) continue;
      const auto v = planes[piece.polygon].at(samples.xs_c[i], samples.ys_c[j]);
      if (!v) continue;  // beyond the far plane
      if (!against_stored || !stored || c.compare(*v, *stored) == Sign::negative) return true;
    }
    return false;
  };
  // Texel (tx, ty) of level l covers pixels [tx 2^l, (tx + 1) 2^l) x [ty 2^l, (ty + 1) 2^l).
  auto visit = [&](auto&& self, std::size_t level, std::size_t tx, std::size_t ty) -> bool {
    const std::size_t x0 = std::max(tx << level, i0), x1 = std::min((tx + 1) << level, i1);
    const std::size_t y0 = std::max(ty << level, j0), y1 = std::min((ty + 1) << level, j1);
    if (x0 >= x1 || y0 >= y1) return false;
    if (level == 0) return pixel_visible(tx, ty, true);
    ++answer.samples;
    const auto& l = pyramid.levels[level];
    const std::size_t t = ty * static_cast<std::size_t>(l.width) + tx;
    if (l.farthest[t] && c.compare(*l.farthest[t], *zmin) == Sign::negative) return false;  // every occluder here is nearer
    if (!l.nearest[t] || c.compare(*zmax, *l.nearest[t]) == Sign::negative) {
      // The object is nearer than every occluder here: visible wherever it covers a centre.
      for (std::size_t j = y0; j < y1; ++j)
        for (std::size_t i = x0; i < x1; ++i)
          if (pixel_visible(i, j, false)) return true;
      return false;
    }
    const auto& below = pyramid.levels[level - 1];
    for (std::size_t dy = 0; dy < 2; ++dy)
      for (std::size_t dx = 0; dx < 2; ++dx) {
        const std::size_t cx = 2 * tx + dx, cy = 2 * ty + dy;
        if (cx < static_cast<std::size_t>(below.width) && cy < static_cast<std::size_t>(below.height) && self(self, level - 1, cx, cy))
          return true;
      }
    return false;
  };
  if (!options.hierarchical) {
    for (std::size_t j = j0; j < j1 && !answer.visible; ++j)
      for (std::size_t i = i0; i < i1 && !answer.visible; ++i) answer.visible = pixel_visible(i, j, true);
    return answer;
  }
  answer.visible = visit(visit, pyramid.levels.size() - 1, 0, 0);
  return answer;
}


template <Kernel K, Kernel C>
OcclusionAnswer hzb_query(const K& k, const C& c, const DepthPyramid<typename C::FT>& pyramid, const Scene<typename K::FT>& object,
                          const Scene<typename C::FT>& object_c, const RasterCamera<typename K::FT>& camera,
                          const RasterCamera<typename C::FT>& camera_c, const typename K::FT& near_k, const typename C::FT& near_c,
                          const typename C::FT& far_c, const HzbQueryOptions& options = {}) {
  return hzb_query(k, c, pyramid, hzb_samples(k, c, camera, camera_c), object, object_c, camera, camera_c, near_k, near_c, far_c, options);
}

}  // namespace sightline
