// Scene queries over the fan triangulation of a scene, by an O(n) array scan or the BVH
// (same answers: see bvh.hpp), with any ray/triangle method:
//
//   first_hit(ray)        the nearest hit: smallest t, ties to the smallest triangle index;
//                         its triangle and polygon, t, the point and (inexact kernels) a
//                         bound on the point's error, per coordinate.
//   visible(P, Q, bump)   V(P, Q): 1 when no triangle meets the open segment between the two
//                         bumped ends; stops at the first intersection found. occluded = !V.
//   depth_complexity(ray) the number of triangles the ray (t > 0) crosses;
//   quantitative_invisibility(A, B)
//                         the number of surface crossings strictly between A and B.
//
// Counting policies. Backfaces::count counts every crossing; Backfaces::ignore skips those
// whose geometric normal faces along the ray (d . n > 0). A ray lying in a triangle's plane
// crosses nothing there and is not counted (every method reports it as a miss), and a ray
// through a shared edge or vertex counts once with `watertight` and `exact` (their
// tie-break), possibly zero or twice with `moller-trumbore`.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/ray/bump.hpp>
#include <sightline/geom/ray/bvh.hpp>
#include <sightline/geom/ray/ray.hpp>
#include <sightline/geom/ray/ray_triangle.hpp>
#include <sightline/geom/scene.hpp>

namespace sightline {

enum class Backfaces { count, ignore };
enum class Traversal { scan, bvh };

template <class FT>
struct FirstHit {
  bool hit;
  std::size_t triangle;   // index into the fan triangulation
  std::size_t primitive;  // index of the scene polygon
  FT t;
  Point3<FT> point;
  Vector3<FT> error;
  Vector3<FT> normal;  // the geometric normal (b - a) x (c - a) of the triangle
  Sign facing;
};

// How an end of a visibility segment is bumped: its surface normal and error bound when it
// is a surface point (defaults: the normal along the segment, toward the other end, and no
// error, for a point given exactly).
template <class FT>
struct SegmentEnd {
  std::optional<Vector3<FT>> normal;
  std::optional<Vector3<FT>> error;
};

// How a RayScene tests rays: the ray/triangle method, and an array scan or the BVH.
struct RaySceneOptions {
  RayMethod method = RayMethod::watertight;
  Traversal traversal = Traversal::bvh;
};

template <Kernel K>
class RayScene {
 public:
  using FT = typename K::FT;

  RayScene(const K& k, std::vector<SceneTriangle<FT>> tris, const RaySceneOptions& options = {})
      : k_(k), method_(options.method), traversal_(options.traversal), u_(k.unit_roundoff()), tris_(std::move(tris)) {
    plain_.reserve(tris_.size());
    for (const auto& t : tris_) plain_.push_back(t.triangle);
    if (traversal_ == Traversal::bvh) bvh_.emplace(k_, plain_);
  }
  RayScene(const K& k, const Scene<FT>& scene, const RaySceneOptions& options = {})
      : RayScene(k, fan_triangles(scene), options) {}

  const K& kernel() const { return k_; }
  const FT& unit_roundoff() const { return u_; }
  RayMethod method() const { return method_; }
  const std::vector<Triangle3<FT>>& triangles() const { return plain_; }

  FirstHit<FT> first_hit(const Ray3<FT>& ray) const {
    const PreparedRay<FT> r = prepare_ray(k_, ray, {method_});
    const FT zero = k_.zero();
    FirstHit<FT> best{false, 0, 0, zero, {zero, zero, zero}, {zero, zero, zero}, {zero, zero, zero}, Sign::zero};
    std::optional<TriangleHit<FT>> best_hit;
    auto visit = [&](std::size_t i) {
      const TriangleHit<FT> h = ray_triangle(k_, r, plain_[i]);
      if (!h.hit) return true;
      if (best_hit) {
        const Sign c = k_.compare(h.t, best_hit->t);
        if (c == Sign::positive || (c == Sign::zero && i > best.triangle)) return true;
      }
      best_hit = h;
      best.triangle = i;
      return true;
    };
    if (bvh_) {
      // Boxes are pruned beyond the best t so far, widened like the box test (bvh.hpp).
      const FT widen = FT(k_.number(4.0) * gamma_bound(k_, u_, 3));
      bvh_->traverse(ray, [&]() -> std::optional<FT> {
        if (best_hit) return FT(best_hit->t + FT(widen * k_.abs(best_hit->t)));
        if (ray.end) return k_.one();
        return std::nullopt;
      }, visit);
    } else {
      for (std::size_t i = 0; i < plain_.size(); ++i) visit(i);
    }
    if (!best_hit) return best;
    const Triangle3<FT>& tri = plain_[best.triangle];
    const HitPoint<FT> hp = hit_point(k_, *best_hit, tri);
    best.hit = true;
    best.primitive = tris_[best.triangle].polygon;
    best.t = best_hit->t;
    best.point = hp.point;
    best.error = hp.error;
    best.normal = cross(tri.b - tri.a, tri.c - tri.a);
    best.facing = best_hit->facing;
    return best;
  }

