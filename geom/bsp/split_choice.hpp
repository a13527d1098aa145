// The `sampled` splitting-plane choice of BSP trees (SplitHeuristic::sampled): a sampled
// cost among autopartition and axis-aligned candidate planes, so that the tree of a convex
// or nearly convex mesh does not degrade to a list.
//
// An autopartition (every splitting plane a polygon's plane) of a convex polyhedron's faces
// never splits, and every plane has all other faces on one side: the tree is a list of depth
// n and building it classifies n²/2 fragments. Here each node also considers a kd-tree's
// plane: x_a = c, a the axis of the largest extent of the sampled fragments' source points
// (the three input points spanning each one's plane) and c their median a-coordinate (an
// input coordinate, so the plane is exact in every kernel: it is spanned by (c,0,0),
// (c,1,0), (c,0,1) or their permutations). Every candidate (`candidates` polygon planes
// drawn from the sample, and the axis plane) is scored on a sample of at most `sample`
// fragments of the node (all of them when the node has fewer): split_weight · splits +
// |front − back| − coplanar, the coplanar fragments being stored at the node (many coplanar
// faces, as in CAD parts, favour their own plane). The axis plane qualifies only when
// sampled fragments lie strictly on both of its sides, so each child holds fewer fragments
// than its parent and the construction terminates. bench/render_bench measures it.
//
// Every decision is a kernel predicate (side_of_plane, compare_coordinate), so the choice,
// and with it the tree, is the same in every kernel whose predicates agree.
#pragma once

#include <algorithm>
#include <cstddef>
#include <optional>
#include <vector>

#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/plane.hpp>
#include <sightline/geom/split.hpp>
#include <sightline/predicates/sign.hpp>

namespace sightline {

struct SampledSplitOptions {
  std::size_t candidates = 4;    // polygon planes drawn per node
  std::size_t sample = 48;       // fragments each candidate is scored on
  std::size_t split_weight = 8;  // one split costs this much imbalance
};

// The chosen plane: the plane of fragment `fragment` of the node's list, or (axis_plane)
// a new plane that no fragment of the list is the source of.
template <class FT>
struct SplitChoice {
  std::size_t fragment = 0;
  std::optional<SourcePlane<FT>> axis_plane;
};

// The plane x_axis = c, oriented by +e_axis, spanned by input-representable points.
template <Kernel K>
SourcePlane<typename K::FT> axis_plane(const K& k, int axis, const typename K::FT& c) {
  using FT = typename K::FT;
  const FT o = k.zero(), l = k.one();
  auto point = [&](const FT& u, const FT& v) {  // coordinates (c, u, v) rotated so that c is on `axis`
    Point3<FT> p{o, o, o};
    FT* xs[3] = {&p.x, &p.y, &p.z};
    *xs[axis] = c, *xs[(axis + 1) % 3] = u, *xs[(axis + 2) % 3] = v;
    return p;
  };
  const Point3<FT> p = point(o, o), q = point(l, o), r = point(o, l);
  Vector3<FT> n{o, o, o};
  FT* ns[3] = {&n.x, &n.y, &n.z};
  *ns[axis] = l;  // (q − p) × (r − p) = e_{axis+1} × e_{axis+2} = e_axis
  // Projected along `axis`, (p, q, r) runs counter-clockwise in the (axis+1, axis+2) plane.
  return SourcePlane<FT>{{p, q, r}, Plane3<FT>{n, FT(-c)}, axis, Sign::positive};
}

// `below(m)` draws an index in [0, m) (the tree's seeded generator).
template <Kernel K, class Below>
SplitChoice<typename K::FT> choose_sampled_split(const K& k, const std::vector<SourcePlane<typename K::FT>>& planes,
                                                 const std::vector<FragmentOf<K>>& list, const SampledSplitOptions& opt,
                                                 Below&& below, std::vector<Sign>& signs) {
  using FT = typename K::FT;
  SplitChoice<FT> best;
  const std::size_t m = list.size();
  if (m <= 1) return best;
  std::vector<std::size_t> sample;
  if (m <= opt.sample) {
    for (std::size_t i = 0; i < m; ++i) sample.push_back(i);
  } else {
    for (std::size_t i = 0; i < opt.sample; ++i) sample.push_back(below(m));
  }
  struct Score {
    std::size_t splits = 0, front = 0, back = 0, coplanar = 0;
    long long cost(std::size_t w) const {
      const std::size_t imbalance = front > back ? front - back : back - front;
      return static_cast<long long>(w * splits + imbalance) - static_cast<long long>(coplanar);
    }
  };
  auto score = [&](const PlaneThroughPoints<FT>& h, std::size_t self) {
    Score s;
    for (std::size_t i : sample) {
      if (i == self) {
        ++s.coplanar;
        continue;
      }
      switch (classify(k, h, list[i].polygon, signs)) {
        case PlaneSide::straddling: ++s.splits, ++s.front, ++s.back; break;
        case PlaneSide::front: ++s.front; break;
        case PlaneSide::back: ++s.back; break;
        case PlaneSide::coplanar: ++s.coplanar; break;
      }
    }
    return s;
  };
  bool have = false;
  long long best_cost = 0;
  const std::size_t none = static_cast<std::size_t>(-1);
  for (std::size_t c = 0; c < opt.candidates; ++c) {
    const std::size_t f = sample[below(sample.size())];
    const long long cost = score(planes[list[f].source].through, f).cost(opt.split_weight);
    if (!have || cost < best_cost) have = true, best_cost = cost, best.fragment = f;
  }
  std::vector<const Point3<FT>*> vertices;  // input points: the three that span each sampled fragment's source plane
  for (std::size_t i : sample) {
    const auto& t = planes[list[i].source].through;
    vertices.insert(vertices.end(), {&t.p, &t.q, &t.r});
  }
  // The axis of the largest extent of those points (a kd-tree's rule).
  auto coordinate = [](const Point3<FT>& p, int axis) -> const FT& { return axis == 0 ? p.x : (axis == 1 ? p.y : p.z); };
  // The extents are constructed differences: a kernel with exact decisions (implicit,
  // whose FT rounds) compares them in DecisionOf<K>, so that it picks the exact kernel's axis.
  int axis = 0;
  DecisionOf<K> widest = decision_value(k, k.zero());
  for (int a = 0; a < 3; ++a) {
    const auto [lo, hi] = std::minmax_element(vertices.begin(), vertices.end(), [&](const Point3<FT>* u, const Point3<FT>* v) {
      return k.compare_coordinate(*u, *v, a) == Sign::negative;
    });
    const DecisionOf<K> extent = decision_value(k, coordinate(**hi, a)) - decision_value(k, coordinate(**lo, a));
    if (a == 0 || k.compare(extent, widest) == Sign::positive) axis = a, widest = extent;
  }
  const auto mid = vertices.begin() + static_cast<std::ptrdiff_t>(vertices.size() / 2);
  std::nth_element(vertices.begin(), mid, vertices.end(),
                   [&](const Point3<FT>* a, const Point3<FT>* b) { return k.compare_coordinate(*a, *b, axis) == Sign::negative; });
  SourcePlane<FT> plane = axis_plane(k, axis, coordinate(**mid, axis));
  const Score s = score(plane.through, none);
  const bool progress = s.front > s.splits && s.back > s.splits;  // sampled fragments strictly on both sides
  if (progress && (!have || s.cost(opt.split_weight) < best_cost)) best.axis_plane = std::move(plane);
  return best;
}

}  // namespace sightline
