// A bounding volume hierarchy over triangles, generic over the kernel: boxes are the exact
// coordinate-wise min and max of the vertices (k.compare), the split is the median of the
// centroids along the widest axis (any split is correct; this one is balanced).
//
// The box test is the slab test in FT, made conservative for inexact kernels: every slab
// parameter (x - o) / d carries two roundings, so each entry is lowered and each exit raised
// by 2 gamma(3) of its magnitude (pbrt's bound, section 6.8.2); a ray parallel to a slab is
// decided by exact comparisons of its origin. So a box is never rejected when the true ray
// crosses it, and the BVH finds every hit of the true ray that the array scan finds. (A
// triangle test that rounds can still accept a ray that truly misses the box by its own
// rounding error; such a spurious hit can then differ. tests/geom/ray measures it.)
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <optional>
#include <vector>

#include <sightline/geom/box.hpp>
#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/ray/ray.hpp>
#include <sightline/geom/scene.hpp>

namespace sightline {

template <Kernel K>
class Bvh {
 public:
  using FT = typename K::FT;
  static constexpr std::size_t leaf_size = 4;

  Bvh(const K& k, const std::vector<Triangle3<FT>>& tris)
      : k_(k), u_(k.unit_roundoff()), widen_(FT(k.number(2.0) * gamma_bound(k, u_, 3))) {
    order_.resize(tris.size());
    std::iota(order_.begin(), order_.end(), std::size_t{0});
    if (!tris.empty()) build(tris, 0, tris.size());
  }

  std::size_t node_count() const { return nodes_.size(); }

  // Calls visit(triangle index) for every triangle in a leaf whose box the ray (t in
  // (0, tmax()), tmax() re-read per node so that a first-hit search can shrink it) may
  // cross. visit returns false to stop.
  template <class TMax, class Visit>
  void traverse(const Ray3<FT>& ray, TMax tmax, Visit visit) const {
    if (nodes_.empty()) return;
    std::uint32_t stack[128];
    int top = 0;
    if (!entry(ray, nodes_[0].box, tmax())) return;
    stack[top++] = 0;
    while (top > 0) {
      const std::uint32_t ni = stack[--top];
      const Node& n = nodes_[ni];
      if (n.count > 0) {
        for (std::uint32_t i = 0; i < n.count; ++i)
          if (!visit(order_[n.first + i])) return;
        continue;
      }
      // Children whose box the ray may cross, the nearer entry visited first.
      const std::optional<FT> limit = tmax();
      const std::uint32_t l = n.first, r = right_[ni];
      const std::optional<FT> tl = entry(ray, nodes_[l].box, limit), tr = entry(ray, nodes_[r].box, limit);
      if (tl && tr) {
        const bool left_first = k_.compare(*tl, *tr) != Sign::positive;
        stack[top++] = left_first ? r : l;
        stack[top++] = left_first ? l : r;
      } else if (tl) {
        stack[top++] = l;
      } else if (tr) {
        stack[top++] = r;
      }
    }
  }

  // The conservative slab test (see the header comment): the widened entry parameter, or
  // nothing when the ray (t in (0, tmax)) cannot cross the box.
  std::optional<FT> entry(const Ray3<FT>& ray, const Box3<FT>& b, const std::optional<FT>& tmax) const {
    const FT zero = k_.zero();
    FT tnear = zero;
    std::optional<FT> tfar = tmax;
    for (int a = 0; a < 3; ++a) {
      const FT& o = detail::component(ray.origin, a);
      const FT& d = detail::component(ray.direction, a);
      const FT& lo = detail::component(b.min, a);
      const FT& hi = detail::component(b.max, a);
      const Sign sd = k_.sign(d);
      if (sd == Sign::zero) {
        if (k_.compare(o, lo) == Sign::negative || k_.compare(o, hi) == Sign::positive) return std::nullopt;
        continue;
      }
      FT t0 = FT(FT(lo - o) / d), t1 = FT(FT(hi - o) / d);
      if (sd == Sign::negative) std::swap(t0, t1);
      t0 = FT(t0 - FT(widen_ * k_.abs(t0)));
      t1 = FT(t1 + FT(widen_ * k_.abs(t1)));
      if (k_.compare(t0, tnear) == Sign::positive) tnear = t0;
      if (!tfar || k_.compare(t1, *tfar) == Sign::negative) tfar = t1;
      if (k_.compare(tnear, *tfar) == Sign::positive) return std::nullopt;
    }
    if (tfar && k_.sign(*tfar) == Sign::negative) return std::nullopt;
    return tnear;
  }

