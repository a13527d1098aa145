// Rasterization through a depth buffer (docs/depth.md, "Rasterization"): which triangle a
// GPU shows at each pixel centre, decided through kernel predicates, so that the same body
// measures float and double rasterizers and gives the exact picture under exact kernels.
//
// Pipeline, per scene triangle, in the coverage kernel K:
//   1. camera space: x = (p - eye)·right, y = (p - eye)·up, z = -(p - eye)·forward;
//   2. near-plane clipping at z = -near with the existing clipper (clip_near), fanned;
//   3. projection onto the plane at distance 1: (x / -z, y / -z) (a construction);
//   4. coverage of each sample (x_i, y_j) = ((2i + 1 - w) / w · tan_x, (h - 2j - 1) / h · tan_y)
//      by the three edge functions k.orient2d(a, b, s) with the top-left fill rule: a sample
//      on an edge belongs to the triangle when the edge is a top or a left edge, so two
//      triangles that share an edge cover each sample on it exactly once.
// Then, in the compute kernel C (the arithmetic a GPU's depth path uses):
//   5. the window depth v of the encoding (geom/depth/encoding.hpp) at each vertex and its
//      plane in screen space evaluated at the sample, as a GPU interpolates (1 / D instead
//      for the encodings that are not affine in screen space; the camera-space plane for a
//      triangle with a vertex behind the eye; see TriangleDepth), or as the DepthModel the
//      caller names computes it (geom/depth/llvmpipe_depth.hpp: Mesa llvmpipe's order);
//   6. fragments beyond the far plane are discarded;
//   7. the storage (the Storage policy: the value itself, or a depth format) and the depth
//      test: `less` for increasing encodings, `greater` for decreasing ones; a fragment
//      replaces the stored one only when strictly nearer (ties keep the earlier triangle, as
//      GL_LESS / GL_GREATER do).
//
// Precision: coverage is the sign of orient2d on constructed screen points, exact for the
// points as stored (kernel contract); the sample positions and the projected vertices are
// constructions, exact under exact kernels, rounded otherwise. A shared vertex projects to
// the same rounded point in every triangle (the same operations on the same input), so
// under `filtered` (exact signs of rounded points) shared edges never gap or double-cover;
// float and double decide orient2d in rounded arithmetic and can (measured by the raster op:
// pixel-gap, double-cover). The depth is a construction in C followed by comparisons
// through the storage's compare (exact on the stored values). The camera frame is an input:
// the caller rounds it once (a CPU's view matrix) and every kernel receives the same numbers.
// Preconditions: width, height >= 1; 0 < near; far > near for the finite encodings.
// Source: Pineda 1988 (edge functions); the top-left rule as Direct3D 10+ and Vulkan state it.
#pragma once

#include <algorithm>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <sightline/geom/clip/near_plane.hpp>
#include <sightline/geom/depth/encoding.hpp>
#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/point.hpp>
#include <sightline/geom/scene.hpp>
#include <sightline/predicates/error.hpp>
#include <sightline/predicates/sign.hpp>

