// Scene generators for BSP trees and depth sorts: random triangles, cyclic overlaps
// (three mutually overlapping sticks: no order of whole polygons exists) and
// interpenetrating polygons (each pierces the others' planes). Coordinates are
// float-representable, and the sticks are exact parallelograms (planar in every kernel).
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include <sightline/fuzz/generators.hpp>
#include <sightline/fuzz/rng.hpp>
#include <sightline/geom/scene.hpp>

namespace sightline::gen {

using ScenePoints = std::vector<std::vector<std::array<double, 3>>>;

// The scene in kernel k's numbers (k.number of each coordinate).
template <class K>
Scene<typename K::FT> to_scene(const K& k, const ScenePoints& s) {
  Scene<typename K::FT> out;
  for (const auto& poly : s) {
    Polygon3<typename K::FT> p;
    for (const auto& v : poly) p.push_back({k.number(v[0]), k.number(v[1]), k.number(v[2])});
    out.polygons.push_back(p);
  }
  return out;
}

// n triangles with vertices uniform in [-1, 1)³ (floats).
inline ScenePoints random_triangles(Rng& rng, std::size_t n) {
  ScenePoints s(n);
  for (auto& t : s) {
    for (int v = 0; v < 3; ++v) t.push_back({uniform_coordinate(rng), uniform_coordinate(rng), uniform_coordinate(rng)});
    // Reject collinear triples (astronomically rare): nudge until the cross product, exact
    // here in double for these 24-bit coordinates scaled to integers, is nonzero.
    for (;;) {
      const double ux = t[1][0] - t[0][0], uy = t[1][1] - t[0][1], uz = t[1][2] - t[0][2];
      const double vx = t[2][0] - t[0][0], vy = t[2][1] - t[0][1], vz = t[2][2] - t[0][2];
      if (uy * vz - uz * vy != 0 || uz * vx - ux * vz != 0 || ux * vy - uy * vx != 0) break;
      t[2][0] = uniform_coordinate(rng);
    }
  }
  return s;
}

// Three sticks along the sides of a random triangle in the xy plane, each rising along
// its length, so that stick i lies over stick i+1 where they cross: a cycle, seen from
// above (+z). Integer coordinates times a power of two: exact parallelograms.
inline ScenePoints cyclic_sticks(Rng& rng) {
  for (;;) {
    std::array<std::array<std::int64_t, 2>, 3> v;
    for (auto& p : v) p = {rng.uniform_int(-48, 48), rng.uniform_int(-48, 48)};
    const std::int64_t area = (v[1][0] - v[0][0]) * (v[2][1] - v[0][1]) - (v[1][1] - v[0][1]) * (v[2][0] - v[0][0]);
    if (std::llabs(area) < 600) continue;
    const std::int64_t h = rng.uniform_int(4, 16);
    ScenePoints s;
    bool ok = true;
    for (int i = 0; i < 3 && ok; ++i) {
      const auto& a = v[i];
      const auto& b = v[(i + 1) % 3];
      const std::int64_t dx = b[0] - a[0], dy = b[1] - a[1];
      // Extend the side by a quarter at both ends so that neighbours cross near corners.
      const std::int64_t sx = a[0] * 4 - dx, sy = a[1] * 4 - dy, ex = b[0] * 4 + dx, ey = b[1] * 4 + dy;
      const double len = std::sqrt(double(dx * dx + dy * dy));
      const std::int64_t width = rng.uniform_int(8, 20);
      const std::int64_t wx = std::llround(-dy * width / len), wy = std::llround(dx * width / len);
      if (wx == 0 && wy == 0) ok = false;
      const std::int64_t zs = -4 * h + rng.uniform_int(-2, 2), ze = 4 * h + rng.uniform_int(-2, 2);
      s.push_back({{double(sx + wx), double(sy + wy), double(zs)},
                   {double(sx - wx), double(sy - wy), double(zs)},
                   {double(ex - wx), double(ey - wy), double(ze)},
                   {double(ex + wx), double(ey + wy), double(ze)}});
    }
    if (!ok) continue;
    const double scale = std::ldexp(1.0, static_cast<int>(rng.uniform_int(-8, 0)));
    for (auto& poly : s)
      for (auto& p : poly)
        for (double& c : p) c *= scale;
    return s;
  }
}

// n triangles (2 to 4) through a common small region: each straddles the others' planes,
// and they pierce each other.
inline ScenePoints interpenetrating(Rng& rng, std::size_t n) {
  ScenePoints s(n);
  for (auto& t : s) {
    for (;;) {
      t.clear();
      for (int v = 0; v < 3; ++v) {
        std::array<double, 3> p;
        for (double& c : p) c = static_cast<double>(rng.uniform_int(-64, 64));
        t.push_back(p);
      }
      // The triangle must contain points near the centre: keep its centroid near 0.
      double cx = 0, cy = 0, cz = 0;
      for (auto& p : t) cx += p[0], cy += p[1], cz += p[2];
      if (std::fabs(cx) > 24 || std::fabs(cy) > 24 || std::fabs(cz) > 24) continue;
      const double ux = t[1][0] - t[0][0], uy = t[1][1] - t[0][1], uz = t[1][2] - t[0][2];
      const double vx = t[2][0] - t[0][0], vy = t[2][1] - t[0][1], vz = t[2][2] - t[0][2];
      const double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
      if (nx * nx + ny * ny + nz * nz > 400) break;
    }
  }
  const double scale = std::ldexp(1.0, static_cast<int>(rng.uniform_int(-16, -6)));  // inside [-1, 1]³
  for (auto& poly : s)
    for (auto& p : poly)
      for (double& c : p) c *= scale;
  return s;
}

}  // namespace sightline::gen
