// Binary space partitioning trees of convex polygons in 3D (Fuchs, Kedem, Naylor 1980),
// generic over the kernel.
//
// A node's plane is the plane of one source polygon (its input points, see geom/split.hpp),
// or with SplitHeuristic::sampled possibly an axis-aligned plane (geom/bsp/split_choice.hpp);
// it splits the fragments that straddle it, and the fragments lying in it stay at the node.
// Queries: back-to-front and front-to-back orders for an eye point or a view direction at
// infinity, visible(P, Q) on the open segment, the first hit of a ray, and the cell of a
// point. Everything decides through kernel predicates, so under exact kernels the tree and
// every answer are exact. Inexact kernels can show `wrong-side-fragment` (a rounded cut
// vertex on the wrong side of a later plane), `crack` (fragments that no longer cover their
// source exactly), `misordered-sample` (the order is then wrong somewhere) and
// `fragment-blowup` (more fragments than the exact tree).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <sightline/geom/bsp/split_choice.hpp>
#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/split.hpp>
#include <sightline/geom/scene.hpp>
#include <sightline/predicates/error.hpp>
#include <sightline/predicates/sign.hpp>

namespace sightline {

// How the splitting plane of a node is chosen among the fragments that reach it.
enum class SplitHeuristic {
  input,         // the first fragment, in input order
  random,        // a fragment drawn uniformly (seeded)
  least_splits,  // of `candidates` drawn fragments, the one whose plane splits fewest
  balanced,      // of `candidates` drawn fragments, the least split_weight·splits + |front − back|
  sampled,       // polygon and axis-aligned planes scored on a sample (geom/bsp/split_choice.hpp)
};

struct BspOptions {
  SplitHeuristic heuristic = SplitHeuristic::least_splits;
  std::uint64_t seed = 1;
  std::size_t candidates = 10;    // gl2ps tries 10 root candidates
  std::size_t split_weight = 8;   // for `balanced`: one split costs this much imbalance
  std::size_t max_fragments = 0;  // 0: 64 n + 4096 for n input polygons
  SampledSplitOptions sampled = {};  // for `sampled`
};

struct BspStats {
  std::size_t nodes = 0, fragments = 0, depth = 0, splits = 0;
};

// The cell a point lies in: below `node`, on the `side` whose child is empty, or on the
// plane of `node` when side is zero.
struct BspCell {
  std::size_t node;
  Sign side;
};

template <Kernel K>
class BspTree {
 public:
  using FT = typename K::FT;
  using Frag = FragmentOf<K>;  // Fragment<FT> for the kernels whose points are coordinates
  static constexpr std::size_t none = static_cast<std::size_t>(-1);

  struct Node {
    std::size_t plane;                    // index into planes(): a source polygon's, or an axis plane after them
    std::vector<std::size_t> fragments;   // indices into fragments(), in this plane
    std::size_t front = none, back = none, parent = none;
    Sign side_in_parent = Sign::zero;     // which child of the parent this node is
  };

  // Builds the tree of `scene` (convex planar polygons; Error(degenerate) otherwise).
  // Throws Error(limit_exceeded) when the fragment limit is exceeded.
  BspTree(const K& k, const Scene<FT>& scene, const BspOptions& options = {})
      : k_(k), planes_(std::make_shared<std::vector<SourcePlane<FT>>>(source_planes(k, scene))) {
    std::vector<Frag> all;
    all.reserve(scene.polygons.size());
    for (std::size_t i = 0; i < scene.polygons.size(); ++i) all.push_back(source_fragment(k_, i, scene.polygons[i]));
    build(std::move(all), options);
  }
  // Builds from fragments whose planes are given (Newell's fallback uses this).
  // (Implicit fragments refer to their planes: pass the vector they were built on; moving it
  // keeps its elements where they are.)
  BspTree(const K& k, std::vector<SourcePlane<FT>> planes, std::vector<Frag> fragments, const BspOptions& options = {})
      : k_(k), planes_(std::make_shared<std::vector<SourcePlane<FT>>>(std::move(planes))) {
    build(std::move(fragments), options);
  }

