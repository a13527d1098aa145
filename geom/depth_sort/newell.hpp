// Newell, Newell and Sancha's depth sort (1972), generic over the kernel.
//
// Fragments start sorted by their farthest depth. The farthest, P, is painted once no
// other fragment Q could be hidden by it, which one of these tests shows, cheapest first:
//   1. depth extents: P lies entirely at least as deep as Q;
//   2, 3. screen x and y extents do not overlap;
//   4. P lies entirely on the far side of Q's plane (or in it);
//   5. Q lies entirely on the eye's side of P's plane (or in it);
//   6. the projections' interiors are disjoint: a plane through the eye and an edge of P
//      or Q separates them (exact, on the fragments' vertices; no projected coordinates).
// Otherwise, if Q cannot hide P (tests 4 and 5 with the roles swapped) Q moves to the
// front and is marked; if it cannot be decided, or Q was marked already (a cycle), a
// straddling one of the two is split by the other's plane (geom/split.hpp). A cycle in which
// neither straddles the other's plane (the cycle runs through a third fragment) is broken
// by ordering the remaining fragments with a BSP tree, which always succeeds; `fallbacks`
// counts how often. So the sort always terminates; a step limit turns a kernel whose
// rounded decisions contradict each other (inexact kernels only) into Error(no_convergence),
// the failure mode `nontermination`; more fragments than the limit is Error(limit_exceeded).
// Under exact kernels every decision is exact and the order is correct for every sample ray.
#pragma once

#include <algorithm>
#include <cstddef>
#include <deque>
#include <optional>
#include <utility>
#include <string>
#include <vector>

#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/bsp/bsp_tree.hpp>
#include <sightline/geom/split.hpp>
#include <sightline/geom/depth_sort/view.hpp>
#include <sightline/geom/scene.hpp>

namespace sightline {

template <class FT>
struct DepthSortResult {
  std::vector<Fragment<FT>> fragments;  // back to front
  std::vector<SourcePlane<FT>> planes;  // of the source polygons
  std::size_t splits = 0, moves = 0, fallbacks = 0;
};

struct DepthSortOptions {
  std::size_t max_fragments = 0;  // 0: 64 n + 4096
  std::size_t max_steps = 0;      // 0: 64 n² + 65536 pair tests
};

// Not for kernels with implicit points: its splits construct rounded coordinates there.
template <Kernel K>
  requires(!ImplicitPoints<K>)
class NewellSort {
 public:
  using FT = typename K::FT;

  NewellSort(const K& k, const View<FT>& view) : k_(k), view_(view) {}

  DepthSortResult<FT> run(const Scene<FT>& scene, const DepthSortOptions& opt = {}) {
    DepthSortResult<FT> out;
    out.planes = source_planes(k_, scene);
    planes_ = &out.planes;
    const std::size_t n = scene.polygons.size();
    const std::size_t frag_limit = opt.max_fragments ? opt.max_fragments : 64 * n + 4096;
    const std::size_t step_limit = opt.max_steps ? opt.max_steps : 64 * n * n + 65536;
    std::deque<Item> list;
    for (std::size_t i = 0; i < n; ++i) list.push_back(make_item({i, scene.polygons[i]}));
    std::stable_sort(list.begin(), list.end(), [&](const Item& a, const Item& b) { return k_.compare(a.zmax, b.zmax) == Sign::positive; });
    std::size_t steps = 0, live = n;
    std::vector<Sign> signs;
    while (!list.empty()) {
      bool restart = false;
      for (std::size_t j = 1; j < list.size() && !restart; ++j) {
        if (++steps > step_limit)
          throw Error(ErrorCode::no_convergence, "depth sort: no order after " + std::to_string(step_limit) + " tests (nontermination)");
        Item& p = list[0];
        Item& q = list[j];
        if (cannot_hide(p, q)) continue;
        const bool q_can_go_first = plane_tests(q, p);
        if (q_can_go_first && !q.moved) {
          Item moved = std::move(q);
          moved.moved = true;
          list.erase(list.begin() + static_cast<std::ptrdiff_t>(j));
          list.push_front(std::move(moved));
          ++out.moves;
          restart = true;
          continue;
        }
        // Undecided, or a cycle: split a straddling one by the other's plane.
        if (straddles(q, p.fragment.source, signs)) {
          replace_by_split(list, j, p.fragment.source, signs, out, live, frag_limit);
        } else if (straddles(p, q.fragment.source, signs)) {
          replace_by_split(list, 0, q.fragment.source, signs, out, live, frag_limit);
        } else {
          fallback(list, out);
          return out;
        }
        restart = true;
      }
      if (restart) continue;
      out.fragments.push_back(std::move(list.front().fragment));
      list.pop_front();
    }
    return out;
  }

