// Shared helpers of the ray tests: kernels by type, meshes as scene triangles, rays aimed
// exactly through a mesh's vertices and edge midpoints (double-representable), and exact
// references.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include <gmpxx.h>

#include <sightline/fuzz/generators.hpp>
#include <sightline/fuzz/meshes.hpp>
#include <sightline/fuzz/rng.hpp>
#include <sightline/geom/kernel/kernels.hpp>
#include <sightline/geom/ray/scene_queries.hpp>
#include <sightline/predicates/expansion.hpp>

namespace sltest {

using namespace sightline;

template <class K>
Point3<typename K::FT> P(const K& k, double x, double y, double z) {
  return {k.number(x), k.number(y), k.number(z)};
}
template <class K>
Vector3<typename K::FT> V(const K& k, double x, double y, double z) {
  return {k.number(x), k.number(y), k.number(z)};
}

// The fan triangles of a mesh in kernel k's numbers.
template <class K>
std::vector<SceneTriangle<typename K::FT>> mesh_triangles(const K& k, const meshes::Mesh& m) {
  Scene<typename K::FT> s;
  for (const auto& f : m.faces) {
    Polygon3<typename K::FT> poly;
    for (std::size_t i : f) poly.push_back(P(k, m.points[i][0], m.points[i][1], m.points[i][2]));
    s.polygons.push_back(std::move(poly));
  }
  return fan_triangles(s);
}

struct MeshRay {
  std::array<double, 3> origin, direction;
};

// A ray that passes exactly through x (double arithmetic, checked exact) heading toward the
// mesh centre c: origin = x - 2^m d with d = round(c - x) scaled to small integers. Returns
// false when the origin is not exactly representable.
inline bool aim_through(const std::array<double, 3>& x, const std::array<double, 3>& c, sightline::Rng& rng, MeshRay& out) {
  const double span = std::max({std::fabs(x[0] - c[0]), std::fabs(x[1] - c[1]), std::fabs(x[2] - c[2]), 1e-300});
  const int e = std::ilogb(span);
  std::array<double, 3> d;
  for (int i = 0; i < 3; ++i) {
    // A direction toward the centre with 6 bits, jittered, in units of 2^(e - 5).
    d[i] = std::round((c[i] - x[i]) / std::ldexp(1.0, e - 5)) + static_cast<double>(rng.uniform_int(-3, 3));
  }
  if (d[0] == 0 && d[1] == 0 && d[2] == 0) return false;
  const double t = std::ldexp(1.0, e - 3);  // origin about 4 to 8 radii away
  for (int i = 0; i < 3; ++i) {
    double o, err;
    sightline::expansion::two_diff(x[i], t * d[i], o, err);
    if (err != 0) return false;
    out.origin[i] = o;
    out.direction[i] = d[i];
  }
  return true;
}

}  // namespace sltest
