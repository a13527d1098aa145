// Coverage of pixel centres decided for the exact input although the projected vertices
// are rounded (docs/depth.md, "Occlusion queries"): the edge functions of
// geom/depth/raster.hpp, filtered in the coverage kernel K with a bound on how far K's
// rounded projections and sample positions lie from the exact ones, and decided in the
// compute kernel C where the filter cannot. With C exact (the compute arithmetic of every
// kernel but float and double), the answers are those of exact rasterization: the
// hierarchical Z built on them stays conservative under `filtered`.
//
// Contract: certified_sign(k, c, a, b, s) is the sign of orient2d(a, b, s) for the exact
// projections of the input when |K's value| exceeds the bound, else C's orient2d of C's
// points (exact when C is). Preconditions: the inputs (points, eye, frame, tan) are exact in
// K (the op's inexact-input flag says when they are not); K's unit roundoff u <= 2^-8.
// Bound derivation (u = k.unit_roundoff(), gamma_n = n u / (1 - n u); Higham ch. 3):
//   - camera point: w = fl(p - eye) per coordinate, x = fl(dot(w, right)) (two sums): the
//     exact x differs by at most gamma_4 S_x, S_x = sum |w_i| |right_i| (as computed): ex;
//     the same for y with `up` and for the distance d = -z with `forward`: ey, ed;
//   - projection: x' = fl(x / d). For d >= d_lo = d - 2 ed > 0 (else no bound: C decides),
//     |x / d - x_exact / d_exact| <= (ex + (|x| + ex) ed / d_lo) / d_lo, plus u |x'| for the
//     division: the vertex's radius (per coordinate, the larger of x and y);
//   - sample: s = fl(fl(n / w) tan) with integers n and w exact in K: within 2u |s| (+u^2);
//   - edge function at rounded points: e = fl(fl(bx - ax) fl(sy - ay) - fl(by - ay) fl(sx - ax))
//     is within (3u + 16u^2)(|A_x B_y| + |A_y B_x|) of the value at those points (Shewchuk's
//     orient2d bound, A = b - a, B = s - a as computed), and moving the points by at most
//     ra, rb, rs per coordinate moves it by at most
//     (ra + rb) |B|_1 + (ra + rs) |A|_1 + 2 (ra + rb)(ra + rs)  (|A|, |B| as computed, times 1 + u);
//   - each bound is evaluated in K with at most a dozen roundings on nonnegative terms
//     (relative error below gamma_12 < 0.05 for u <= 2^-8), so every bound is taken twice
//     and every coefficient rounded up (4u for 3u + 16u^2, 5u for gamma_4, 3u for 2u + u^2).
// Under exact K (u = 0) every bound is 0: K's sign decides unless it is zero, and then C does.
// Source: Shewchuk 1997 (orient2d's first error bound); Higham 2002 (dot products).
#pragma once

#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

#include <sightline/geom/clip/near_plane.hpp>
#include <sightline/geom/depth/raster.hpp>
#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/point.hpp>
#include <sightline/predicates/sign.hpp>

namespace sightline {

// A vertex on the plane at distance 1 in both arithmetics: K's rounded projection with its
// radius (when bounded), and C's projection, which decides where K's cannot.
template <Kernel K, Kernel C>
struct CertifiedVertex {
  Point2<typename K::FT> p;
  typename K::FT radius;
  bool bounded = false;
  Point2<typename C::FT> p_c;

