// A bounding volume hierarchy over triangles, generic over the kernel. The boxes and the
// box test are the binary64 box filter of predicates/box_filter.hpp (binned SAH build,
// 4-wide nodes, an AVX2 or SSE2 slab test on four boxes at once, ordered traversal): every
// triangle's box is the enclosure of its exact vertex coordinates rounded outward to
// doubles (geom/kernel/enclosure.hpp), every ray the enclosure of its exact origin and
// direction, and the slab test carries its own rounding-error bound (derived in
// box_filter.hpp). So a box is never rejected when the exact ray crosses the exact box,
// in any kernel, and the BVH finds every hit of the exact ray that the array scan finds.
// A triangle test that rounds effectively tests a slightly moved ray and can accept a ray
// that truly misses the triangle's box by that rounding; for such kernels the box test is
// widened by a slack of 2 gamma(3) of their unit roundoff (what the earlier box test in FT
// did), and tests/geom/ray checks that the BVH still answers what the scan answers. The
// leaves hand the triangles to the kernel's own tests, which keep their exact decisions;
// for watertight rays the leaf filter of box_filter.hpp first drops the triangles whose
// exact edge signs (on the kernel's own sheared coordinates) are proved mixed.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/kernel/enclosure.hpp>
#include <sightline/geom/ray/ray.hpp>
#include <sightline/geom/ray/ray_hits.hpp>
#include <sightline/geom/ray/watertight.hpp>
#include <sightline/geom/scene.hpp>
#include <sightline/predicates/box_filter.hpp>

namespace sightline {

template <Kernel K>
class Bvh {
 public:
  using FT = typename K::FT;
  // A ray prepared for the box filter (its parameter limit only shrinks) and, for the
  // watertight method, for the leaf filter.
  struct Query {
    boxfilter::Ray box;
    boxfilter::EdgeRay edge;
  };

  Bvh(const K& k, const std::vector<Triangle3<FT>>& tris)
      : k_(k), slack_(enclose(k, FT(k.number(2.0) * gamma_bound(k, k.unit_roundoff(), 3))).hi) {
    std::vector<boxfilter::Box> boxes;
    boxes.reserve(tris.size());
    Real scene_max = 0, width = 0;
    for (const auto& t : tris) {
      std::array<boxfilter::Enclosure, 9> e;
      for (int v = 0; v < 3; ++v)
        for (int a = 0; a < 3; ++a) {
          const boxfilter::Enclosure x = enclose(k_, detail::component(v == 0 ? t.a : (v == 1 ? t.b : t.c), a));
          e[static_cast<std::size_t>(3 * v + a)] = x;
          scene_max = std::max({scene_max, std::fabs(x.lo), std::fabs(x.hi)});
          width = std::max(width, x.hi - x.lo);
        }
      auto extent = [&](std::size_t a) { return boxfilter::hull(e[a], e[3 + a], e[6 + a]); };
      boxes.push_back(boxfilter::make_box(extent(0), extent(1), extent(2)));
    }
    tree_ = boxfilter::Hierarchy(boxes);
    // The triangles in leaf order, so that a leaf's triangles are adjacent in memory.
    leaf_tris_.reserve(tris.size());
    for (std::uint32_t i : tree_.order()) leaf_tris_.push_back(tris[i]);
    // The leaf filter's blocks: the low ends of the vertex enclosures, lane by lane.
    blocks_.reserve(tree_.leaves().size());
    for (const auto& [first, count] : tree_.leaves()) {
      boxfilter::Leaf4 b;
      b.first = first;
      for (std::uint32_t i = 0; i < 4; ++i) {
        const Triangle3<FT>& t = leaf_tris_[first + (i < count ? i : 0)];
        for (int v = 0; v < 3; ++v)
          for (int a = 0; a < 3; ++a) b.v[3 * v + a][i] = enclose(k_, detail::component(v == 0 ? t.a : (v == 1 ? t.b : t.c), a)).lo;
      }
      blocks_.push_back(b);
    }
    // The kernel's rounding for the leaf filter: its unit roundoff and its absolute error on
    // underflow (subnormal spacing in IEEE arithmetic, none under exact constructions). The
    // filter is off (keta = inf) where neither is known: MPFR numbers, implicit points whose
    // ray tests round. A kernel with exact ray hits (ray_hits.hpp) decides the exact edge
    // signs in the shear's frame, which keta = 0 covers (its u only widens the bound).
    Real keta = inf();
    if constexpr (K::exact_constructions && (!ImplicitPoints<K> || ExactRayHits<K>)) keta = 0;
    else if constexpr (std::numeric_limits<FT>::is_iec559 && !ImplicitPoints<K>)
      keta = enclose(k_, std::numeric_limits<FT>::denorm_min()).hi;
    edge_ = boxfilter::make_edge_scene(scene_max, width, enclose(k_, k_.unit_roundoff()).hi, keta);
  }

  std::size_t node_count() const { return tree_.node_count(); }

  // The ray for t in (0, +inf), or (0, 1) for a segment ray. With the watertight shear of
  // the ray (the one the leaves' tests use), the leaf filter rejects triangles that the
  // watertight test would miss on their edge signs.
  Query query(const Ray3<FT>& ray, const WatertightShear<FT>* shear = nullptr) const {
    std::array<boxfilter::Enclosure, 3> o, d;
    std::array<Sign, 3> s;
    for (int a = 0; a < 3; ++a) {
      o[a] = enclose(k_, detail::component(ray.origin, a));
      d[a] = enclose(k_, detail::component(ray.direction, a));
      s[a] = k_.sign(detail::component(ray.direction, a));
    }
    Query q{boxfilter::make_ray(o, d, s, slack_), {}};
    if (ray.end) boxfilter::limit(q.box, enclose(k_, k_.one()));
    if (shear) q.edge = boxfilter::make_edge_ray(o, d, shear->kx, shear->ky, shear->kz, edge_);
    return q;
  }

  // From now on, boxes the ray can only enter at t > tmax are skipped.
  void shrink(Query& q, const FT& tmax) const { boxfilter::limit(q.box, enclose(k_, tmax)); }

  // Calls visit(triangle index, triangle) for every triangle in a leaf whose box the ray
  // may cross (nearer boxes first) and that the leaf filter (when the query has it) does not
  // reject, re-reading the query's limit, which visit may shrink; visit returns false to stop.
  template <class Visit>
  void traverse(const Query& q, Visit visit) const {
    const std::vector<std::uint32_t>& order = tree_.order();
    tree_.traverse(q.box, q.edge, blocks_,
                   [&](std::size_t j) { return visit(static_cast<std::size_t>(order[j]), leaf_tris_[j]); });
  }

 private:
  using Real = decltype(boxfilter::Enclosure::hi);
  static constexpr Real inf() { return std::numeric_limits<Real>::infinity(); }

  K k_;
  // The box test's relative slack for kernels whose triangle tests round: 2 gamma(3) of the
  // unit roundoff (0 under exact constructions), as the earlier box test in FT widened its
  // slab parameters; see box_filter.hpp.
  Real slack_;
  // The leaf filter's constants for this scene and kernel (box_filter.hpp).
  boxfilter::EdgeScene edge_;
  boxfilter::Hierarchy tree_;
  std::vector<Triangle3<FT>> leaf_tris_;
  std::vector<boxfilter::Leaf4> blocks_;
};

}  // namespace sightline
