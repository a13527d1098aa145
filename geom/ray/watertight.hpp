// Watertight ray/triangle intersection (Woop, Benthin, Wald, JCGT 2013), with its known
// hole closed.
//
// The ray is made the +z axis of a sheared frame: kz is the dominant axis of the direction,
// kx, ky follow it cyclically (swapped when d[kz] < 0, to keep the winding), and each vertex
// relative to the origin is sheared to x' = A[kx] - Sx A[kz], y' = A[ky] - Sy A[kz] with
// Sx = d[kx] / d[kz], Sy = d[ky] / d[kz]. These coordinates are rounded constructions, but
// a vertex shared by two triangles gets bit-identical sheared coordinates in both, since
// they are computed from the same numbers by the same operations. The 2D edge functions
// e(P, Q) = P'x Q'y - P'y Q'x are then *decided exactly* on those stored coordinates
// (k.det2_sign, Exact in every kernel): the paper only falls back to double when a float
// edge function is exactly 0, and so leaks when one rounds to a tiny value of the wrong sign.
// With exact signs, e(P, Q) = -e(Q, P) bit for bit, so the two triangles of a shared edge
// always see the origin on opposite sides of it.
//
// Tie-break (a ray through an edge or a vertex). Let s be the common sign of the nonzero
// edge functions (the triangle's orientation in the sheared plane; s = sign(d . n)). An edge
// P -> Q whose edge function is exactly 0 belongs to the triangle iff its direction
// D = s (Q' - P') is "top-left": D'y > 0, or D'y = 0 and D'x < 0 (compared exactly on the
// stored coordinates). This is the rasterizer rule; it equals moving the origin by the
// infinitesimal (-1, -delta) in the sheared plane, so a ray through an interior edge or
// vertex of a closed mesh (its neighbourhood covered once in projection) hits exactly one
// triangle. A ray lying in the triangle's plane (every edge function 0) is a miss.
//
// Depth: t = T / det with det = eA + eB + eC and T = eA A'z + eB B'z + eC C'z, A'z = Sz A[kz]
// (rounded constructions). As in pbrt-v4 (Pharr, Jakob, Humphreys, section 6.8.7), a hit is
// kept only when t exceeds its own rounding error bound; here the test is done on the
// numerator, s T > |det| deltaT (no division), and deltaT = 0 under exact constructions,
// so there it is exactly t > 0. One reciprocal of det then gives t and the weights (as
// Moller-Trumbore does). A spawned ray cannot re-hit its surface through the
// rounding of t alone, which is what the error-bound bump (bump.hpp) relies on.
// Failure modes in inexact kernels: `wrong-first-hit` (depth rounding), and `self-hit` only
// when the origin is not bumped past the hit point's error; not `edge-leak` or `double-hit`.
#pragma once

#include <algorithm>
#include <array>
#include <optional>
#include <utility>

#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/ray/ray.hpp>
#include <sightline/geom/scene.hpp>