  // Unbounded, at the origin (kernels like mpfr:N have no default number).
  static CertifiedVertex blank(const K& k, const C& c) { return {{k.zero(), k.zero()}, k.zero(), false, {c.zero(), c.zero()}}; }
};

// The sample positions of a picture in both arithmetics, with K's radius per column and row.
template <Kernel K, Kernel C>
struct CertifiedSamples {
  std::vector<typename K::FT> xs, ys, rx, ry;
  std::vector<typename C::FT> xs_c, ys_c;
};

template <Kernel K, Kernel C>
CertifiedSamples<K, C> certified_samples(const K& k, const C& c, const RasterCamera<typename K::FT>& camera,
                                         const RasterCamera<typename C::FT>& camera_c) {
  using FT = typename K::FT;
  CertifiedSamples<K, C> s;
  s.xs = detail::sample_positions(k, camera.width, camera.tan_x, false);
  s.ys = detail::sample_positions(k, camera.height, camera.tan_y, true);
  s.xs_c = detail::sample_positions(c, camera_c.width, camera_c.tan_x, false);
  s.ys_c = detail::sample_positions(c, camera_c.height, camera_c.tan_y, true);
  const FT three_u = k.unit_roundoff() + k.unit_roundoff() + k.unit_roundoff();
  for (const FT& x : s.xs) s.rx.push_back(FT(three_u * k.abs(x)));
  for (const FT& y : s.ys) s.ry.push_back(FT(three_u * k.abs(y)));
  return s;
}

namespace detail {

template <Kernel K>
typename K::FT abs_dot(const K& k, const Vector3<typename K::FT>& w, const Vector3<typename K::FT>& v) {
  return k.abs(w.x) * k.abs(v.x) + k.abs(w.y) * k.abs(v.y) + k.abs(w.z) * k.abs(v.z);
}

// K's projection of the input point p with its radius; unbounded when K's distance is not
// clearly positive.
template <Kernel K>
void certified_projection(const K& k, const RasterCamera<typename K::FT>& camera, const Point3<typename K::FT>& p, Point2<typename K::FT>& out,
                          typename K::FT& radius, bool& bounded) {
  using FT = typename K::FT;
  const FT u = k.unit_roundoff();
  const FT two = k.one() + k.one();
  const FT five_u = two * two * u + u;
  const Vector3<FT> w = p - camera.eye;
  const FT x = dot(w, camera.right), y = dot(w, camera.up), d = dot(w, camera.forward);
  const FT ex = five_u * abs_dot(k, w, camera.right), ey = five_u * abs_dot(k, w, camera.up), ed = five_u * abs_dot(k, w, camera.forward);
  const FT d_lo = d - two * ed;
  bounded = k.sign(d_lo) == Sign::positive;
  if (!bounded) return;
  out = {FT(x / d), FT(y / d)};
  const FT rx = FT(ex + FT(FT(k.abs(x) + ex) * ed) / d_lo) / d_lo + u * k.abs(out.x);
  const FT ry = FT(ey + FT(FT(k.abs(y) + ey) * ed) / d_lo) / d_lo + u * k.abs(out.y);
  radius = two * k.max(rx, ry);
}

}  // namespace detail

// The input point p (p_c: the same point in C) as a certified vertex, when it is at least
// `near` in front of the eye (by C); nothing otherwise (clip the polygon first).
template <Kernel K, Kernel C>
std::optional<CertifiedVertex<K, C>> certified_vertex(const K& k, const C& c, const RasterCamera<typename K::FT>& camera,
                                                      const RasterCamera<typename C::FT>& camera_c, const Point3<typename K::FT>& p,
                                                      const Point3<typename C::FT>& p_c, const typename C::FT& near_c) {
  using CT = typename C::FT;
  const Point3<CT> q = detail::camera_point(camera_c, p_c);
  const CT d = -q.z;
  if (c.compare(d, near_c) == Sign::negative) return std::nullopt;
  auto v = CertifiedVertex<K, C>::blank(k, c);
  detail::certified_projection(k, camera, p, v.p, v.radius, v.bounded);
  v.p_c = {CT(q.x / d), CT(q.y / d)};
  return v;
}

// The sign of orient2d(a, b, s) for the exact projections (see the contract above).
template <Kernel K, Kernel C>
Sign certified_sign(const K& k, const C& c, const CertifiedVertex<K, C>& a, const CertifiedVertex<K, C>& b, const Point2<typename K::FT>& s,
                    const typename K::FT& rs, const Point2<typename C::FT>& s_c, bool s_bounded = true) {
  using FT = typename K::FT;
  if (a.bounded && b.bounded && s_bounded) {
    const FT u = k.unit_roundoff();
    const FT four_u = u + u + u + u;
    const FT ax = b.p.x - a.p.x, ay = b.p.y - a.p.y, bx = s.x - a.p.x, by = s.y - a.p.y;
    const FT l = ax * by, r = ay * bx;
    const FT e = l - r;
    const FT rab = a.radius + b.radius, ras = a.radius + rs;
    const FT a1 = k.abs(ax) + k.abs(ay), b1 = k.abs(bx) + k.abs(by);
    const FT one_plus = k.one() + u;
    const FT bound = FT(four_u * FT(k.abs(l) + k.abs(r)) + FT(one_plus * FT(rab * b1 + ras * a1)) + FT(rab * ras) * (k.one() + k.one()));
    if (k.compare(k.abs(e), FT(bound + bound)) == Sign::positive) return k.sign(e);
  }
  return c.orient2d(a.p_c, b.p_c, s_c);
}

// A positively oriented triangle of certified vertices (y up) and the decisions on it.
template <Kernel K, Kernel C>
struct CertifiedTriangle {
  CertifiedVertex<K, C> v[3];
  std::size_t polygon = 0;  // index of the polygon it was fanned from