  const std::vector<Node>& nodes() const { return nodes_; }
  const std::vector<Frag>& fragments() const { return fragments_; }
  const std::vector<SourcePlane<FT>>& planes() const { return *planes_; }
  // The planes, shared: implicit fragments refer to them by address, so a copy of the
  // fragments that outlives the tree keeps this (paint_order does).
  std::shared_ptr<const std::vector<SourcePlane<FT>>> shared_planes() const { return planes_; }
  const BspStats& stats() const { return stats_; }
  std::size_t root() const { return nodes_.empty() ? none : 0; }
  // The node each fragment is stored at.
  const std::vector<std::size_t>& fragment_nodes() const { return fragment_node_; }

  // Fragment indices painted back to front for an eye point: every fragment that hides
  // part of another from the eye comes after it. An eye on a node's plane sees that
  // node's fragments edge-on and nothing of one side through the other, so any order of
  // the two sides is correct there.
  std::vector<std::size_t> back_to_front(const Point3<FT>& eye) const {
    return order([&](std::size_t node) { return k_.side_of_plane(planes()[nodes_[node].plane].through, eye); }, false);
  }
  std::vector<std::size_t> front_to_back(const Point3<FT>& eye) const {
    return order([&](std::size_t node) { return k_.side_of_plane(planes()[nodes_[node].plane].through, eye); }, true);
  }
  // The same for a view direction d at infinity (rays travel along d): the eye lies on the
  // side the plane's normal points to iff n·d < 0. n is constructed from the plane's input
  // points (exact under exact kernels, rounded otherwise); a kernel with implicit points
  // decides the sign of n·d exactly from the input points (k.normal_dot_sign).
  std::vector<std::size_t> back_to_front_direction(const Vector3<FT>& d) const {
    return order([&](std::size_t node) { return eye_side_direction(node, d); }, false);
  }
  std::vector<std::size_t> front_to_back_direction(const Vector3<FT>& d) const {
    return order([&](std::size_t node) { return eye_side_direction(node, d); }, true);
  }

  // Whether the open segment (p, q) meets no fragment (closed polygons). Exact also when p
  // or q lies on a splitting plane: a child is skipped only when the open segment lies in
  // the open half-space opposite to it, so a segment in a node's plane searches both
  // children (the textbook listing assumes p strictly on one side: docs/design.md, errata).
  // Kernels with implicit points decide each fragment from its edge labels, never from its
  // constructed vertices (line_through_labels).
  bool visible(const Point3<FT>& p, const Point3<FT>& q) const {
    if (nodes_.empty()) return true;
    std::vector<std::size_t> stack{0};
    while (!stack.empty()) {
      const std::size_t n = stack.back();
      stack.pop_back();
      const Node& node = nodes_[n];
      const auto& h = planes()[node.plane].through;
      const Sign sp = k_.side_of_plane(h, p), sq = k_.side_of_plane(h, q);
      for (std::size_t f : node.fragments)
        if (segment_meets_fragment(f, p, q, sp, sq)) return false;
      const bool both_on = sp == Sign::zero && sq == Sign::zero;
      const bool reaches_front = sp == Sign::positive || sq == Sign::positive || both_on;
      const bool reaches_back = sp == Sign::negative || sq == Sign::negative || both_on;
      if (reaches_front && node.front != none) stack.push_back(node.front);
      if (reaches_back && node.back != none) stack.push_back(node.back);
    }
    return true;
  }

  // The fragment a ray from `origin` through `through` (two distinct points) meets first,
  // at a parameter t > 0: the first fragment of the front-to-back order that it meets
  // (a nearer one would come earlier in that order). Decided on constructed plane values
  // (exact under exact kernels; under implicit points, on the input points).
  std::optional<std::size_t> first_hit(const Point3<FT>& origin, const Point3<FT>& through) const {
    for (std::size_t f : front_to_back(origin))
      if (ray_meets_fragment(f, origin, through)) return f;
    return std::nullopt;
  }

  // The cell containing p (see BspCell).
  BspCell locate(const Point3<FT>& p) const {
    if (nodes_.empty()) throw Error(ErrorCode::degenerate, "locate: the BSP tree is empty");
    std::size_t n = 0;
    for (;;) {
      const Sign s = k_.side_of_plane(planes()[nodes_[n].plane].through, p);
      if (s == Sign::zero) return {n, s};
      const std::size_t child = s == Sign::positive ? nodes_[n].front : nodes_[n].back;
      if (child == none) return {n, s};
      n = child;
    }
  }

