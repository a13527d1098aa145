// Closed test meshes for ray casting, BSP trees and rendering: icospheres, tori, boxes,
// quantized to an integer grid or rescaled. Faces are triangles (or quads for boxes),
// counter-clockwise seen from outside; vertices are shared between faces by index, so a
// mesh's edges are exactly shared (the point of watertightness tests). Coordinates are
// float-representable, so every kernel sees the same mesh.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <sightline/fuzz/float_grid.hpp>

namespace sightline::meshes {

struct Mesh {
  std::vector<std::array<double, 3>> points;
  std::vector<std::vector<std::size_t>> faces;
};

// Rounds every coordinate to float (so all kernels see identical input).
inline void round_to_float(Mesh& m) {
  for (auto& p : m.points)
    for (double& c : p) c = to_float_grid(c);
}

// Multiplies every coordinate by s and rounds to float.
inline void scale(Mesh& m, double s) {
  for (auto& p : m.points)
    for (double& c : p) c *= s;
  round_to_float(m);
}

// Snaps every coordinate to the integer grid of `cells` steps per unit (then integers
// within float's range: exactly representable).
inline void quantize(Mesh& m, double cells) {
  for (auto& p : m.points)
    for (double& c : p) c = std::round(c * cells);
}

// An icosahedron subdivided `level` times, projected onto the unit sphere:
// 20·4^level triangles.
inline Mesh icosphere(int level) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  Mesh m;
  m.points = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
              {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<std::size_t, 3>> tris = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                                  {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                                  {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                                  {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  auto normalize = [](std::array<double, 3> p) {
    const double r = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    return std::array<double, 3>{p[0] / r, p[1] / r, p[2] / r};
  };
  for (auto& p : m.points) p = normalize(p);
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<std::size_t, std::size_t>, std::size_t> mid;
    auto midpoint = [&](std::size_t a, std::size_t b) {
      const auto key = std::minmax(a, b);
      if (auto it = mid.find(key); it != mid.end()) return it->second;
      const auto& p = m.points[a];
      const auto& q = m.points[b];
      m.points.push_back(normalize({(p[0] + q[0]) / 2, (p[1] + q[1]) / 2, (p[2] + q[2]) / 2}));
      return mid[key] = m.points.size() - 1;
    };
    std::vector<std::array<std::size_t, 3>> next;
    for (const auto& f : tris) {
      const std::size_t a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
      next.push_back({f[0], a, c});
      next.push_back({f[1], b, a});
      next.push_back({f[2], c, b});
      next.push_back({a, b, c});
    }
    tris = std::move(next);
  }
  for (const auto& f : tris) m.faces.push_back({f[0], f[1], f[2]});
  round_to_float(m);
  return m;
}

// A torus around the z axis with radii R > r > 0, nu × nv quads split into triangles.
inline Mesh torus(int nu, int nv, double R = 1.0, double r = 0.4) {
  const double pi = std::acos(-1.0);
  Mesh m;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * pi * i / nu, v = 2 * pi * j / nv;
      m.points.push_back({(R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v)});
    }
  auto id = [&](int i, int j) { return static_cast<std::size_t>(((i % nu) * nv) + (j % nv)); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const std::size_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      m.faces.push_back({a, b, c});
      m.faces.push_back({a, c, d});
    }
  round_to_float(m);
  return m;
}

// The axis-aligned box [lo, hi]^3 as six quads.
inline Mesh box(std::array<double, 3> lo, std::array<double, 3> hi) {
  Mesh m;
  for (int i = 0; i < 8; ++i) m.points.push_back({(i & 1) ? hi[0] : lo[0], (i & 2) ? hi[1] : lo[1], (i & 4) ? hi[2] : lo[2]});
  m.faces = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  round_to_float(m);
  return m;
}

// Both meshes in one (b's vertex indices shifted past a's).
inline Mesh joined(Mesh a, const Mesh& b) {
  const std::size_t base = a.points.size();
  a.points.insert(a.points.end(), b.points.begin(), b.points.end());
  for (auto f : b.faces) {
    for (auto& i : f) i += base;
    a.faces.push_back(f);
  }
  return a;
}

// The mesh as an OFF file's text (coordinates to 17 digits: the doubles exactly).
inline std::string off_text(const Mesh& m) {
  std::ostringstream off;
  off.precision(17);
  off << "OFF\n" << m.points.size() << " " << m.faces.size() << " 0\n";
  for (const auto& p : m.points) off << p[0] << " " << p[1] << " " << p[2] << "\n";
  for (const auto& f : m.faces) {
    off << f.size();
    for (std::size_t i : f) off << " " << i;
    off << "\n";
  }
  return off.str();
}

}  // namespace sightline::meshes