  // Whether the centre (s, s_c) is covered: top-left rule (the rasterizer's) or closed.
  bool covers(const K& k, const C& c, const Point2<typename K::FT>& s, const typename K::FT& rs, const Point2<typename C::FT>& s_c,
              bool closed) const {
    for (int e = 0; e < 3; ++e) {
      const auto& a = v[e];
      const auto& b = v[(e + 1) % 3];
      const Sign o = certified_sign(k, c, a, b, s, rs, s_c);
      if (o == Sign::positive) continue;
      if (o == Sign::negative) return false;
      // On the edge's line: decided on C's points (exact when C is), as raster.hpp's rule.
      if (!closed && !detail::top_left(c, a.p_c, b.p_c)) return false;
    }
    return true;
  }
};

// The triangles of a convex polygon (input coordinates p in K, p_c in C) in front of the near
// plane, fanned from its first vertex, positively oriented, edge-on ones dropped. A polygon
// with a vertex nearer than `near` (by C) is clipped in C and decided in C alone.
template <Kernel K, Kernel C>
void certified_fan(const K& k, const C& c, const RasterCamera<typename K::FT>& camera, const RasterCamera<typename C::FT>& camera_c,
                   const Polygon3<typename K::FT>& poly, const Polygon3<typename C::FT>& poly_c, const typename C::FT& near_c,
                   std::size_t polygon, std::vector<CertifiedTriangle<K, C>>& out) {
  using CT = typename C::FT;
  if (poly_c.size() < 3 || poly.size() != poly_c.size()) return;
  std::vector<CertifiedVertex<K, C>> verts;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    auto v = certified_vertex(k, c, camera, camera_c, poly[i], poly_c[i], near_c);
    if (!v) break;
    verts.push_back(std::move(*v));
  }
  if (verts.size() < poly.size()) {  // a vertex nearer than `near`: clipped and decided in C
    verts.clear();
    std::vector<Point3<CT>> cam_c;
    for (const auto& p : poly_c) cam_c.push_back(detail::camera_point(camera_c, p));
    for (const auto& v : clip_near(c, make_clip_polygon(c, cam_c), CT(-near_c))) {
      const CT d = -v.point.z;
      auto cv = CertifiedVertex<K, C>::blank(k, c);
      cv.p_c = {CT(v.point.x / d), CT(v.point.y / d)};
      verts.push_back(std::move(cv));
    }
  }
  if (verts.size() < 3) return;
  for (std::size_t f = 1; f + 1 < verts.size(); ++f) {
    CertifiedTriangle<K, C> t{{verts[0], verts[f], verts[f + 1]}, polygon};
    const Sign o = certified_sign(k, c, t.v[0], t.v[1], t.v[2].p, t.v[2].radius, t.v[2].p_c, t.v[2].bounded);
    if (o == Sign::zero) continue;  // edge-on: the ray through a centre lies in its plane
    if (o == Sign::negative) std::swap(t.v[1], t.v[2]);
    out.push_back(std::move(t));
  }
}

// The centres a triangle may cover, decided in C: columns [i0, i1), rows [j0, j1).
template <Kernel K, Kernel C>
void certified_sample_range(const C& c, const CertifiedSamples<K, C>& s, const CertifiedTriangle<K, C>& t, std::size_t& i0, std::size_t& i1,
                            std::size_t& j0, std::size_t& j1) {
  using CT = typename C::FT;
  const CT *lo_x = &t.v[0].p_c.x, *hi_x = lo_x, *lo_y = &t.v[0].p_c.y, *hi_y = lo_y;
  for (const auto& v : t.v) {
    if (c.compare(v.p_c.x, *lo_x) == Sign::negative) lo_x = &v.p_c.x;
    if (c.compare(v.p_c.x, *hi_x) == Sign::positive) hi_x = &v.p_c.x;
    if (c.compare(v.p_c.y, *lo_y) == Sign::negative) lo_y = &v.p_c.y;
    if (c.compare(v.p_c.y, *hi_y) == Sign::positive) hi_y = &v.p_c.y;
  }
  i0 = detail::first_not(s.xs_c, [&](const CT& x) { return c.compare(x, *lo_x) == Sign::negative; });
  i1 = detail::first_not(s.xs_c, [&](const CT& x) { return c.compare(x, *hi_x) != Sign::positive; });
  j0 = detail::first_not(s.ys_c, [&](const CT& y) { return c.compare(y, *hi_y) == Sign::positive; });
  j1 = detail::first_not(s.ys_c, [&](const CT& y) { return c.compare(y, *lo_y) != Sign::negative; });
}

}  // namespace sightline