 private:
  struct Task {
    std::vector<Frag> list;
    std::size_t parent;
    Sign side;
    std::size_t depth;
  };

  // A small deterministic generator (splitmix64), so seeded builds agree on every platform.
  struct Rng {
    std::uint64_t s;
    std::uint64_t next() {
      std::uint64_t z = (s += 0x9e3779b97f4a7c15ull);
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
      return z ^ (z >> 31);
    }
    std::size_t below(std::size_t n) { return static_cast<std::size_t>(next() % n); }
  };

  void build(std::vector<Frag> input, const BspOptions& opt) {
    const std::size_t limit = opt.max_fragments ? opt.max_fragments : 64 * input.size() + 4096;
    Rng rng{opt.seed};
    std::size_t live = input.size();
    if (live > limit) throw_limit(limit);
    std::vector<Task> stack;
    if (!input.empty()) stack.push_back({std::move(input), none, Sign::zero, 1});
    std::vector<Sign> signs;
    while (!stack.empty()) {
      Task task = std::move(stack.back());
      stack.pop_back();
      std::size_t pick = 0, plane = 0;
      if (opt.heuristic == SplitHeuristic::sampled) {
        SplitChoice<FT> c = choose_sampled_split(k_, *planes_, task.list, opt.sampled, [&](std::size_t m) { return rng.below(m); }, signs);
        pick = c.axis_plane ? none : c.fragment;
        plane = c.axis_plane ? planes_->size() : task.list[pick].source;
        if (c.axis_plane) add_plane(std::move(*c.axis_plane), task, stack);  // a plane of no polygon, after the sources
      } else {
        pick = choose(task.list, opt, rng, signs);
        plane = task.list[pick].source;
      }
      const std::size_t id = nodes_.size();
      nodes_.push_back({plane, {}, none, none, task.parent, task.side});
      if (task.parent != none) (task.side == Sign::positive ? nodes_[task.parent].front : nodes_[task.parent].back) = id;
      stats_.depth = std::max(stats_.depth, task.depth);
      const SourcePlane<FT>& h = planes()[plane];
      std::vector<Frag> front, back;
      for (std::size_t i = 0; i < task.list.size(); ++i) {
        Frag& f = task.list[i];
        const PlaneSide side = i == pick ? PlaneSide::coplanar : classify(k_, h.through, f.polygon, signs);
        switch (side) {
          case PlaneSide::coplanar: place(std::move(f), id); break;
          case PlaneSide::front: front.push_back(std::move(f)); break;
          case PlaneSide::back: back.push_back(std::move(f)); break;
          case PlaneSide::straddling: {
            Frag a{f.source, {}}, b{f.source, {}};
            split_fragment(k_, h, planes()[f.source], f, signs, a, b);
            ++stats_.splits;
            if (++live > limit) throw_limit(limit);
            front.push_back(std::move(a));
            back.push_back(std::move(b));
            break;
          }
        }
      }
      if (!back.empty()) stack.push_back({std::move(back), id, Sign::negative, task.depth + 1});
      if (!front.empty()) stack.push_back({std::move(front), id, Sign::positive, task.depth + 1});
    }
    stats_.nodes = nodes_.size();
    stats_.fragments = fragments_.size();
  }

  // Appends a plane (the sampled choice's axis planes). Implicit vertices and edge labels
  // refer to planes by address: when the vector must grow, the planes are copied to a
  // larger one and the references of every live fragment (the task's, the stack's and the
  // placed ones: no other exists during the build) are moved to the copies first.
  void add_plane(SourcePlane<FT>&& p, Task& task, std::vector<Task>& stack) {
    if constexpr (!kCoordinateFragments) {
      if (planes_->size() == planes_->capacity()) {
        auto grown = std::make_shared<std::vector<SourcePlane<FT>>>();
        grown->reserve(2 * planes_->size() + 16);
        grown->assign(planes_->begin(), planes_->end());
        const auto lo = reinterpret_cast<std::uintptr_t>(planes_->data());
        const auto hi = reinterpret_cast<std::uintptr_t>(planes_->data() + planes_->size());
        auto moved = [&](const PlaneThroughPoints<FT>* h) -> const PlaneThroughPoints<FT>* {
          const auto a = reinterpret_cast<std::uintptr_t>(h);
          if (a < lo || a >= hi) return h;  // not a plane of this tree (or none)
          return &(*grown)[(a - lo) / sizeof(SourcePlane<FT>)].through;
        };
        auto move_fragment = [&](Frag& f) {
          for (auto& v : f.polygon) k_.remap_planes(v, moved);
          for (auto& e : f.edges) k_.remap_planes(e, moved);
        };
        for (Frag& f : task.list) move_fragment(f);
        for (Task& t : stack)
          for (Frag& f : t.list) move_fragment(f);
        for (Frag& f : fragments_) move_fragment(f);
        planes_ = std::move(grown);
      }
    }
    planes_->push_back(std::move(p));
  }

