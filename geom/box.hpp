// An axis-aligned box, the one type for every algorithm that bounds geometry (frustum
// culling, the ray BVH): the closed box min <= x <= max coordinate by coordinate.
#pragma once

#include <sightline/geom/point.hpp>

namespace sightline {

template <class FT>
struct Box3 {
  Point3<FT> min, max;
};

}  // namespace sightline
