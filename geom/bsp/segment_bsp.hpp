// Binary space partitioning of segments in the plane (the 2D case of Fuchs, Kedem and
// Naylor), for pictures and for teaching: the same construction as bsp_tree.hpp, where a
// node's line is the line of one source segment, segments that cross it are split with the
// canonical cut (geom/cut.hpp), and segments on it stay at the node.
//
// Precision: every side decision is k.orient2d against the two *input* endpoints of the
// node's source segment, so the tree's shape is exact whenever the predicates are (the
// exact and filtered kernels on input points). Cut points are constructions: exact in exact
// kernels, rounded otherwise (a rounded cut can then lie a hair off its line, and a later
// line may classify it on the wrong side — the 2D `wrong-side-fragment`).
#pragma once

#include <algorithm>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/cut.hpp>
#include <sightline/geom/point.hpp>
#include <sightline/predicates/error.hpp>
#include <sightline/predicates/sign.hpp>

namespace sightline {

template <class FT>
struct Segment2 {
  Point2<FT> a, b;
};

// A piece of input segment `source`.
template <class FT>
struct SegmentFragment {
  Segment2<FT> segment;
  std::size_t source;
};

struct SegmentBspOptions {
  std::size_t max_fragments = 0;  // 0: 64 n + 4096
};

struct SegmentBspStats {
  std::size_t nodes = 0, fragments = 0, depth = 0, splits = 0;
};

template <Kernel K>
class SegmentBsp {
 public:
  using FT = typename K::FT;

  // Builds the tree with the segments' input order as the splitting order. Throws
  // Error(degenerate) for a segment whose endpoints coincide, Error(limit_exceeded) when
  // more than options.max_fragments fragments (0: 64 n + 4096) would be made.
  SegmentBsp(const K& k, const std::vector<Segment2<FT>>& segments, const SegmentBspOptions& options = {})
      : k_(k), sources_(segments) {
    const std::size_t max_fragments = options.max_fragments;
    for (std::size_t i = 0; i < segments.size(); ++i)
      if (compare_lexicographic(k_, segments[i].a, segments[i].b) == Sign::zero)
        throw Error(ErrorCode::degenerate, "segment " + std::to_string(i) + " has coincident endpoints");
    const std::size_t limit = max_fragments ? max_fragments : 64 * segments.size() + 4096;
    if (segments.empty()) return;
    std::vector<SegmentFragment<FT>> all;
    for (std::size_t i = 0; i < segments.size(); ++i) all.push_back({segments[i], i});
    stats_.fragments = all.size();
    // Explicit work stack (the tree can be as deep as the input is long); a work item knows
    // its parent node and side, so children are linked by index (nodes_ may reallocate).
    struct Work {
      std::vector<SegmentFragment<FT>> fragments;
      int parent;
      bool front_side;
      std::size_t depth;
    };
    std::vector<Work> stack;
    stack.push_back({std::move(all), -1, false, 1});
    while (!stack.empty()) {
      Work w = std::move(stack.back());
      stack.pop_back();
      if (w.fragments.empty()) continue;
      const int id = static_cast<int>(nodes_.size());
      if (w.parent < 0) root_ = id;
      else (w.front_side ? nodes_[static_cast<std::size_t>(w.parent)].front : nodes_[static_cast<std::size_t>(w.parent)].back) = id;
      Node node{w.fragments.front().source, {}, -1, -1};
      std::vector<SegmentFragment<FT>> front, back;
      for (const auto& f : w.fragments) classify(node.source, f, node.on, front, back);
      stats_.fragments += front.size() + back.size() + node.on.size() - w.fragments.size();
      if (stats_.fragments > limit)
        throw Error(ErrorCode::limit_exceeded, "segment BSP: more than " + std::to_string(limit) + " fragments (the fragment limit)");
      nodes_.push_back(std::move(node));
      stats_.depth = std::max(stats_.depth, w.depth);
      stack.push_back({std::move(back), id, false, w.depth + 1});
      stack.push_back({std::move(front), id, true, w.depth + 1});
    }
    stats_.nodes = nodes_.size();
  }

  const SegmentBspStats& stats() const { return stats_; }

  // The fragments in painting order for an eye point: every fragment that hides part of
  // another (seen from the eye) comes after it. Segments whose line passes through the eye
  // are seen edge-on; they are listed with their node.
  std::vector<SegmentFragment<FT>> back_to_front(const Point2<FT>& eye) const {
    std::vector<SegmentFragment<FT>> out;
    // (node, stage): stage 0 = descend far side, 1 = emit the node and descend near side.
    std::vector<std::pair<int, int>> stack;
    if (root_ >= 0) stack.push_back({root_, 0});
    while (!stack.empty()) {
      auto [id, stage] = stack.back();
      stack.pop_back();
      const Node& n = nodes_[static_cast<std::size_t>(id)];
      const Segment2<FT>& line = sources_[n.source];
      const bool eye_in_front = k_.orient2d(line.a, line.b, eye) != Sign::negative;
      const int far = eye_in_front ? n.back : n.front, near = eye_in_front ? n.front : n.back;
      if (stage == 0) {
        stack.push_back({id, 1});
        if (far >= 0) stack.push_back({far, 0});
      } else {
        out.insert(out.end(), n.on.begin(), n.on.end());
        if (near >= 0) stack.push_back({near, 0});
      }
    }
    return out;
  }

 private:
  struct Node {
    std::size_t source;                    // the segment whose line this node splits by
    std::vector<SegmentFragment<FT>> on;   // fragments on that line
    int front, back;                       // children (-1: empty)
  };
  // The line's affine function at p (a construction): orient2d's polynomial, as a number.
  FT line_value(const Segment2<FT>& line, const Point2<FT>& p) const {
    return FT(FT(line.b.x - line.a.x) * FT(p.y - line.a.y) - FT(line.b.y - line.a.y) * FT(p.x - line.a.x));
  }

  void classify(std::size_t source, const SegmentFragment<FT>& f, std::vector<SegmentFragment<FT>>& on,
                std::vector<SegmentFragment<FT>>& front, std::vector<SegmentFragment<FT>>& back) {
    const Segment2<FT>& line = sources_[source];
    const Sign sa = k_.orient2d(line.a, line.b, f.segment.a), sb = k_.orient2d(line.a, line.b, f.segment.b);
    if (sa == Sign::zero && sb == Sign::zero) return on.push_back(f);
    if (sa != Sign::negative && sb != Sign::negative) return front.push_back(f);
    if (sa != Sign::positive && sb != Sign::positive) return back.push_back(f);
    // Strictly opposite sides: cut canonically, so both pieces share the same cut point.
    const auto cut = canonical_cut(k_, f.segment.a, f.segment.b, line_value(line, f.segment.a), line_value(line, f.segment.b));
    const Point2<FT> m = cut.apply(f.segment.a, f.segment.b);
    const SegmentFragment<FT> pa{{f.segment.a, m}, f.source}, pb{{m, f.segment.b}, f.source};
    (sa == Sign::positive ? front : back).push_back(pa);
    (sb == Sign::positive ? front : back).push_back(pb);
    ++stats_.splits;
  }

  K k_;
  std::vector<Segment2<FT>> sources_;
  std::vector<Node> nodes_;
  SegmentBspStats stats_;
  int root_ = -1;
};

}  // namespace sightline