 private:
  struct Item {
    Fragment<FT> fragment;
    FT zmin, zmax, xmin, xmax, ymin, ymax;
    Sign eye;  // the eye's side of the fragment's plane
    bool moved = false;
    // The planes (by source) that cut this fragment out, and its side of each: known by
    // construction, so a rounded cut vertex cannot make the piece straddle that plane
    // again (which would split it forever in inexact kernels).
    std::vector<std::pair<std::size_t, Sign>> cut_by{};
  };
  static std::optional<Sign> known_side(const Item& it, std::size_t plane) {
    for (const auto& [p, s] : it.cut_by)
      if (p == plane) return s;
    return std::nullopt;
  }

  Item make_item(Fragment<FT> f) {
    const Sign eye = eye_side(k_, view_, planes_->at(f.source));
    const FT z0 = view_depth(view_, f.polygon.at(0));
    const Point2<FT> s0 = screen_point(k_, view_, f.polygon[0]);
    Item it{std::move(f), z0, z0, s0.x, s0.x, s0.y, s0.y, eye, false};
    for (std::size_t i = 1; i < it.fragment.polygon.size(); ++i) {
      const auto& v = it.fragment.polygon[i];
      const FT z = view_depth(view_, v);
      const Point2<FT> s = screen_point(k_, view_, v);
      widen(it.zmin, it.zmax, z), widen(it.xmin, it.xmax, s.x), widen(it.ymin, it.ymax, s.y);
    }
    return it;
  }
  void widen(FT& lo, FT& hi, const FT& v) const {
    if (k_.compare(v, lo) == Sign::negative) lo = v;
    if (k_.compare(v, hi) == Sign::positive) hi = v;
  }

  // Whether P, painted before Q, cannot cover any part of Q (tests 1–6).
  bool cannot_hide(const Item& p, const Item& q) const {
    if (p.eye == Sign::zero || q.eye == Sign::zero) return true;  // seen edge-on: no area on screen
    if (k_.compare(p.zmin, q.zmax) != Sign::negative) return true;
    if (k_.compare(p.xmax, q.xmin) != Sign::positive || k_.compare(q.xmax, p.xmin) != Sign::positive) return true;
    if (k_.compare(p.ymax, q.ymin) != Sign::positive || k_.compare(q.ymax, p.ymin) != Sign::positive) return true;
    if (plane_tests(p, q)) return true;
    return projections_disjoint(p.fragment.polygon, q.fragment.polygon);
  }

  // Tests 4 and 5: P entirely on the far side of Q's plane, or Q entirely on the eye's
  // side of P's plane (closed sides).
  bool plane_tests(const Item& p, const Item& q) const {
    if (all_on_side(q.fragment.source, p, opposite(q.eye))) return true;
    return all_on_side(p.fragment.source, q, p.eye);
  }
  bool all_on_side(std::size_t plane, const Item& it, Sign side) const {
    if (it.fragment.source == plane) return true;  // in the plane
    if (const auto known = known_side(it, plane)) return *known == side;
    const SourcePlane<FT>& h = planes_->at(plane);
    for (const auto& v : it.fragment.polygon) {
      const Sign s = k_.side_of_plane(h.through, v);
      if (s != Sign::zero && s != side) return false;
    }
    return true;
  }