namespace sightline {

// A perspective camera as a kernel's numbers: an orthonormal frame (rounded once by the
// caller) and the image's half extents at distance 1 (tan of half the field of view).
template <class FT>
struct RasterCamera {
  Point3<FT> eye;
  Vector3<FT> right, up, forward;
  FT tan_x, tan_y;
  int width = 1, height = 1;
};

template <class FT>
struct RasterDepth {
  DepthEncoding encoding = DepthEncoding::hyperbolic;
  FT near_, far_;  // far_ unused by the infinite encodings
};

// Stores window depths as they are and compares them with the compute kernel's compare:
// the depth buffer of the `exact` format.
template <Kernel C>
struct UnroundedDepthStorage {
  using Stored = typename C::FT;
  const C& c;
  Stored store(const typename C::FT& v) const { return v; }
  Sign compare(const Stored& a, const Stored& b) const { return c.compare(a, b); }
};

struct RasterOptions {
  std::size_t max_work = std::size_t(1) << 24;  // sample tests over all triangles (Error(limit_exceeded) beyond)
};

struct RasterResult {
  int width = 0, height = 0;
  std::vector<long> ids;       // row-major from the top row: the winning triangle, -1 for none
  std::vector<int> coverage;   // per pixel: how many triangle pieces covered the sample
  std::size_t work = 0;        // sample tests done
};

namespace detail {

template <class FT>
Point3<FT> camera_point(const RasterCamera<FT>& cam, const Point3<FT>& p) {
  const Vector3<FT> w = p - cam.eye;
  return {dot(w, cam.right), dot(w, cam.up), FT(-dot(w, cam.forward))};
}

// The integer n as a number of K, by doubling and adding ones: exact in every kernel for
// |n| < 2^24 (the picture's sides are at most a few thousand pixels).
template <Kernel K>
typename K::FT small_integer(const K& k, int n) {
  typename K::FT r = k.zero(), p = k.one();
  for (int m = n < 0 ? -n : n; m != 0; m >>= 1) {
    if (m & 1) r = r + p;
    p = p + p;
  }
  return n < 0 ? typename K::FT(-r) : r;
}

// Sample coordinates on the plane at distance 1: x_i = (2i + 1 - w) / w · tan_x for the
// columns, y_j = (h - 2j - 1) / h · tan_y for the rows (top row first).
template <Kernel K>
std::vector<typename K::FT> sample_positions(const K& k, int count, const typename K::FT& half_extent, bool descending) {
  using FT = typename K::FT;
  std::vector<FT> s;
  s.reserve(static_cast<std::size_t>(count));
  const FT n = small_integer(k, count);
  for (int i = 0; i < count; ++i) {
    const int num = descending ? count - 2 * i - 1 : 2 * i + 1 - count;
    s.push_back(FT(FT(small_integer(k, num) / n) * half_extent));
  }
  return s;
}

// The first sample index for which `before` fails (samples sorted so that it holds on a
// prefix): a bisection by kernel comparisons, no conversion of the bounds.
template <class FT, class Before>
std::size_t first_not(const std::vector<FT>& s, Before&& before) {
  return static_cast<std::size_t>(std::partition_point(s.begin(), s.end(), before) - s.begin());
}

// The top-left rule for edge p -> q of a positively oriented triangle (y up, interior on
// the left): a top edge is horizontal with the interior below it (it runs towards -x), a
// left edge runs downwards.
template <Kernel K>
bool top_left(const K& k, const Point2<typename K::FT>& p, const Point2<typename K::FT>& q) {
  const Sign dy = k.compare(q.y, p.y);
  return dy == Sign::negative || (dy == Sign::zero && k.compare(q.x, p.x) == Sign::negative);
}

template <Kernel K>
bool edge_covers(const K& k, const Point2<typename K::FT>& p, const Point2<typename K::FT>& q, const Point2<typename K::FT>& s) {
  const Sign e = k.orient2d(p, q, s);
  return e == Sign::positive || (e == Sign::zero && top_left(k, p, q));
}

// The depth of one triangle across the picture, in C's arithmetic. As a GPU does it when
// every vertex is in front of the eye: per-vertex values, then their plane in screen space
// evaluated at the sample, q = q0 + dq/dx (sx - x0) + dq/dy (sy - y0), where q is the
// window depth for the encodings that are affine in screen space (the hyperbolic ones:
// v = -a + b / D) and 1 / D for the others (linear, linear-complementary, w), whose window
// depth is then taken of D = 1 / q (perspective-correct interpolation). A triangle with a
// vertex at or behind the eye (its pieces were clipped) takes the plane instead:
// 1 / D = n·(sx, sy, -1) / n·a with n = (b - a) × (c - a). Exactly, every way gives the same
// value; rounded, they round differently.
template <Kernel C>
struct TriangleDepth {
  using FT = typename C::FT;
  const C& c;
  const DepthRow<FT>& row;
  const RasterDepth<FT>& range;
  bool interpolated = false, affine = false;
  FT x0, y0, q0, dqdx, dqdy;  // the screen-space plane (interpolated)
  Vector3<FT> n;              // the camera-space plane (otherwise), through a
  FT n_dot_a;

  TriangleDepth(const C& kernel, const DepthRow<FT>& r, const RasterDepth<FT>& d, const Point3<FT>& a, const Point3<FT>& b,
                const Point3<FT>& t)
      : c(kernel), row(r), range(d) {
    const DepthEncoding e = range.encoding;
    affine = !(e == DepthEncoding::linear || e == DepthEncoding::linear_complementary || e == DepthEncoding::w);
    interpolated = c.sign(a.z) == Sign::negative && c.sign(b.z) == Sign::negative && c.sign(t.z) == Sign::negative;
    if (interpolated) {
      const Point3<FT>* v[3] = {&a, &b, &t};
      FT xs[3], ys[3], qs[3];
      for (int i = 0; i < 3; ++i) {
        const FT distance = -v[i]->z;
        xs[i] = v[i]->x / distance, ys[i] = v[i]->y / distance;
        qs[i] = affine ? window_depth(c, row, distance) : FT(c.one() / distance);
      }
      const FT ex1 = xs[1] - xs[0], ey1 = ys[1] - ys[0], ex2 = xs[2] - xs[0], ey2 = ys[2] - ys[0];
      const FT eq1 = qs[1] - qs[0], eq2 = qs[2] - qs[0];
      const FT area = ex1 * ey2 - ex2 * ey1;
      if (c.sign(area) == Sign::zero) {
        interpolated = false;  // edge-on in C's arithmetic: the plane decides
      } else {
        x0 = xs[0], y0 = ys[0], q0 = qs[0];
        dqdx = FT(eq1 * ey2 - eq2 * ey1) / area;
        dqdy = FT(eq2 * ex1 - eq1 * ex2) / area;
      }
    }
    n = cross(b - a, t - a);
    n_dot_a = dot(n, Vector3<FT>{a.x, a.y, a.z});
  }

