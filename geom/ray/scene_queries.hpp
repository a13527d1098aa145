// Scene queries over the fan triangulation of a scene, by an O(n) array scan or the BVH
// (same answers: see bvh.hpp), with any ray/triangle method:
//
//   first_hit(ray)        the nearest hit: smallest t, ties to the smallest triangle index;
//                         its triangle and polygon, t, the point and (inexact kernels) a
//                         bound on the point's error, per coordinate.
//   visible(P, Q, bump)   V(P, Q): 1 when no point of any closed triangle (vertices and edges
//                         included) lies on the open segment between the two bumped ends,
//                         coplanar segments included; decided by orient3d_exact (exact in
//                         every kernel), whatever the scene's ray method: the methods'
//                         tie-breaks are for counting and first hits, not for V. Stops at the
//                         first intersection found. occluded = !V.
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

#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/ray/bump.hpp>
#include <sightline/geom/ray/bvh.hpp>
#include <sightline/geom/ray/ray.hpp>
#include <sightline/geom/ray/ray_hits.hpp>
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
  RayMethod method() const { return method_; }
  const std::vector<Triangle3<FT>>& triangles() const { return plain_; }

  // The nearest hit. Under a kernel with exact ray hits (ExactRayHits: implicit) every
  // decision is the exact kernel's and t, the point and the normal are HitFTOf<K> numbers
  // (exact on demand: to_rational); the other kernels construct them in FT (ray_hits.hpp).
  FirstHit<HitFTOf<K>> first_hit(const Ray3<FT>& ray) const {
    using HT = HitFTOf<K>;
    const PreparedRay<FT> r = prepare_hit_ray(k_, ray, method_);
    std::optional<RayHitOf<K>> best_hit;
    std::size_t best_triangle = 0;
    // Whether triangle i becomes the best hit.
    auto visit = [&](std::size_t i, const Triangle3<FT>& tri) {
      const RayHitOf<K> h = hit_triangle(k_, r, tri);
      if (!h.hit) return false;
      if (best_hit) {
        const Sign c = compare_hit_t(k_, r, h, tri, *best_hit, plain_[best_triangle]);
        if (c == Sign::positive || (c == Sign::zero && i > best_triangle)) return false;
      }
      best_hit = h;
      best_triangle = i;
      return true;
    };
    if (bvh_) {
      // Boxes are pruned beyond the best t so far, widened by 4 gamma(3) of it against the
      // rounding of t (a triangle test that rounds may report t a little below the exact
      // parameter at which the ray enters the triangle's box).
      const FT widen = FT(k_.number(4.0) * gamma_bound(k_, u_, 3));
      typename Bvh<K>::Query q = bvh_->query(ray, r.shear ? &*r.shear : nullptr);
      bvh_->traverse(q, [&](std::size_t i, const Triangle3<FT>& tri) {
        if (visit(i, tri)) bvh_->shrink(q, hit_t_limit(k_, r, *best_hit, tri, widen));
        return true;
      });
    } else {
      for (std::size_t i = 0; i < plain_.size(); ++i) visit(i, plain_[i]);
    }
    if (!best_hit) {
      const HT zero = hit_zero(k_);
      return {false, 0, 0, zero, {zero, zero, zero}, {zero, zero, zero}, {zero, zero, zero}, Sign::zero};
    }
    const Triangle3<FT>& tri = plain_[best_triangle];
    if constexpr (ExactRayHits<K>) {
      const auto a = k_.ray_hit_answer(ray, tri);
      const HT zero = hit_zero(k_);
      return {true, best_triangle, tris_[best_triangle].polygon, a.t, a.point, {zero, zero, zero}, a.normal, best_hit->facing};
    } else {
      const HitPoint<FT> hp = hit_point(k_, *best_hit, tri);
      return {true, best_triangle, tris_[best_triangle].polygon, best_hit->t, hp.point, hp.error, cross(tri.b - tri.a, tri.c - tri.a),
              best_hit->facing};
    }
  }

  // Whether any triangle meets the ray (or the open segment, for a segment ray).
  bool any_hit(const Ray3<FT>& ray) const {
    const PreparedRay<FT> r = prepare_hit_ray(k_, ray, method_);
    bool found = false;
    auto visit = [&](std::size_t, const Triangle3<FT>& tri) {
      found = hit_triangle(k_, r, tri).hit;
      return !found;
    };
    for_each_candidate(ray, visit, r.shear ? &*r.shear : nullptr);
    return found;
  }

  std::size_t count_hits(const Ray3<FT>& ray, Backfaces backfaces) const {
    const PreparedRay<FT> r = prepare_hit_ray(k_, ray, method_);
    std::size_t n = 0;
    auto visit = [&](std::size_t, const Triangle3<FT>& tri) {
      const RayHitOf<K> h = hit_triangle(k_, r, tri);
      if (h.hit && (backfaces == Backfaces::count || h.facing != Sign::positive)) ++n;
      return true;
    };
    for_each_candidate(ray, visit, r.shear ? &*r.shear : nullptr);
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
    const BumpOptions<FT> bump{policy, eps};
    const Point3<FT> p2 = bump_origin(k_, SurfacePoint<FT>{p, pe.normal.value_or(pq), pe.error.value_or(zero)}, pq, bump);
    const Point3<FT> q2 = bump_origin(k_, SurfacePoint<FT>{q, qe.normal.value_or(qp), qe.error.value_or(zero)}, qp, bump);
    // Bumped past each other (or onto each other): nothing lies strictly between them.
    if (k_.dot_sign(q2 - p2, pq) != Sign::positive) return true;
    bool found = false;
    for_each_candidate(segment_ray(p2, q2), [&](std::size_t, const Triangle3<FT>& tri) {
      found = segment_meets_closed_triangle(p2, q2, tri);
      return !found;
    });
    return !found;
  }

  // Whether the open segment (p, q), p != q, meets the closed triangle t. Exact in every
  // kernel: orient3d_exact and coordinate comparisons on the stored values only. A
  // degenerate (collinear) triangle is skipped: in a fan of a non-degenerate convex polygon
  // its points lie on the polygon's other triangles.
  bool segment_meets_closed_triangle(const Point3<FT>& p, const Point3<FT>& q, const Triangle3<FT>& t) const {
    const Sign sp = k_.orient3d_exact(t.a, t.b, t.c, p), sq = k_.orient3d_exact(t.a, t.b, t.c, q);
    if (sp != Sign::zero || sq != Sign::zero) {
      // The open segment meets the plane only where it crosses it strictly.
      if (sp == Sign::zero || sq == Sign::zero || sp == sq) return false;
      // The crossing point is in the closed triangle iff the line pq does not pass strictly
      // on both sides of its edges.
      bool pos = false, neg = false;
      for (const Sign s : {k_.orient3d_exact(p, q, t.a, t.b), k_.orient3d_exact(p, q, t.b, t.c), k_.orient3d_exact(p, q, t.c, t.a)}) {
        pos = pos || s == Sign::positive;
        neg = neg || s == Sign::negative;
      }
      return !(pos && neg);
    }
    return coplanar_segment_meets(p, q, t);
  }

 private:
  // p, q and t in one plane. Orientation in the plane is orient3d_exact against a point w
  // off it: p moved along an axis the plane is not parallel to (a stored point, so every
  // decision stays exact).
  bool coplanar_segment_meets(const Point3<FT>& p, const Point3<FT>& q, const Triangle3<FT>& t) const {
    std::optional<Point3<FT>> w;
    for (int axis = 0; axis < 3 && !w; ++axis) {
      Point3<FT> c = p;
      FT& x = axis == 0 ? c.x : (axis == 1 ? c.y : c.z);
      x = k_.sign(x) == Sign::zero ? k_.number(1.0) : FT(x / k_.number(2.0));
      if (k_.orient3d_exact(t.a, t.b, t.c, c) != Sign::zero) w = c;
    }
    if (!w) return false;  // a degenerate triangle (see segment_meets_closed_triangle)
    auto O = [&](const Point3<FT>& a, const Point3<FT>& b, const Point3<FT>& c) { return k_.orient3d_exact(a, b, c, *w); };
    // Vertices in the order that makes the inside positive.
    const std::array<Point3<FT>, 3> v = O(t.a, t.b, t.c) == Sign::positive ? std::array<Point3<FT>, 3>{t.a, t.b, t.c}
                                                                          : std::array<Point3<FT>, 3>{t.a, t.c, t.b};
    auto inside = [&](const Point3<FT>& x) {
      for (int i = 0; i < 3; ++i)
        if (O(v[i], v[(i + 1) % 3], x) == Sign::negative) return false;
      return true;
    };
    // x in the triangle: does the segment leave x into it (x + e (y - x) inside for small e)?
    // The edge functions are affine in x, so only the edges through x can exclude it.
    auto into = [&](const Point3<FT>& x, const Point3<FT>& y) {
      for (int i = 0; i < 3; ++i)
        if (O(v[i], v[(i + 1) % 3], x) == Sign::zero && O(v[i], v[(i + 1) % 3], y) == Sign::negative) return false;
      return true;
    };
    const bool pin = inside(p), qin = inside(q);
    if (pin && qin) return true;
    if (pin) return into(p, q);
    if (qin) return into(q, p);
    // Neither end inside: the closed segment meets the triangle iff it meets a closed edge,
    // and then not only at an end.
    auto between = [&](const Point3<FT>& a, const Point3<FT>& b, const Point3<FT>& x) {  // x on line ab
      for (int axis = 0; axis < 3; ++axis)
        if (static_cast<int>(k_.compare_coordinate(x, a, axis)) * static_cast<int>(k_.compare_coordinate(x, b, axis)) > 0) return false;
      return true;
    };
    for (int i = 0; i < 3; ++i) {
      const Point3<FT>& e0 = v[i];
      const Point3<FT>& e1 = v[(i + 1) % 3];
      const Sign o1 = O(p, q, e0), o2 = O(p, q, e1), o3 = O(e0, e1, p), o4 = O(e0, e1, q);
      if (o1 != Sign::zero && o2 != Sign::zero && o1 != o2 && o3 != Sign::zero && o4 != Sign::zero && o3 != o4) return true;
      if ((o1 == Sign::zero && between(p, q, e0)) || (o2 == Sign::zero && between(p, q, e1))) return true;
      if ((o3 == Sign::zero && between(e0, e1, p)) || (o4 == Sign::zero && between(e0, e1, q))) return true;
    }
    return false;
  }

 public:
  bool occluded(const Point3<FT>& p, const Point3<FT>& q, BumpPolicy policy, const FT& eps, const SegmentEnd<FT>& pe = {},
                const SegmentEnd<FT>& qe = {}) const {
    return !visible(p, q, policy, eps, pe, qe);
  }

 private:
  // The triangles the ray may meet; with the watertight shear the BVH's leaf filter also
  // drops those the watertight test misses on their edge signs.
  template <class Visit>
  void for_each_candidate(const Ray3<FT>& ray, Visit visit, const WatertightShear<FT>* shear = nullptr) const {
    if (bvh_) {
      bvh_->traverse(bvh_->query(ray, shear), visit);
    } else {
      for (std::size_t i = 0; i < plain_.size(); ++i)
        if (!visit(i, plain_[i])) return;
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
