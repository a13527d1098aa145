// One entry point for the three back-to-front orders of a scene: a BSP tree (exact under
// exact kernels, splits polygons), Newell's depth sort (splits only what it must, falls
// back to a BSP on cycles) and the painter's sort of whole polygons by one depth key
// (never splits, and is wrong on overlapping polygons: the baseline). Each method's header
// says what it guarantees; this one chooses, and answers in one shape.
//
// The viewpoint is an eye point or a direction (a view at infinity). The BSP needs no
// more; Newell and the painter build their View from it (view_from_eye, which requires
// every vertex strictly in front of the eye, or view_from_direction), and throw as those do.
#pragma once

#include <cstddef>
#include <vector>

#include <sightline/geom/bsp/bsp_tree.hpp>
#include <sightline/geom/depth_sort/newell.hpp>
#include <sightline/geom/depth_sort/painter.hpp>
#include <sightline/geom/depth_sort/view.hpp>
#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/scene.hpp>
#include <sightline/geom/split.hpp>

namespace sightline {

enum class PaintMethod { bsp, newell, painter };

// Where the scene is seen from: an eye point, or (at_infinity) along `direction`.
template <class FT>
struct Viewpoint {
  bool at_infinity;
  Point3<FT> eye;        // when !at_infinity
  Vector3<FT> direction;  // when at_infinity: the direction the rays travel

  static Viewpoint from_eye(const Point3<FT>& e) { return {false, e, e - e}; }
  static Viewpoint from_direction(const Vector3<FT>& d) { return {true, Point3<FT>{d.x, d.y, d.z}, d}; }
};

struct PaintOrderOptions {
  PaintMethod method = PaintMethod::bsp;
  BspOptions bsp = {};                    // method bsp
  DepthSortOptions newell = {};           // method newell
  PainterKey painter_key = PainterKey::centroid;  // method painter
};

// The fragments of the scene in painting order, back to front: pieces of source polygons
// (bsp, newell) or the whole polygons (painter), and how many splits made them.
template <class FT>
struct PaintOrder {
  std::vector<Fragment<FT>> fragments;
  std::size_t splits = 0;
};

// Not for kernels with implicit points (Newell's splits and the painter's keys are rounded there).
template <Kernel K>
  requires(!ImplicitPoints<K>)
PaintOrder<typename K::FT> paint_order(const K& k, const Scene<typename K::FT>& scene, const Viewpoint<typename K::FT>& viewpoint,
                                       const PaintOrderOptions& options = {}) {
  using FT = typename K::FT;
  PaintOrder<FT> out;
  if (options.method == PaintMethod::bsp) {
    const BspTree<K> tree(k, scene, options.bsp);
    out.splits = tree.stats().splits;
    const auto order = viewpoint.at_infinity ? tree.back_to_front_direction(viewpoint.direction) : tree.back_to_front(viewpoint.eye);
    out.fragments.reserve(order.size());
    for (std::size_t f : order) out.fragments.push_back(tree.fragments()[f]);
    return out;
  }
  const View<FT> view = viewpoint.at_infinity ? view_from_direction(k, viewpoint.direction) : view_from_eye(k, scene, viewpoint.eye);
  if (options.method == PaintMethod::newell) {
    DepthSortResult<FT> r = newell_sort(k, scene, view, options.newell);
    out.splits = r.splits;
    out.fragments = std::move(r.fragments);
    return out;
  }
  for (std::size_t i : painter_order(k, scene, view, {options.painter_key})) out.fragments.push_back({i, scene.polygons[i]});
  return out;
}

}  // namespace sightline
