// Möller–Trumbore ray/triangle intersection, as commonly written (the baseline everyone
// uses): barycentric u, v and the parameter t by Cramer's rule, with the divisions done
// through one reciprocal of the determinant, and closed bounds u >= 0, v >= 0, u + v <= 1.
//
// Failure modes in inexact kernels: `edge-leak` (a ray through an edge shared by two
// triangles of a closed mesh misses both, because u, v and 1 - u - v are rounded
// independently in each triangle), `double-hit` (it hits both: the closed bounds count an
// edge twice even in exact arithmetic), `self-hit` (t rounds to a tiny positive value).
// Source: Möller and Trumbore, "Fast, minimum storage ray-triangle intersection", 1997.
#pragma once

#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/ray/ray.hpp>
#include <sightline/geom/scene.hpp>

namespace sightline {

// Inlined into the callers' loops, as the watertight miss path is (so that the benchmark's
// ratio of the two compares the tests, not a call against inlined code).
template <Kernel K, class FT = typename K::FT>
[[gnu::always_inline]] inline TriangleHit<FT> moller_trumbore(const K& k, const Ray3<FT>& ray, const Triangle3<FT>& tri) {
  const TriangleHit<FT> miss = no_hit(k);
  const Vector3<FT> e1 = tri.b - tri.a, e2 = tri.c - tri.a;
  const Vector3<FT> p = cross(ray.direction, e2);
  const FT det = dot(e1, p);
  const Sign sdet = k.sign(det);
  if (sdet == Sign::zero) return miss;  // the ray is parallel to the plane (as rounded)
  const FT one = k.one();
  const FT inv = FT(one / det);
  const Vector3<FT> s = ray.origin - tri.a;
  const FT u = FT(dot(s, p) * inv);
  if (k.sign(u) == Sign::negative || k.compare(u, one) == Sign::positive) return miss;
  const Vector3<FT> q = cross(s, e1);
  const FT v = FT(dot(ray.direction, q) * inv);
  if (k.sign(v) == Sign::negative || k.compare(FT(u + v), one) == Sign::positive) return miss;
  const FT t = FT(dot(e2, q) * inv);
  if (k.sign(t) != Sign::positive) return miss;
  if (ray.end && k.compare(t, one) != Sign::negative) return miss;
  // det = e1 . (d x e2) = -d . n, so the hit is a backface when det < 0.
  return {true, t, FT(one - u - v), u, v, opposite(sdet)};
}

}  // namespace sightline