  // The window depth at sample (sx, sy), or nothing beyond the far plane. Throws
  // Error(non_finite_result) when C's arithmetic has no positive distance there.
  std::optional<FT> at(const FT& sx, const FT& sy) const {
    FT distance;
    if (interpolated) {
      const FT q = q0 + FT(dqdx * FT(sx - x0)) + FT(dqdy * FT(sy - y0));
      if (affine) return beyond_far(q) ? std::nullopt : std::optional<FT>(q);
      if (c.sign(q) != Sign::positive)
        throw Error(ErrorCode::non_finite_result, "raster: the interpolated 1/D of a covered sample is not positive in the compute arithmetic");
      distance = c.one() / q;
    } else {
      const FT num = dot(n, Vector3<FT>{sx, sy, FT(-c.one())});
      if (c.sign(num) == Sign::zero || c.sign(n_dot_a) == Sign::zero)
        throw Error(ErrorCode::non_finite_result, "raster: the depth of a covered sample is not finite in the compute arithmetic (the plane is edge-on)");
      distance = n_dot_a / num;
      if (c.sign(distance) != Sign::positive)
        throw Error(ErrorCode::non_finite_result, "raster: the depth of a covered sample is not positive in the compute arithmetic");
    }
    if (!is_infinite(range.encoding) && c.compare(distance, range.far_) == Sign::positive) return std::nullopt;
    const FT v = window_depth(c, row, distance);
    return beyond_far(v) && range.encoding != DepthEncoding::w ? std::nullopt : std::optional<FT>(v);
  }