 private:
  struct Node {
    Box3<FT> box;
    std::uint32_t first;  // leaf: first index into order_; inner: index of the left child
    std::uint32_t count;  // leaf: number of triangles; inner: 0
  };

  void grow(Box3<FT>& b, const Point3<FT>& p) const {
    if (k_.compare(p.x, b.min.x) == Sign::negative) b.min.x = p.x;
    if (k_.compare(p.y, b.min.y) == Sign::negative) b.min.y = p.y;
    if (k_.compare(p.z, b.min.z) == Sign::negative) b.min.z = p.z;
    if (k_.compare(p.x, b.max.x) == Sign::positive) b.max.x = p.x;
    if (k_.compare(p.y, b.max.y) == Sign::positive) b.max.y = p.y;
    if (k_.compare(p.z, b.max.z) == Sign::positive) b.max.z = p.z;
  }

  // Builds the subtree of order_[first, last) as node nodes_.size(); returns its index.
  std::uint32_t build(const std::vector<Triangle3<FT>>& tris, std::size_t first, std::size_t last) {
    const auto index = static_cast<std::uint32_t>(nodes_.size());
    Box3<FT> box{tris[order_[first]].a, tris[order_[first]].a};
    for (std::size_t i = first; i < last; ++i) {
      const auto& t = tris[order_[i]];
      grow(box, t.a), grow(box, t.b), grow(box, t.c);
    }
    nodes_.push_back(Node{box, 0, 0});
    if (last - first <= leaf_size) {
      nodes_[index].first = static_cast<std::uint32_t>(first);
      nodes_[index].count = static_cast<std::uint32_t>(last - first);
      return index;
    }
    // Widest axis of the box (a construction: it only steers the split).
    const Vector3<FT> ext = box.max - box.min;
    int axis = 0;
    if (k_.compare(ext.y, detail::component(ext, axis)) == Sign::positive) axis = 1;
    if (k_.compare(ext.z, detail::component(ext, axis)) == Sign::positive) axis = 2;
    std::vector<FT>& key = key_;
    if (key.size() != tris.size()) key.assign(tris.size(), k_.zero());
    for (std::size_t i = first; i < last; ++i) {
      const auto& t = tris[order_[i]];
      key[order_[i]] = FT(FT(detail::component(t.a, axis) + detail::component(t.b, axis)) + detail::component(t.c, axis));
    }
    const std::size_t mid = first + (last - first) / 2;
    std::nth_element(order_.begin() + static_cast<std::ptrdiff_t>(first), order_.begin() + static_cast<std::ptrdiff_t>(mid),
                     order_.begin() + static_cast<std::ptrdiff_t>(last),
                     [&](std::size_t a, std::size_t b) { return k_.compare(key[a], key[b]) == Sign::negative; });
    // An inner node keeps its left child in `first` and its right child in right_.
    const std::uint32_t left = build(tris, first, mid);
    const std::uint32_t right = build(tris, mid, last);
    nodes_[index].first = left;
    nodes_[index].count = 0;
    right_.resize(nodes_.size());
    right_[index] = right;
    return index;
  }

  K k_;
  FT u_, widen_;
  std::vector<Node> nodes_;
  std::vector<std::uint32_t> right_;
  std::vector<std::size_t> order_;
  std::vector<FT> key_;  // split keys, reused while building
};

}  // namespace sightline
