// Ray/triangle intersection decided by orient3d signs alone, with no division. The signs
// come from k.orient3d_exact, Exact in every kernel (float and double included, as the
// watertight test's det2_sign), so the decisions are exact for the ray as two points.
//
// With q the second point of the line (the segment's end, or origin + direction, a
// construction that rounds in inexact kernels), the line pierces the triangle iff the three
// signs orient3d(o, q, a, b), orient3d(o, q, b, c), orient3d(o, q, c, a) agree; their sum is
// d . n (n = (b - a) x (c - a)), so their common sign s is the facing. The hit lies ahead
// of the origin (t > 0) iff orient3d(a, b, c, o) = -s, before the end (t < 1) iff
// orient3d(a, b, c, q) = s. An origin on the plane is t = 0: no hit (the ray is open).
//
// Tie-break (the line through an edge or a vertex): simulation of simplicity on the line,
// translated by w = eps e_x + eps^2 e_y + eps^3 e_z. orient3d(o + w, q + w, P, Q) =
// orient3d(o, q, P, Q) + w . (d x (Q - P)), so an edge whose sign is 0 takes the sign of the
// first nonzero component of d x (Q - P) (each a k.det2_sign on d and Q - P). The two
// triangles of a shared edge see opposite signs, and around a shared vertex exactly one
// triangle contains the translated line, so a ray through an edge or a vertex of a closed
// mesh hits exactly one triangle (exactly under exact constructions; under rounded ones, q,
// d and Q - P are rounded: every triangle sees the same rounded line, and fl(Q - P) =
// -fl(P - Q), which keeps edges exact and vertices nearly so). A line lying in the
// triangle's plane (all three signs 0) is a miss.
//
// t and the barycentric weights are constructions (exact in exact kernels), computed only
// after the decision: t = ((a - o) . n) / (d . n).
#pragma once

#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/ray/ray.hpp>
#include <sightline/geom/scene.hpp>

namespace sightline {

namespace detail {

// The sign of the perturbed edge: orient3d first, then the components of d x (Q - P).
template <Kernel K, class FT>
Sign perturbed_edge_sign(const K& k, Sign s, const Vector3<FT>& d, const Point3<FT>& p, const Point3<FT>& q) {
  if (s != Sign::zero) return s;
  const Vector3<FT> e = q - p;
  if (const Sign x = k.det2_sign(d.y, d.z, e.y, e.z); x != Sign::zero) return x;
  if (const Sign y = k.det2_sign(d.z, d.x, e.z, e.x); y != Sign::zero) return y;
  return k.det2_sign(d.x, d.y, e.x, e.y);
}

}  // namespace detail

// The second point of the ray's line: the segment's end, or o + 2^j d with the smallest
// j >= 0 that makes |2^j d| >= |o| / 2 (max norms). Doubling is exact, and stopping below
// |o| cannot overflow. It keeps the rounding of q (half an ulp of |q|) small against
// |q - o|: with q = o + d, a direction of 32 at |o| = 2^28 in float (ulp 16) kept almost
// nothing of its own direction, and 5.6 % of the rays through a mesh vertex or edge then
// missed the mesh. The loop ends after at most the exponent range of FT steps, since |d|
// doubles each time. Computed once per ray.
template <Kernel K, class FT = typename K::FT>
Point3<FT> exact_line_point(const K& k, const Ray3<FT>& ray) {
  if (ray.end) return *ray.end;
  Vector3<FT> d = ray.direction;
  if constexpr (!K::exact_constructions) {
    const Point3<FT>& o = ray.origin;
    const FT half_reach = FT(k.max(k.max(k.abs(o.x), k.abs(o.y)), k.abs(o.z)) * k.number(0.5));
    FT dm = k.max(k.max(k.abs(d.x), k.abs(d.y)), k.abs(d.z));
    if (k.sign(dm) == Sign::zero) return o + d;  // no line: the caller's tests see q = o
    while (k.compare(dm, half_reach) == Sign::negative) {
      d = {FT(d.x + d.x), FT(d.y + d.y), FT(d.z + d.z)};
      dm = FT(dm + dm);
    }
  }
  return ray.origin + d;
}

// q is exact_line_point(k, ray) (prepared once per ray by prepare_ray).
template <Kernel K, class FT = typename K::FT>
TriangleHit<FT> exact_ray_triangle(const K& k, const Ray3<FT>& ray, const Point3<FT>& q, const Triangle3<FT>& tri) {
  const TriangleHit<FT> miss = no_hit(k);
  const Point3<FT>& o = ray.origin;
  const Sign sab = k.orient3d_exact(o, q, tri.a, tri.b);
  const Sign sbc = k.orient3d_exact(o, q, tri.b, tri.c);
  const Sign sca = k.orient3d_exact(o, q, tri.c, tri.a);
  if (sab == Sign::zero && sbc == Sign::zero && sca == Sign::zero) return miss;  // the line lies in the plane
  const Vector3<FT> d = q - o;
  const Sign pab = detail::perturbed_edge_sign(k, sab, d, tri.a, tri.b);
  const Sign pbc = detail::perturbed_edge_sign(k, sbc, d, tri.b, tri.c);
  const Sign pca = detail::perturbed_edge_sign(k, sca, d, tri.c, tri.a);
  if (pab == Sign::zero || pab != pbc || pbc != pca) return miss;
  const Sign s = pab;
  if (k.orient3d_exact(tri.a, tri.b, tri.c, o) != opposite(s)) return miss;     // t > 0
  if (ray.end && k.orient3d_exact(tri.a, tri.b, tri.c, q) != s) return miss;     // t < 1

  // Constructions, after the decision.
  const FT zero = k.zero();
  TriangleHit<FT> hit{true, zero, zero, zero, zero, s};
  const Vector3<FT> n = cross(tri.b - tri.a, tri.c - tri.a);
  const FT dn = dot(ray.direction, n);
  if (k.sign(dn) != Sign::zero) hit.t = FT(dot(tri.a - o, n) / dn);
  const FT wa = dot(ray.direction, cross(tri.b - o, tri.c - o));
  const FT wb = dot(ray.direction, cross(tri.c - o, tri.a - o));
  const FT wc = dot(ray.direction, cross(tri.a - o, tri.b - o));
  const FT sum = FT(wa + wb + wc);
  if (k.sign(sum) != Sign::zero) {
    hit.b0 = FT(wa / sum), hit.b1 = FT(wb / sum), hit.b2 = FT(wc / sum);
  } else {
    const FT third = FT(k.one() / k.number(3.0));
    hit.b0 = hit.b1 = hit.b2 = third;
  }
  return hit;
}

template <Kernel K, class FT = typename K::FT>
TriangleHit<FT> exact_ray_triangle(const K& k, const Ray3<FT>& ray, const Triangle3<FT>& tri) {
  return exact_ray_triangle(k, ray, exact_line_point(k, ray), tri);
}

}  // namespace sightline
