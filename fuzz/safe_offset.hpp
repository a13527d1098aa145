// The exact minimal safe offset of a spawned ray, a measuring tool for the bumping policies
// of geom/ray/bump.hpp: the smallest lambda, to the precision of an exact rational
// bisection (GMP), such that p + lambda n~ (rounded in FT) spawns a ray that the kernel's
// own test does not send back into the surface.
#pragma once

#include <gmpxx.h>

#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/point.hpp>
#include <sightline/geom/ray/bump.hpp>
#include <sightline/geom/ray/ray.hpp>
#include <sightline/predicates/sign.hpp>

namespace sightline {

// The exact minimal safe offset along n~ (to the side of w): the smallest lambda >= 0 found
// by exact bisection (`steps` halvings of a bracket) such that self_hit(origin) is false for
// origin = p + lambda n~ rounded in FT. Returns -1 when no lambda below 2^64 |p| + 1 is safe.
template <Kernel K, class SelfHit>
mpq_class minimal_safe_offset(const K& k, const SurfacePoint<typename K::FT>& s, const Vector3<typename K::FT>& w, SelfHit self_hit,
                              int steps = 64) {
  using FT = typename K::FT;
  Vector3<FT> n = max_norm_unit(k, s.normal);
  if (k.dot_sign(n, w) == Sign::negative) n = -n;
  auto at = [&](const mpq_class& lambda) { return s.point + k.number(lambda) * n; };
  if (!self_hit(s.point)) return 0;
  const mpq_class scale = 1 + abs(k.to_rational(s.point.x)) + abs(k.to_rational(s.point.y)) + abs(k.to_rational(s.point.z));
  mpq_class lo = 0, hi = scale / (mpq_class(1) << 80);  // 2^-80 |p|: far below any rounding
  while (self_hit(at(hi))) {
    lo = hi;
    hi *= 2;
    if (hi > scale * (mpq_class(1) << 64)) return -1;
  }
  for (int i = 0; i < steps; ++i) {
    const mpq_class mid = (lo + hi) / 2;
    if (self_hit(at(mid))) lo = mid;
    else hi = mid;
  }
  return hi;
}

}  // namespace sightline