  [[noreturn]] static void throw_limit(std::size_t limit) {
    throw Error(ErrorCode::limit_exceeded,
                "BSP tree: more than " + std::to_string(limit) + " fragments (the fragment limit; a split blow-up)");
  }

  void place(Frag&& f, std::size_t node) {
    nodes_[node].fragments.push_back(fragments_.size());
    fragment_node_.push_back(node);
    fragments_.push_back(std::move(f));
  }

  // The splitter's index in `list`, by the heuristic.
  std::size_t choose(const std::vector<Frag>& list, const BspOptions& opt, Rng& rng, std::vector<Sign>& signs) const {
    if (list.size() == 1 || opt.heuristic == SplitHeuristic::input) return 0;
    if (opt.heuristic == SplitHeuristic::random) return rng.below(list.size());
    const std::size_t k = std::max<std::size_t>(1, opt.candidates);
    std::vector<std::size_t> cand;
    if (list.size() <= k) {
      for (std::size_t i = 0; i < list.size(); ++i) cand.push_back(i);
    } else {
      for (std::size_t i = 0; i < k; ++i) cand.push_back(rng.below(list.size()));
    }
    std::size_t best = cand[0], best_score = static_cast<std::size_t>(-1);
    for (std::size_t c : cand) {
      const auto& h = planes()[list[c].source].through;
      std::size_t splits = 0, nf = 0, nb = 0;
      for (std::size_t i = 0; i < list.size(); ++i) {
        if (i == c) continue;
        switch (classify(k_, h, list[i].polygon, signs)) {
          case PlaneSide::straddling: ++splits, ++nf, ++nb; break;
          case PlaneSide::front: ++nf; break;
          case PlaneSide::back: ++nb; break;
          case PlaneSide::coplanar: break;
        }
      }
      const std::size_t score = opt.heuristic == SplitHeuristic::least_splits
                                    ? splits
                                    : opt.split_weight * splits + (nf > nb ? nf - nb : nb - nf);
      if (score < best_score) best = c, best_score = score;
    }
    return best;
  }

  Sign eye_side_direction(std::size_t node, const Vector3<FT>& d) const {
    const SourcePlane<FT>& h = planes()[nodes_[node].plane];
    if constexpr (ImplicitPoints<K>) return opposite(k_.normal_dot_sign(h.through, d));
    else return opposite(k_.dot_sign(h.equation.normal, d));
  }

  // In-order traversal: the far side, the node, the near side (reversed for front to back).
  template <class EyeSide>
  std::vector<std::size_t> order(EyeSide eye_side, bool front_to_back) const {
    std::vector<std::size_t> out;
    out.reserve(fragments_.size());
    if (nodes_.empty()) return out;
    struct Item {
      std::size_t node;
      bool emit;
    };
    std::vector<Item> stack{{0, false}};
    while (!stack.empty()) {
      const Item it = stack.back();
      stack.pop_back();
      const Node& node = nodes_[it.node];
      if (it.emit) {
        out.insert(out.end(), node.fragments.begin(), node.fragments.end());
        continue;
      }
      const Sign s = eye_side(it.node);
      // Back to front: eye in front → back child first. The stack pops in reverse.
      std::size_t first = s == Sign::negative ? node.front : node.back;
      std::size_t last = s == Sign::negative ? node.back : node.front;
      if (front_to_back) std::swap(first, last);
      if (last != none) stack.push_back({last, false});
      stack.push_back({it.node, true});
      if (first != none) stack.push_back({first, false});
    }
    return out;
  }

