// What the nearest-hit search (RayScene::first_hit, its BVH traversal) asks of a kernel,
// with the coordinate kernels' behaviour as the default: the same calls on the same
// numbers as before, so the same bits.
//
//   prepare_hit_ray(k, ray, method)  the ray prepared once (prepare_ray);
//   hit_triangle(k, r, tri)          one ray/triangle test (ray_triangle: TriangleHit<FT>);
//   compare_hit_t(k, r, a, ta, b, tb) sign(t_a - t_b) (k.compare of the constructed t's);
//   hit_t_limit(k, r, h, tri, widen) a t beyond which no box can hold a nearer hit
//                                    (t widened by widen |t| against t's rounding);
//   hit_zero(k), hit answer          t, the point o + t d and the normal, in HitFTOf<K>.
// A kernel whose hits are not coordinates (ImplicitKernel: the hit is the ray and the
// triangle, t = N / D never rounded; geom/kernel/implicit_ray.hpp) declares
//   using RayHit = ...;   // the outcome of one test: at least `hit` and `facing`
//   using HitFT = ...;    // the number type of its answers (exact rationals)
// and provides check_hit_ray, ray_hit, compare_ray_hits, ray_hit_t_upper, ray_hit_answer and
// hit_zero, and to_rational / to_double of a HitFT.
#pragma once

#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/ray/ray.hpp>
#include <sightline/geom/ray/ray_triangle.hpp>
#include <sightline/geom/scene.hpp>

namespace sightline {

template <class K>
concept ExactRayHits = Kernel<K> && requires { typename K::RayHit; typename K::HitFT; };

namespace detail {
template <class K>
struct KernelRayHits {
  using Hit = TriangleHit<typename K::FT>;
  using Number = typename K::FT;
};
template <ExactRayHits K>
struct KernelRayHits<K> {
  using Hit = typename K::RayHit;
  using Number = typename K::HitFT;
};
}  // namespace detail

// The outcome of one ray/triangle test, and the number type of a hit's answer.
template <class K>
using RayHitOf = typename detail::KernelRayHits<K>::Hit;
template <class K>
using HitFTOf = typename detail::KernelRayHits<K>::Number;

// 0 in HitFTOf<K> (an answer's fields for a miss).
template <Kernel K>
HitFTOf<K> hit_zero(const K& k) {
  if constexpr (ExactRayHits<K>) return k.hit_zero();
  else return k.zero();
}

template <Kernel K, class FT = typename K::FT>
PreparedRay<FT> prepare_hit_ray(const K& k, const Ray3<FT>& ray, RayMethod method) {
  if constexpr (ExactRayHits<K>) k.check_hit_ray(ray, method);
  return prepare_ray(k, ray, {method});
}

template <Kernel K, class FT = typename K::FT>
[[gnu::always_inline]] inline RayHitOf<K> hit_triangle(const K& k, const PreparedRay<FT>& r, const Triangle3<FT>& tri) {
  if constexpr (ExactRayHits<K>) return k.ray_hit(r.ray, r.shear->kx, r.shear->ky, r.shear->kz, tri);
  else return ray_triangle(k, r, tri);
}

template <Kernel K, class FT = typename K::FT>
Sign compare_hit_t(const K& k, [[maybe_unused]] const PreparedRay<FT>& r, const RayHitOf<K>& a, [[maybe_unused]] const Triangle3<FT>& ta,
                   const RayHitOf<K>& b, [[maybe_unused]] const Triangle3<FT>& tb) {
  if constexpr (ExactRayHits<K>) return k.compare_ray_hits(r.ray, ta, a, tb, b);
  else return k.compare(a.t, b.t);
}

template <Kernel K, class FT = typename K::FT>
FT hit_t_limit(const K& k, [[maybe_unused]] const PreparedRay<FT>& r, [[maybe_unused]] const RayHitOf<K>& h,
               [[maybe_unused]] const Triangle3<FT>& tri, [[maybe_unused]] const FT& widen) {
  if constexpr (ExactRayHits<K>) return k.ray_hit_t_upper(r.ray, tri);
  else return FT(h.t + FT(widen * k.abs(h.t)));
}

}  // namespace sightline