  // Test 6: some plane through the eye and an edge of either polygon has one polygon on
  // each closed side (separating axes of two convex polygons are their edges' lines).
  bool projections_disjoint(const Polygon3<FT>& a, const Polygon3<FT>& b) const {
    return separated_by_edges_of(a, a, b) || separated_by_edges_of(b, a, b);
  }
  bool separated_by_edges_of(const Polygon3<FT>& e, const Polygon3<FT>& a, const Polygon3<FT>& b) const {
    for (std::size_t i = 0; i < e.size(); ++i) {
      const auto& u = e[i];
      const auto& w = e[(i + 1) % e.size()];
      if (!edge_plane_is_proper(k_, view_, u, w)) continue;
      const Sign sa = side_of_all(u, w, a), sb = side_of_all(u, w, b);
      // Closed sides: opposite signs, or one polygon in the plane (edge-on from the eye).
      if (sa != sides_mixed && sb != sides_mixed && (sa == Sign::zero || sb == Sign::zero || sa != sb)) return true;
    }
    return false;
  }
  // The common side of every vertex of poly (zero when all are on the plane), or
  // sides_mixed when vertices lie strictly on both sides.
  static constexpr Sign sides_mixed = static_cast<Sign>(2);
  Sign side_of_all(const Point3<FT>& u, const Point3<FT>& w, const Polygon3<FT>& poly) const {
    bool pos = false, neg = false;
    for (const auto& v : poly) {
      const Sign s = edge_plane_side(k_, view_, u, w, v);
      pos = pos || s == Sign::positive;
      neg = neg || s == Sign::negative;
    }
    if (pos && neg) return sides_mixed;
    return pos ? Sign::positive : (neg ? Sign::negative : Sign::zero);
  }

  bool straddles(const Item& it, std::size_t plane, std::vector<Sign>& signs) const {
    if (it.fragment.source == plane || known_side(it, plane)) return false;
    return classify(k_, planes_->at(plane).through, it.fragment.polygon, signs) == PlaneSide::straddling;
  }

  void replace_by_split(std::deque<Item>& list, std::size_t index, std::size_t plane, const std::vector<Sign>& signs,
                        DepthSortResult<FT>& out, std::size_t& live, std::size_t limit) {
    Fragment<FT> a{list[index].fragment.source, {}}, b{list[index].fragment.source, {}};
    split_polygon(k_, planes_->at(plane).equation, list[index].fragment.polygon, signs, a.polygon, b.polygon);
    auto cut_a = list[index].cut_by, cut_b = cut_a;
    cut_a.push_back({plane, Sign::positive}), cut_b.push_back({plane, Sign::negative});
    ++out.splits;
    if (++live > limit)
      throw Error(ErrorCode::limit_exceeded, "depth sort: more than " + std::to_string(limit) + " fragments (the fragment limit)");
    list[index] = make_item(std::move(a));
    list[index].cut_by = std::move(cut_a);
    list.insert(list.begin() + static_cast<std::ptrdiff_t>(index) + 1, make_item(std::move(b)));
    list[index + 1].cut_by = std::move(cut_b);
    // Keep the farthest-first start order among the two pieces and the head.
    if (index == 0 && k_.compare(list[1].zmax, list[0].zmax) == Sign::positive) std::swap(list[0], list[1]);
  }

  void fallback(std::deque<Item>& list, DepthSortResult<FT>& out) {
    ++out.fallbacks;
    std::vector<Fragment<FT>> rest;
    for (auto& it : list) rest.push_back(std::move(it.fragment));
    list.clear();
    BspTree<K> tree(k_, *planes_, std::move(rest), BspOptions{SplitHeuristic::least_splits});
    const auto order = view_.at_infinity ? tree.back_to_front_direction(view_.axis) : tree.back_to_front(view_.eye);
    out.splits += tree.stats().splits;
    for (std::size_t f : order) out.fragments.push_back(tree.fragments()[f]);
  }

  K k_;
  View<FT> view_;
  const std::vector<SourcePlane<FT>>* planes_ = nullptr;
};

// Convenience: Newell's sort of `scene` for `view`.
template <Kernel K>
  requires(!ImplicitPoints<K>)
DepthSortResult<typename K::FT> newell_sort(const K& k, const Scene<typename K::FT>& scene, const View<typename K::FT>& view,
                                            const DepthSortOptions& opt = {}) {
  return NewellSort<K>(k, view).run(scene, opt);
}

}  // namespace sightline
