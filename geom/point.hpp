// Points and vectors in 2D and 3D over a kernel's number type.
#pragma once

namespace sightline {

template <class FT>
struct Point2 {
  FT x, y;
};

template <class FT>
struct Point3 {
  FT x, y, z;
};

template <class FT>
struct Vector2 {
  FT x, y;
};

template <class FT>
struct Vector3 {
  FT x, y, z;
};

}  // namespace sightline