namespace sightline {

// The ray's shear, computed once per ray (the paper's precomputation), and the constants of
// the bound on T's rounding error (see watertight_depth_error), which fold in |Sz|.
template <class FT>
struct WatertightShear {
  int kx, ky, kz;
  // The same axes as members of a point: selected once per ray, so that each triangle test
  // loads its coordinates directly instead of branching on kx, ky, kz nine times.
  FT Point3<FT>::*px;
  FT Point3<FT>::*py;
  FT Point3<FT>::*pz;
  FT sx, sy, sz;
  FT c_e, c_xy, c_z;  // |Sz| 6 gamma(4), |Sz| 6 (gamma(3) + 2 gamma(6)), |Sz| 6 gamma(6); 0 when exact
};

template <Kernel K, class FT = typename K::FT>
WatertightShear<FT> watertight_shear(const K& k, const Vector3<FT>& d) {
  const int kz = dominant_axis(k, d);
  int kx = (kz + 1) % 3, ky = (kx + 1) % 3;
  const FT& dz = detail::component(d, kz);
  if (k.sign(dz) == Sign::negative) std::swap(kx, ky);
  const FT u = k.unit_roundoff(), sz = FT(k.one() / dz);
  const FT six_sz = FT(k.number(6.0) * k.abs(sz)), g6 = gamma_bound(k, u, 6);
  FT Point3<FT>::*const axes[3] = {&Point3<FT>::x, &Point3<FT>::y, &Point3<FT>::z};
  return {kx,
          ky,
          kz,
          axes[kx],
          axes[ky],
          axes[kz],
          FT(detail::component(d, kx) / dz),
          FT(detail::component(d, ky) / dz),
          sz,
          FT(six_sz * gamma_bound(k, u, 4)),
          FT(six_sz * FT(gamma_bound(k, u, 3) + FT(k.number(2.0) * g6))),
          FT(six_sz * g6)};
}

namespace detail {

// The top-left rule on an edge P -> Q with zero edge function, for orientation s.
template <Kernel K, class FT>
bool owns_edge(const K& k, const FT& px, const FT& py, const FT& qx, const FT& qy, Sign s) {
  const int flip = to_int(s);
  const int dy = to_int(k.compare(qy, py)) * flip;
  if (dy != 0) return dy > 0;
  return to_int(k.compare(qx, px)) * flip < 0;
}

template <Kernel K, class FT>
FT max_abs3(const K& k, const FT& a, const FT& b, const FT& c) {
  return k.max(k.max(k.abs(a), k.abs(b)), k.abs(c));
}

// A bound on |T - T~|, the rounding error of the numerator of t = T / det, so that a hit is
// kept only when s T > bound (then the exact t of the rounded sheared triangle is > 0).
// It is pbrt-v4's deltaT (section 6.8.7) multiplied through by |det|, so neither the bound
// nor the test divides:
//   deltaT |det| = 3 (gamma(3) mE mZ + deltaE mZ + deltaZ mE),  deltaZ = gamma(3) mZ,
//   deltaE = 2 (gamma(2) mX mY + deltaY mX + deltaX mY),  deltaX = gamma(5) (mX + mZl), ...
// which expands to mZ (6 gamma(3) mE + 6 (gamma(2) + 2 gamma(5)) mX mY + 6 gamma(5) mZl (mX + mY)),
// mX, mY, mZ, mE the largest |x'|, |y'|, |z'|, |e| and mZl the largest unscaled |z|. pbrt
// adds the scaled z (units of t) to x and y (units of length), which only holds for
// directions of length ~1; the shear's error is in length units, so mZl is used there.
// Two cheaper upper bounds replace maxima the test would otherwise compute: mZ <= |Sz| mZl
// (1 + u) (z' = Sz z rounded), with |Sz| folded into the shear's constants, and
// mE <= |det| (det is the rounded sum of three values of one sign, and rounding is
// monotonic, so it is at least each of them). This evaluation is itself rounded (about 10
// operations, relative error < 12u); each gamma(n) is raised to gamma(n + 1) in the
// constants (gamma(n+1)/gamma(n) > 1 + 1/n), which covers it and the (1 + u).
template <class FT>
FT watertight_depth_error(const WatertightShear<FT>& sh, const FT& mx, const FT& my, const FT& mzl, const FT& abs_det) {
  return FT(mzl * FT(FT(sh.c_e * abs_det) + FT(FT(sh.c_xy * FT(mx * my)) + FT(sh.c_z * FT(mzl * FT(mx + my))))));
}

}  // namespace detail

namespace detail {

// A triangle in the sheared frame: the vertices relative to the origin (x', y' sheared, z
// unscaled), the rounded edge functions U (B -> C), V (C -> A), W (A -> B), their common
// exact sign s (the edges with a zero sign already passed the tie-break).
template <class FT>
struct ShearedTriangle {
  FT ax, ay, az, bx, by, bz, cx, cy, cz;
  FT U, V, W;
  Sign s;
};

// The depth part of the test, for a triangle whose edge signs say the line crosses it:
// t > 0 (conservatively, under rounding), t < 1 for a segment, t and the weights. Kept out
// of line so that the miss path, which most tests take in a BVH leaf, stays small enough to
// be inlined into the traversal.
template <Kernel K, class FT = typename K::FT>
[[gnu::noinline]] TriangleHit<FT> watertight_depth(const K& k, const Ray3<FT>& ray, const WatertightShear<FT>& sh,
                                                   const Triangle3<FT>& tri, const ShearedTriangle<FT>& st) {
  const TriangleHit<FT> miss = no_hit(k);
  const Sign s = st.s;
  const FT &ax = st.ax, &ay = st.ay, &az = st.az, &bx = st.bx, &by = st.by, &bz = st.bz, &cx = st.cx, &cy = st.cy, &cz = st.cz;
  const FT &U = st.U, &V = st.V, &W = st.W;
  const FT det = FT(U + V + W);
  const FT zero = k.zero(), one = k.one();
  TriangleHit<FT> hit{true, zero, zero, zero, zero, s};
  if (k.sign(det) == Sign::zero) {
    // Every edge function rounded to 0 or to the wrong sign (the ray is nearly in the plane):
    // the hit stands (its signs were exact); take t from the plane, the weights equal.
    const Vector3<FT> n = cross(tri.b - tri.a, tri.c - tri.a);
    const FT dn = dot(ray.direction, n);
    if (k.sign(dn) == Sign::zero) return miss;
    hit.t = FT(dot(tri.a - ray.origin, n) / dn);
    const FT third = FT(one / k.number(3.0));
    hit.b0 = hit.b1 = hit.b2 = third;
  } else {
    const FT z0 = FT(sh.sz * az), z1 = FT(sh.sz * bz), z2 = FT(sh.sz * cz);
    const FT T = FT(FT(FT(U * z0) + FT(V * z1)) + FT(W * z2));
    // t > 0 and t < 1 decided on T and det (same sign s), before any division.
    const FT sT = s == Sign::positive ? T : FT(-T), sdet = s == Sign::positive ? det : FT(-det);
    if constexpr (K::exact_constructions) {
      if (k.sign(sT) != Sign::positive) return miss;
    } else {
      // pbrt's conservative t > 0: T must exceed the bound on its own rounding error.
      const FT bound = watertight_depth_error(sh, max_abs3(k, ax, bx, cx), max_abs3(k, ay, by, cy), max_abs3(k, az, bz, cz), sdet);
      if (k.compare(sT, bound) != Sign::positive) return miss;
    }
    if (ray.end && k.compare(sT, sdet) != Sign::negative) return miss;
    const FT inv = FT(one / det);
    hit.t = FT(T * inv);
    hit.b0 = FT(U * inv), hit.b1 = FT(V * inv), hit.b2 = FT(W * inv);
  }
  if (k.sign(hit.t) != Sign::positive) return miss;
  if (ray.end && k.compare(hit.t, one) != Sign::negative) return miss;
  return hit;
}

}  // namespace detail

template <Kernel K, class FT = typename K::FT>
[[gnu::always_inline]] inline TriangleHit<FT> watertight(const K& k, const Ray3<FT>& ray, const WatertightShear<FT>& sh,
                                                         const Triangle3<FT>& tri) {
  const Point3<FT>& o = ray.origin;
  // The vertices relative to the origin (a - o, component by component) and sheared.
  const FT az = FT(tri.a.*sh.pz - o.*sh.pz), bz = FT(tri.b.*sh.pz - o.*sh.pz), cz = FT(tri.c.*sh.pz - o.*sh.pz);
  const FT ax = FT(FT(tri.a.*sh.px - o.*sh.px) - sh.sx * az), ay = FT(FT(tri.a.*sh.py - o.*sh.py) - sh.sy * az);
  const FT bx = FT(FT(tri.b.*sh.px - o.*sh.px) - sh.sx * bz), by = FT(FT(tri.b.*sh.py - o.*sh.py) - sh.sy * bz);
  const FT cx = FT(FT(tri.c.*sh.px - o.*sh.px) - sh.sx * cz), cy = FT(FT(tri.c.*sh.py - o.*sh.py) - sh.sy * cz);

  // Exact signs of the edge functions on the stored sheared coordinates, and their rounded
  // values: U for edge B -> C (the weight of a), V for C -> A (of b), W for A -> B (of c).
  // A kernel that provides edge_functions decides the three at once, without branches on
  // the signs and computing each value once; otherwise det2_sign decides one at a time.
  Sign su, sv, sw;
  std::optional<std::array<FT, 3>> values;
  if constexpr (requires(std::array<FT, 3>& v, std::array<Sign, 3>& sg) { k.edge_functions(ax, ay, bx, by, cx, cy, v, sg); }) {
    std::array<Sign, 3> sg;
    values.emplace();
    k.edge_functions(ax, ay, bx, by, cx, cy, *values, sg);
    su = sg[0], sv = sg[1], sw = sg[2];
  } else {
    su = k.det2_sign(bx, by, cx, cy);
    sv = k.det2_sign(cx, cy, ax, ay);
    if (to_int(su) * to_int(sv) < 0) return no_hit(k);  // early out, as Moller-Trumbore's on u
    sw = k.det2_sign(ax, ay, bx, by);
  }
  // Outside (mixed signs), or coplanar (all zero): Sign is -1, 0, 1, so the signs are mixed
  // exactly when the smallest is negative and the largest positive.
  const int iu = to_int(su), iv = to_int(sv), iw = to_int(sw);
  const int lo = std::min({iu, iv, iw}), hi = std::max({iu, iv, iw});
  if (lo == -hi) return no_hit(k);
  const Sign s = hi > 0 ? Sign::positive : Sign::negative;
  if (su == Sign::zero && !detail::owns_edge(k, bx, by, cx, cy, s)) return no_hit(k);
  if (sv == Sign::zero && !detail::owns_edge(k, cx, cy, ax, ay, s)) return no_hit(k);
  if (sw == Sign::zero && !detail::owns_edge(k, ax, ay, bx, by, s)) return no_hit(k);

  // Rounded values; one whose sign disagrees with the exact sign is replaced by 0, so that
  // det has sign s whenever any value survives.
  auto value = [&](const FT& e, Sign exact) { return k.sign(e) == exact ? e : k.zero(); };
  return detail::watertight_depth(k, ray, sh, tri,
                                  detail::ShearedTriangle<FT>{ax, ay, az, bx, by, bz, cx, cy, cz,
                                                              value(values ? (*values)[0] : FT(bx * cy - by * cx), su),
                                                              value(values ? (*values)[1] : FT(cx * ay - cy * ax), sv),
                                                              value(values ? (*values)[2] : FT(ax * by - ay * bx), sw), s});
}

template <Kernel K, class FT = typename K::FT>
TriangleHit<FT> watertight(const K& k, const Ray3<FT>& ray, const Triangle3<FT>& tri) {
  return watertight(k, ray, watertight_shear(k, ray.direction), tri);
}

}  // namespace sightline