  // The open segment (p, q) against a closed convex fragment, with sp, sq the sides of p
  // and q of the fragment's plane (the node's plane).
  bool segment_meets_fragment(std::size_t f, const Point3<FT>& p, const Point3<FT>& q, Sign sp, Sign sq) const {
    const Frag& frag = fragments_[f];
    if (sp == Sign::zero && sq == Sign::zero) {
      if constexpr (ImplicitPoints<K>) return coplanar_segment_meets_labels(planes()[frag.source], frag, p, q);
      else return coplanar_segment_meets(planes()[frag.source], frag.polygon, p, q);
    }
    if (sp == Sign::zero || sq == Sign::zero || sp == sq) return false;  // the open segment stays off the plane
    // With p and q strictly on opposite sides, n · (q − p) has the sign of q's side.
    if constexpr (ImplicitPoints<K>) return line_through_labels(p, q, frag, sq);
    else return line_through_polygon(p, q, frag.polygon);
  }

  // Whether the line pq passes through the closed convex polygon: the orientations of
  // (p, q, vi, vi+1) never take both signs.
  bool line_through_polygon(const Point3<FT>& p, const Point3<FT>& q, const Polygon3<FT>& poly) const {
    bool pos = false, neg = false;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Sign s = k_.orient3d(p, q, poly[i], poly[(i + 1) % poly.size()]);
      pos = pos || s == Sign::positive;
      neg = neg || s == Sign::negative;
    }
    return !(pos && neg);
  }

  // line_through_polygon for a fragment of implicit points, edge by edge from its labels
  // (ImplicitKernel::edge_orientation), for a line pq crossing its plane at one point with
  // tau = sign(n · (q − p)), n the normal of the fragment's source plane.
  bool line_through_labels(const Point3<FT>& p, const Point3<FT>& q, const Frag& frag, Sign tau) const {
    const auto& own = planes()[frag.source].through;
    bool pos = false, neg = false;
    for (const auto& e : frag.edges) {
      const Sign s = k_.edge_orientation(p, q, own, e, tau);
      pos = pos || s == Sign::positive;
      neg = neg || s == Sign::negative;
      if (pos && neg) return false;
    }
    return true;
  }

  // coplanar_segment_meets for a fragment of implicit points: the closed fragment is the
  // set where every edge's value (ImplicitKernel::coplanar_edge_value, affine along the
  // segment) is ≥ 0, so the parameters t ∈ [0, 1] of the segment inside it form one
  // interval [lo, hi], bounded by where the segment crosses edge lines (ratios of exact
  // values); the open segment meets the fragment iff that interval has an interior point
  // or is a single point strictly between the ends.
  bool coplanar_segment_meets_labels(const SourcePlane<FT>& plane, const Frag& frag, const Point3<FT>& p,
                                     const Point3<FT>& q) const {
    if (compare_lexicographic(k_, drop_axis(p, plane.axis), drop_axis(q, plane.axis)) == Sign::zero) return false;  // empty
    using D = DecisionOf<K>;
    D lo(0), hi(1);
    for (const auto& e : frag.edges) {
      const D gp = k_.coplanar_edge_value(plane.axis, plane.orientation, e, p);
      const D gq = k_.coplanar_edge_value(plane.axis, plane.orientation, e, q);
      const Sign sp = k_.sign(gp), sq = k_.sign(gq);
      if (sp == Sign::negative && sq == Sign::negative) return false;
      if (sp != Sign::negative && sq != Sign::negative) continue;
      const D t(gp / (gp - gq));  // the crossing of the edge's line: inside beyond it (sp < 0) or before it
      if (sp == Sign::negative) {
        if (k_.compare(t, lo) == Sign::positive) lo = t;
      } else if (k_.compare(t, hi) == Sign::negative) {
        hi = t;
      }
    }
    const Sign c = k_.compare(lo, hi);
    return c == Sign::negative || (c == Sign::zero && k_.sign(lo) == Sign::positive && k_.compare(lo, D(1)) == Sign::negative);
  }

