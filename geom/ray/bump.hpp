// Ray bumping: where to start a ray spawned from a surface point so that it does not hit
// that surface again (`self-hit`, shadow acne) without jumping over real geometry in front
// of it (`occluder-skipped`, light leaks). Every policy is FT arithmetic on the point, the
// surface normal n (any length) and the direction w of the new ray; the offset goes to the
// side of the surface that w points to (the side of n when w is tangent).
//
//   none         p.
//   absolute     p + eps w~ (w~ = w scaled to max-norm 1: no square roots in a field).
//   relative     p + (eps max|p_i|) w~: eps scaled by the largest coordinate magnitude.
//   normal       p + eps n~ (n~ = n scaled to max-norm 1).
//   error-bound  pbrt-v4 (OffsetRayOrigin): p + (sum |n~_i| err_i) n~, err the hit point's
//                error bound, then every coordinate moved one more step away from the
//                surface (|x| 2u, at least one ulp) to absorb the rounding of the sum.
//                Under exact constructions err = 0, so the origin stays on the surface,
//                which the open ray (t > 0) excludes exactly.
//   ulp          Wächter and Binder (Ray Tracing Gems, ch. 6): each coordinate moved by
//                256 n~_i ulps, or by n~_i / 65536 when |p_i| < 1/32; an ulp of x is taken
//                as |x| 2u (between one and two ulps, since FT's exponent is not exposed).
//
// The exact minimal safe offset, which measures these policies, is in fuzz/safe_offset.hpp.
#pragma once

#include <string>
#include <string_view>

#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/ray/ray.hpp>
#include <sightline/predicates/error.hpp>

namespace sightline {

enum class BumpPolicy { none, absolute, relative, normal, error_bound, ulp };

inline std::string_view to_string(BumpPolicy p) noexcept {
  switch (p) {
    case BumpPolicy::none: return "none";
    case BumpPolicy::absolute: return "absolute";
    case BumpPolicy::relative: return "relative";
    case BumpPolicy::normal: return "normal";
    case BumpPolicy::error_bound: return "error-bound";
    case BumpPolicy::ulp: return "ulp";
  }
  return "?";
}

inline constexpr BumpPolicy all_bump_policies[] = {BumpPolicy::none,   BumpPolicy::absolute,    BumpPolicy::relative,
                                                   BumpPolicy::normal, BumpPolicy::error_bound, BumpPolicy::ulp};

// Parses a policy name; throws Error(bad_argument).
inline BumpPolicy parse_bump_policy(std::string_view s) {
  for (BumpPolicy p : all_bump_policies)
    if (to_string(p) == s) return p;
  throw Error(ErrorCode::bad_argument,
              "bump.policy: \"" + std::string(s) + "\" is not one of none, absolute, relative, normal, error-bound, ulp");
}

// Whether the policy reads epsilon (absolute, relative, normal).
constexpr bool uses_epsilon(BumpPolicy p) noexcept {
  return p == BumpPolicy::absolute || p == BumpPolicy::relative || p == BumpPolicy::normal;
}

template <class FT>
struct SurfacePoint {
  Point3<FT> point;
  Vector3<FT> normal;  // any nonzero length
  Vector3<FT> error;   // bound on |point - exact point| per coordinate (zero for input points)
};

namespace detail {

// x moved by `steps` ulps (taken as |x| 2u) in the direction of `side`.
template <Kernel K, class FT>
FT ulp_step(const K& k, const FT& x, const FT& steps, const FT& u) {
  return FT(x + FT(FT(steps * k.abs(x)) * FT(k.number(2.0) * u)));
}

}  // namespace detail

template <class FT>
struct BumpOptions {
  BumpPolicy policy = BumpPolicy::error_bound;
  FT epsilon{};  // read by absolute, relative and normal only
};

// The bumped origin of a ray leaving s in direction w, by options.policy; the ulp and
// error-bound policies step by the kernel's unit roundoff (k.unit_roundoff()).
template <Kernel K, class FT = typename K::FT>
Point3<FT> bump_origin(const K& k, const SurfacePoint<FT>& s, const Vector3<FT>& w, const BumpOptions<FT>& options) {
  const BumpPolicy policy = options.policy;
  const FT& eps = options.epsilon;
  const FT u = k.unit_roundoff();
  const Point3<FT>& p = s.point;
  if (policy == BumpPolicy::none) return p;
  if (policy == BumpPolicy::absolute) return p + eps * max_norm_unit(k, w);
  if (policy == BumpPolicy::relative) {
    const FT m = k.max(k.max(k.abs(p.x), k.abs(p.y)), k.abs(p.z));
    return p + FT(eps * m) * max_norm_unit(k, w);
  }
  Vector3<FT> n = max_norm_unit(k, s.normal);
  if (k.dot_sign(n, w) == Sign::negative) n = -n;
  if (policy == BumpPolicy::normal) return p + eps * n;
  if (policy == BumpPolicy::error_bound) {
    const FT d = FT(FT(FT(k.abs(n.x) * s.error.x) + FT(k.abs(n.y) * s.error.y)) + FT(k.abs(n.z) * s.error.z));
    Point3<FT> o = p + d * n;
    if constexpr (!K::exact_constructions) {
      // One more step away from the surface per coordinate (pbrt's NextFloatUp/Down).
      const FT one = k.one();
      auto away = [&](const FT& x, const FT& ni) {
        const Sign sn = k.sign(ni);
        if (sn == Sign::zero || k.sign(d) == Sign::zero) return x;
        return detail::ulp_step(k, x, sn == Sign::positive ? one : FT(-one), u);
      };
      o = {away(o.x, n.x), away(o.y, n.y), away(o.z, n.z)};
    }
    return o;
  }
  // ulp (Wächter and Binder): integer offsets of 256 n_i ulps, a fixed 1/65536 n_i near 0.
  const FT scale = k.number(256.0), origin_band = k.number(1.0 / 32), float_scale = k.number(1.0 / 65536);
  auto move = [&](const FT& x, const FT& ni) {
    if (k.compare(k.abs(x), origin_band) == Sign::negative) return FT(x + FT(float_scale * ni));
    return detail::ulp_step(k, x, FT(scale * ni), u);
  };
  return {move(p.x, n.x), move(p.y, n.y), move(p.z, n.z)};
}

}  // namespace sightline