  // Beyond the depth range [0, 1] that the window value of a finite encoding spans from near
  // to far (the depth clip a GPU applies); the infinite encodings and w have no far bound.
  bool beyond_far(const FT& v) const {
    if (is_infinite(range.encoding) || range.encoding == DepthEncoding::w) return false;
    return is_decreasing(range.encoding) ? c.sign(v) == Sign::negative : c.compare(v, c.one()) == Sign::positive;
  }
};

}  // namespace detail

// How raster() asks for a triangle's depth in C: constructed from the triangle's
// camera-space vertices, then asked at pixel (i, j) whose sample is (sx, sy). This one is
// TriangleDepth (a GPU in general); geom/depth/llvmpipe_depth.hpp has Mesa llvmpipe's.
template <Kernel C>
struct ScreenPlaneDepth : detail::TriangleDepth<C> {
  using FT = typename C::FT;
  ScreenPlaneDepth(const C& c, const DepthRow<FT>& row, const RasterDepth<FT>& range, const RasterCamera<FT>&, const Point3<FT>& a,
                   const Point3<FT>& b, const Point3<FT>& t)
      : detail::TriangleDepth<C>(c, row, range, a, b, t) {}
  std::optional<FT> at(std::size_t, std::size_t, const FT& sx, const FT& sy) const { return detail::TriangleDepth<C>::at(sx, sy); }
};

// Rasterizes `scene` (convex planar polygons, each fanned from its first vertex; a polygon's
// index is its id) as seen by `camera`, coverage in k and depth in c through `storage`.
// Throws Error(limit_exceeded) when the sample tests would exceed options.max_work,
// Error(bad_argument) for a picture size below 1 or a non-positive near distance. When
// `depths` is given it receives the stored depth of every pixel (row-major from the top
// row; nothing where no fragment was stored): the buffer a hierarchical Z is built from.
// DepthModel is how the depth is computed in C (ScreenPlaneDepth unless named).
template <template <Kernel> class DepthModel = ScreenPlaneDepth, Kernel K, Kernel C, class Storage>
RasterResult raster(const K& k, const C& c, const Scene<typename K::FT>& scene, const Scene<typename C::FT>& scene_c,
                    const RasterCamera<typename K::FT>& camera, const RasterCamera<typename C::FT>& camera_c,
                    const RasterDepth<typename C::FT>& range, const typename K::FT& near_k, const Storage& storage,
                    const RasterOptions& options = {}, std::vector<std::optional<typename Storage::Stored>>* depths = nullptr) {
  using FT = typename K::FT;
  using CT = typename C::FT;
  using Stored = typename Storage::Stored;
  if (camera.width < 1 || camera.height < 1) throw Error(ErrorCode::bad_argument, "size: the picture needs at least one pixel");
  if (k.sign(near_k) != Sign::positive) throw Error(ErrorCode::bad_argument, "near: the near distance must be positive");
  if (scene.polygons.size() != scene_c.polygons.size()) throw Error(ErrorCode::internal, "raster: the two scenes differ");
  const int w = camera.width, h = camera.height;
  const std::size_t pixels = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  RasterResult out{w, h, std::vector<long>(pixels, -1), std::vector<int>(pixels, 0), 0};
  std::vector<std::optional<Stored>> buffer(pixels);

  const auto xs = detail::sample_positions(k, w, camera.tan_x, false), ys = detail::sample_positions(k, h, camera.tan_y, true);
  const auto xs_c = detail::sample_positions(c, w, camera_c.tan_x, false), ys_c = detail::sample_positions(c, h, camera_c.tan_y, true);
  const DepthRow<CT> row = depth_row(c, range.encoding, range.near_, is_infinite(range.encoding) ? CT(range.near_ + c.one()) : range.far_);
  const bool decreasing = is_decreasing(range.encoding);
  const FT zn = -near_k;

  for (std::size_t id = 0; id < scene.polygons.size(); ++id) {
    const auto& poly = scene.polygons[id];
    const auto& poly_c = scene_c.polygons[id];
    if (poly.size() < 3) continue;
    std::vector<Point3<FT>> cam;
    for (const auto& p : poly) cam.push_back(detail::camera_point(camera, p));
    const auto clipped = clip_near(k, make_clip_polygon(k, cam), zn);  // closed: a vertex on the plane stays
    if (clipped.size() < 3) continue;
    std::vector<Point2<FT>> screen;
    for (const auto& v : clipped) {
      const FT depth = -v.point.z;
      screen.push_back({FT(v.point.x / depth), FT(v.point.y / depth)});
    }
    const DepthModel<C> depth_of(c, row, range, camera_c, detail::camera_point(camera_c, poly_c[0]), detail::camera_point(camera_c, poly_c[1]),
                                 detail::camera_point(camera_c, poly_c[2]));
    for (std::size_t f = 1; f + 1 < screen.size(); ++f) {
      Point2<FT> p0 = screen[0], p1 = screen[f], p2 = screen[f + 1];
      const Sign o = k.orient2d(p0, p1, p2);
      if (o == Sign::zero) continue;  // edge-on: covers no sample
      if (o == Sign::negative) std::swap(p1, p2);
      const FT* lo_x = &p0.x;
      const FT* hi_x = &p0.x;
      const FT* lo_y = &p0.y;
      const FT* hi_y = &p0.y;
      for (const Point2<FT>* q : {&p1, &p2}) {
        if (k.compare(q->x, *lo_x) == Sign::negative) lo_x = &q->x;
        if (k.compare(q->x, *hi_x) == Sign::positive) hi_x = &q->x;
        if (k.compare(q->y, *lo_y) == Sign::negative) lo_y = &q->y;
        if (k.compare(q->y, *hi_y) == Sign::positive) hi_y = &q->y;
      }
      // The first column at or right of the box, the first row at or below its top.
      const std::size_t i0 = detail::first_not(xs, [&](const FT& x) { return k.compare(x, *lo_x) == Sign::negative; });
      const std::size_t j0 = detail::first_not(ys, [&](const FT& y) { return k.compare(y, *hi_y) == Sign::positive; });
      for (std::size_t j = j0; j < ys.size() && k.compare(ys[j], *lo_y) != Sign::negative; ++j) {
        for (std::size_t i = i0; i < xs.size() && k.compare(xs[i], *hi_x) != Sign::positive; ++i) {
          if (++out.work > options.max_work)
            throw Error(ErrorCode::limit_exceeded, "raster: more than " + std::to_string(options.max_work) +
                                                       " sample tests (triangles times the pixels they span)");
          const Point2<FT> s{xs[i], ys[j]};
          if (!detail::edge_covers(k, p0, p1, s) || !detail::edge_covers(k, p1, p2, s) || !detail::edge_covers(k, p2, p0, s)) continue;
          const std::size_t pixel = j * static_cast<std::size_t>(w) + i;
          ++out.coverage[pixel];
          const auto v = depth_of.at(i, j, xs_c[i], ys_c[j]);
          if (!v) continue;
          Stored stored = storage.store(*v);
          auto& held = buffer[pixel];
          const Sign cmp = held ? storage.compare(stored, *held) : (decreasing ? Sign::positive : Sign::negative);
          if (cmp == (decreasing ? Sign::positive : Sign::negative)) {
            held = std::move(stored);
            out.ids[pixel] = static_cast<long>(id);
          }
        }
      }
    }
  }
  if (depths) *depths = std::move(buffer);
  return out;
}

}  // namespace sightline
