// Scenes: polygons in 3D (triangles are polygons with three vertices), over a kernel's
// number type. Algorithms that need triangles take the fan triangulation of each convex
// polygon, remembering which polygon every triangle came from.
#pragma once

#include <cstddef>
#include <vector>

#include <sightline/geom/point.hpp>

namespace sightline {

template <class FT>
using Polygon3 = std::vector<Point3<FT>>;

template <class FT>
struct Triangle3 {
  Point3<FT> a, b, c;
};

template <class FT>
struct Scene {
  std::vector<Polygon3<FT>> polygons;
};

// A triangle of a scene's fan triangulation and the polygon it belongs to.
template <class FT>
struct SceneTriangle {
  Triangle3<FT> triangle;
  std::size_t polygon;
};

// Fan triangulation (v0, vi, vi+1) of every polygon: exact for convex polygons, which is
// what the scene formats promise; the triangles keep the polygon's orientation.
template <class FT>
std::vector<SceneTriangle<FT>> fan_triangles(const Scene<FT>& scene) {
  std::vector<SceneTriangle<FT>> out;
  for (std::size_t p = 0; p < scene.polygons.size(); ++p) {
    const auto& poly = scene.polygons[p];
    for (std::size_t i = 1; i + 1 < poly.size(); ++i) out.push_back({{poly[0], poly[i], poly[i + 1]}, p});
  }
  return out;
}

}  // namespace sightline