  // The open segment (p, q), lying in the polygon's plane, against the closed polygon, in
  // the projection along the plane's axis: it meets the polygon iff both endpoints are in
  // it, or it meets a closed edge.
  bool coplanar_segment_meets(const SourcePlane<FT>& plane, const Polygon3<FT>& poly, const Point3<FT>& p3,
                              const Point3<FT>& q3) const {
    const int axis = plane.axis;
    const Point2<FT> p = drop_axis(p3, axis), q = drop_axis(q3, axis);
    const std::size_t n = poly.size();
    auto inside = [&](const Point2<FT>& x) {
      for (std::size_t i = 0; i < n; ++i) {
        const Sign s = k_.orient2d(drop_axis(poly[i], axis), drop_axis(poly[(i + 1) % n], axis), x);
        if (s != Sign::zero && s != plane.orientation) return false;
      }
      return true;
    };
    if (compare_lexicographic(k_, p, q) == Sign::zero) return false;  // an empty open segment
    if (inside(p) && inside(q)) return true;
    for (std::size_t i = 0; i < n; ++i)
      if (open_meets_closed(p, q, drop_axis(poly[i], axis), drop_axis(poly[(i + 1) % n], axis))) return true;
    return false;
  }

  // The open segment (p, q), p ≠ q, against the closed segment [a, b] in 2D.
  bool open_meets_closed(const Point2<FT>& p, const Point2<FT>& q, const Point2<FT>& a, const Point2<FT>& b) const {
    const Sign o1 = k_.orient2d(p, q, a), o2 = k_.orient2d(p, q, b);
    if (o1 == Sign::zero && o2 == Sign::zero) {  // collinear: overlap of the open and closed intervals
      int axis = k_.compare_coordinate(p, q, 0) != Sign::zero ? 0 : 1;
      const bool pq = k_.compare_coordinate(p, q, axis) == Sign::negative;
      const Point2<FT>& lo = pq ? p : q;
      const Point2<FT>& hi = pq ? q : p;
      const bool ab = k_.compare_coordinate(a, b, axis) != Sign::positive;
      const Point2<FT>& amin = ab ? a : b;
      const Point2<FT>& amax = ab ? b : a;
      return k_.compare_coordinate(amax, lo, axis) == Sign::positive && k_.compare_coordinate(amin, hi, axis) == Sign::negative;
    }
    if (o1 != Sign::zero && o1 == o2) return false;
    // The lines cross at one point, on [a, b]; it is inside (p, q) iff p, q are strictly
    // on opposite sides of line ab.
    const Sign o3 = k_.orient2d(a, b, p), o4 = k_.orient2d(a, b, q);
    return o3 != Sign::zero && o4 != Sign::zero && o3 != o4;
  }

  // Whether the ray from o through t meets fragment f at a parameter t > 0.
  bool ray_meets_fragment(std::size_t f, const Point3<FT>& o, const Point3<FT>& t) const {
    const auto& h = planes()[fragments_[f].source];
    const Sign so = k_.side_of_plane(h.through, o);
    if (so == Sign::zero) return false;  // the ray starts in the plane: it meets it edge-on or not at all
    if constexpr (ImplicitPoints<K>) {
      // Towards the plane iff n · (t − o) has the sign opposite to o's side.
      const Sign tau = k_.normal_dot_sign(h.through, o, t);
      if (tau == Sign::zero || tau == so) return false;
      return line_through_labels(o, t, fragments_[f], tau);
    } else {
      const FT fo = detail::plane_value(h.equation, o), ft = detail::plane_value(h.equation, t);
      if (k_.sign(FT(fo - ft)) != so) return false;  // moving away from the plane, or parallel
      return line_through_polygon(o, t, fragments_[f].polygon);
    }
  }

  K k_;
  // Shared: implicit vertices refer to these planes by address, so they stay where they are
  // when the tree is copied or moved. Only the sampled split choice appends to them (its axis
  // planes, during the build, through add_plane, which moves the references when they move).
  std::shared_ptr<std::vector<SourcePlane<FT>>> planes_;
  static constexpr bool kCoordinateFragments = std::is_same_v<Frag, Fragment<FT>>;
  std::vector<Node> nodes_;
  std::vector<Frag> fragments_;
  std::vector<std::size_t> fragment_node_;
  BspStats stats_;
};

}  // namespace sightline
