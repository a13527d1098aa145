// Oriented planes in 3D, in the two forms the predicates take.
#pragma once

#include <sightline/geom/point.hpp>

namespace sightline {

// The plane n . x + d = 0; its positive side is the one the normal n points to.
template <class FT>
struct Plane3 {
  Vector3<FT> normal;
  FT offset;
};

// The plane through p, q, r, oriented by the normal (q - p) x (r - p): its positive side
// is the one from which p, q, r appear counter-clockwise.
template <class FT>
struct PlaneThroughPoints {
  Point3<FT> p, q, r;
};

}  // namespace sightline