  // Whether any triangle meets the ray (or the open segment, for a segment ray).
  bool any_hit(const Ray3<FT>& ray) const {
    const PreparedRay<FT> r = prepare_ray(k_, ray, {method_});
    bool found = false;
    auto visit = [&](std::size_t i) {
      found = ray_triangle(k_, r, plain_[i]).hit;
      return !found;
    };
    for_each_candidate(ray, visit);
    return found;
  }

  std::size_t count_hits(const Ray3<FT>& ray, Backfaces backfaces) const {
    const PreparedRay<FT> r = prepare_ray(k_, ray, {method_});
    std::size_t n = 0;
    auto visit = [&](std::size_t i) {
      const TriangleHit<FT> h = ray_triangle(k_, r, plain_[i]);
      if (h.hit && (backfaces == Backfaces::count || h.facing != Sign::positive)) ++n;
      return true;
    };
    for_each_candidate(ray, visit);
    return n;
  }

  std::size_t depth_complexity(const Ray3<FT>& ray, Backfaces backfaces = Backfaces::count) const {
    return count_hits(ray, backfaces);
  }
  std::size_t quantitative_invisibility(const Point3<FT>& a, const Point3<FT>& b, Backfaces backfaces = Backfaces::count) const {
    require_distinct(a, b);
    return count_hits(segment_ray(a, b), backfaces);
  }

  // V(P, Q) with both ends bumped toward each other by the policy.
  bool visible(const Point3<FT>& p, const Point3<FT>& q, BumpPolicy policy, const FT& eps,
               const SegmentEnd<FT>& pe = {}, const SegmentEnd<FT>& qe = {}) const {
    require_distinct(p, q);
    const Vector3<FT> pq = q - p, qp = p - q;
    const Vector3<FT> zero{k_.zero(), k_.zero(), k_.zero()};
    const Point3<FT> p2 = bump_origin(k_, policy, SurfacePoint<FT>{p, pe.normal.value_or(pq), pe.error.value_or(zero)}, pq, eps, u_);
    const Point3<FT> q2 = bump_origin(k_, policy, SurfacePoint<FT>{q, qe.normal.value_or(qp), qe.error.value_or(zero)}, qp, eps, u_);
    // Bumped past each other (or onto each other): nothing lies strictly between them.
    if (k_.dot_sign(q2 - p2, pq) != Sign::positive) return true;
    return !any_hit(segment_ray(p2, q2));
  }
  bool occluded(const Point3<FT>& p, const Point3<FT>& q, BumpPolicy policy, const FT& eps, const SegmentEnd<FT>& pe = {},
                const SegmentEnd<FT>& qe = {}) const {
    return !visible(p, q, policy, eps, pe, qe);
  }

 private:
  template <class Visit>
  void for_each_candidate(const Ray3<FT>& ray, Visit visit) const {
    if (bvh_) {
      bvh_->traverse(ray, [&]() -> std::optional<FT> {
        if (ray.end) return k_.one();
        return std::nullopt;
      }, visit);
    } else {
      for (std::size_t i = 0; i < plain_.size(); ++i)
        if (!visit(i)) return;
    }
  }
  void require_distinct(const Point3<FT>& a, const Point3<FT>& b) const {
    for (int axis = 0; axis < 3; ++axis)
      if (k_.compare_coordinate(a, b, axis) != Sign::zero) return;
    throw Error(ErrorCode::degenerate, "the two points coincide: the segment between them is empty");
  }

  K k_;
  RayMethod method_;
  Traversal traversal_;
  FT u_;
  std::vector<SceneTriangle<FT>> tris_;
  std::vector<Triangle3<FT>> plain_;
  std::optional<Bvh<K>> bvh_;
};

}  // namespace sightline
