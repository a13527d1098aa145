// The painter's algorithm as most plotting code does it (matplotlib's mplot3d sorts by the
// mean depth): sort whole polygons far to near by one depth key per polygon. It is a
// heuristic: cyclic overlaps and interpenetrating polygons are drawn wrong in every kernel
// (failure mode `misordered-sample`); it is here as the baseline the exact methods beat.
#pragma once

#include <algorithm>
#include <cstddef>
#include <numeric>
#include <vector>

#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/split.hpp>
#include <sightline/geom/depth_sort/view.hpp>
#include <sightline/geom/scene.hpp>

namespace sightline {

enum class PainterKey { centroid, min, max };

struct PainterOptions {
  PainterKey key = PainterKey::centroid;  // the one depth per polygon: mean, nearest or farthest vertex depth
};

// Polygon indices of `scene` painted back to front (decreasing key; ties keep scene order).
// The depth keys are constructed in DecisionOf<K> from the view in those numbers (FT for the
// coordinate kernels; exact rationals under implicit, whose view is then the exact kernel's:
// paint_order's decision_view), so a kernel with exact decisions orders as the exact kernel.
template <Kernel K>
std::vector<std::size_t> painter_order(const K& k, const Scene<typename K::FT>& scene, const View<DecisionOf<K>>& view,
                                       const PainterOptions& options = {}) {
  const PainterKey key = options.key;
  using FT = DecisionOf<K>;
  struct Key {
    FT value;           // the sum of the depths (centroid), or the min or max depth
    std::size_t count;  // vertices summed (centroid), else 1
  };
  std::vector<Key> keys;
  keys.reserve(scene.polygons.size());
  for (const auto& poly : scene.polygons) {
    if (poly.empty()) throw Error(ErrorCode::wrong_arity, "painter: a polygon without vertices");
    Key kv{view_depth(view, decision_value(k, poly[0])), key == PainterKey::centroid ? poly.size() : 1};
    for (std::size_t i = 1; i < poly.size(); ++i) {
      const FT z = view_depth(view, decision_value(k, poly[i]));
      if (key == PainterKey::centroid) kv.value = FT(kv.value + z);
      else if ((key == PainterKey::min) == (k.compare(z, kv.value) == Sign::negative)) kv.value = z;
    }
    keys.push_back(std::move(kv));
  }
  // Compare the means a/n and b/m as a·m and b·n (integer multiples by repeated addition:
  // no division, and no number type named here).
  auto times = [](const FT& x, std::size_t n) {
    FT r = x;
    for (std::size_t i = 1; i < n; ++i) r = FT(r + x);
    return r;
  };
  std::vector<std::size_t> order(scene.polygons.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const Key& ka = keys[a];
    const Key& kb = keys[b];
    if (ka.count == kb.count) return k.compare(ka.value, kb.value) == Sign::positive;
    return k.compare(times(ka.value, kb.count), times(kb.value, ka.count)) == Sign::positive;
  });
  return order;
}

}  // namespace sightline
