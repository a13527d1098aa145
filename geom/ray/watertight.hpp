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
// kept only when t exceeds its own rounding error bound deltaT (gamma(n) terms of the
// sheared coordinates and edge functions); deltaT = 0 under exact constructions, so there
// the test is exactly t > 0. A spawned ray then cannot re-hit its surface through the
// rounding of t alone, which is what the error-bound bump (bump.hpp) relies on.
// Failure modes in inexact kernels: `wrong-first-hit` (depth rounding), and `self-hit` only
// when the origin is not bumped past the hit point's error; not `edge-leak` or `double-hit`.
#pragma once

#include <utility>

#include <sightline/geom/ray/ray.hpp>
#include <sightline/geom/scene.hpp>

namespace sightline {

// The ray's shear, computed once per ray (the paper's precomputation).
template <class FT>
struct WatertightShear {
  int kx, ky, kz;
  FT sx, sy, sz;
  FT g2, g3, g5;  // gamma(2), gamma(3), gamma(5) of the kernel (zero when exact)
};

template <class K, class FT = typename K::FT>
WatertightShear<FT> watertight_shear(const Vector3<FT>& d, const K& k) {
  const int kz = dominant_axis(k, d);
  int kx = (kz + 1) % 3, ky = (kx + 1) % 3;
  const FT& dz = component(d, kz);
  if (k.sign(dz) == Sign::negative) std::swap(kx, ky);
  const FT u = unit_roundoff(k);
  return {kx, ky, kz, FT(component(d, kx) / dz), FT(component(d, ky) / dz), FT(k.number(1.0) / dz),
          gamma_bound(k, u, 2), gamma_bound(k, u, 3), gamma_bound(k, u, 5)};
}

namespace detail {

// The top-left rule on an edge P -> Q with zero edge function, for orientation s.
template <class K, class FT>
bool owns_edge(const K& k, const FT& px, const FT& py, const FT& qx, const FT& qy, Sign s) {
  const int flip = to_int(s);
  const int dy = to_int(k.compare(qy, py)) * flip;
  if (dy != 0) return dy > 0;
  return to_int(k.compare(qx, px)) * flip < 0;
}

// The bound on the rounding error of the computed t (pbrt-v4, section 6.8.7), out of line
// since it runs only for hits. It costs more than the rest of the test (docs/rays.md).
template <class K, class FT>
[[gnu::noinline]] FT watertight_t_error(const K& k, const WatertightShear<FT>& sh, const FT& ax, const FT& ay, const FT& bx, const FT& by,
                                        const FT& cx, const FT& cy, const FT& az, const FT& bz, const FT& cz, const FT& z0, const FT& z1,
                                        const FT& z2, const FT& U, const FT& V, const FT& W, const FT& det) {
  auto amax = [&](const FT& a, const FT& b, const FT& c) { return max_of(k, max_of(k, abs_of(k, a), abs_of(k, b)), abs_of(k, c)); };
  // pbrt adds the scaled z (units of t) to x and y (units of length), which only works for
  // directions of length ~1; the shear's error is in length units, so the unscaled z is used.
  const FT mz = amax(z0, z1, z2), mzl = amax(az, bz, cz), mx = amax(ax, bx, cx), my = amax(ay, by, cy), me = amax(U, V, W);
  const FT dzb = FT(sh.g3 * mz), dxb = FT(sh.g5 * FT(mx + mzl)), dyb = FT(sh.g5 * FT(my + mzl));
  const FT de = FT(k.number(2.0) * FT(FT(FT(sh.g2 * mx) * my) + FT(FT(dyb * mx) + FT(dxb * my))));
  return FT(FT(k.number(3.0) * FT(FT(FT(sh.g3 * me) * mz) + FT(FT(de * mz) + FT(dzb * me)))) / abs_of(k, det));
}

}  // namespace detail

template <class K, class FT = typename K::FT>
TriangleHit<FT> watertight(const Ray3<FT>& ray, const WatertightShear<FT>& sh, const Triangle3<FT>& tri, const K& k) {
  const TriangleHit<FT> miss = no_hit(k);
  const Vector3<FT> A = tri.a - ray.origin, B = tri.b - ray.origin, C = tri.c - ray.origin;
  const FT& az = component(A, sh.kz);
  const FT& bz = component(B, sh.kz);
  const FT& cz = component(C, sh.kz);
  const FT ax = FT(component(A, sh.kx) - sh.sx * az), ay = FT(component(A, sh.ky) - sh.sy * az);
  const FT bx = FT(component(B, sh.kx) - sh.sx * bz), by = FT(component(B, sh.ky) - sh.sy * bz);
  const FT cx = FT(component(C, sh.kx) - sh.sx * cz), cy = FT(component(C, sh.ky) - sh.sy * cz);

  // Exact signs of the edge functions on the stored sheared coordinates.
  const Sign su = k.det2_sign(bx, by, cx, cy);  // edge B -> C, weight of a
  const Sign sv = k.det2_sign(cx, cy, ax, ay);  // edge C -> A, weight of b
  const Sign sw = k.det2_sign(ax, ay, bx, by);  // edge A -> B, weight of c
  const bool any_neg = su == Sign::negative || sv == Sign::negative || sw == Sign::negative;
  const bool any_pos = su == Sign::positive || sv == Sign::positive || sw == Sign::positive;
  if (any_neg == any_pos) return miss;  // outside (mixed signs), or coplanar (all zero)
  const Sign s = any_pos ? Sign::positive : Sign::negative;
  if (su == Sign::zero && !detail::owns_edge(k, bx, by, cx, cy, s)) return miss;
  if (sv == Sign::zero && !detail::owns_edge(k, cx, cy, ax, ay, s)) return miss;
  if (sw == Sign::zero && !detail::owns_edge(k, ax, ay, bx, by, s)) return miss;

  // Rounded values; one whose sign disagrees with the exact sign is replaced by 0, so that
  // det has sign s whenever any value survives.
  const FT zero = k.number(0.0);
  auto value = [&](const FT& px, const FT& py, const FT& qx, const FT& qy, Sign exact) {
    const FT e = FT(px * qy - py * qx);
    return k.sign(e) == exact ? e : zero;
  };
  const FT U = value(bx, by, cx, cy, su), V = value(cx, cy, ax, ay, sv), W = value(ax, ay, bx, by, sw);
  const FT det = FT(U + V + W);
  const FT one = k.number(1.0);
  TriangleHit<FT> hit{true, zero, zero, zero, zero, s};
  if (k.sign(det) == Sign::zero) {
    // Every edge function rounded to 0 or to the wrong sign (the ray is nearly in the plane):
    // the hit stands (its signs were exact); take t from the plane, the weights equal.
    const Vector3<FT> n = cross(tri.b - tri.a, tri.c - tri.a);
    const FT dn = dot(ray.direction, n);
    if (k.sign(dn) == Sign::zero) return miss;
    hit.t = FT(dot(A, n) / dn);
    const FT third = FT(one / k.number(3.0));
    hit.b0 = hit.b1 = hit.b2 = third;
  } else {
    const FT z0 = FT(sh.sz * az), z1 = FT(sh.sz * bz), z2 = FT(sh.sz * cz);
    const FT T = FT(FT(FT(U * z0) + FT(V * z1)) + FT(W * z2));
    hit.t = FT(T / det);
    hit.b0 = FT(U / det), hit.b1 = FT(V / det), hit.b2 = FT(W / det);
    if constexpr (!K::exact_constructions) {
      // pbrt's conservative t > 0: t must exceed the bound on its own rounding error.
      if (k.compare(hit.t, detail::watertight_t_error(k, sh, ax, ay, bx, by, cx, cy, az, bz, cz, z0, z1, z2, U, V, W, det)) !=
          Sign::positive)
        return miss;
    }
  }
  if (k.sign(hit.t) != Sign::positive) return miss;
  if (ray.end && k.compare(hit.t, one) != Sign::negative) return miss;
  return hit;
}

template <class K, class FT = typename K::FT>
TriangleHit<FT> watertight(const Ray3<FT>& ray, const Triangle3<FT>& tri, const K& k) {
  return watertight(ray, watertight_shear(ray.direction, k), tri, k);
}

}  // namespace sightline
