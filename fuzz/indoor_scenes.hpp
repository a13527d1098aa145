// Indoor scenes for the sector and portal ops and tests: a grid of nx × ny rooms of
// w × d × h (the box [0, nx w] × [0, ny d] × [0, h] bounds them, so no outer walls), each
// inner wall a vertical rectangle with at most one opening (a window, or a door when it
// starts at the floor), cut into the up to four convex rectangles around the opening.
// Coordinates are floats (the cases' rule), so every kernel reads the same scene.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include <sightline/fuzz/bsp_scenes.hpp>
#include <sightline/fuzz/float_grid.hpp>
#include <sightline/fuzz/rng.hpp>
#include <sightline/geom/portal/sectors.hpp>

namespace sightline::gen {

// An opening [u0, u1] × [z0, z1] in wall coordinates (u along the wall from its low end);
// u0 >= u1 or z0 >= z1 is a solid wall.
struct Opening {
  double u0 = 0, u1 = 0, z0 = 0, z1 = 0;
  bool present() const { return u0 < u1 && z0 < z1; }
};

struct RoomGrid {
  int nx = 1, ny = 1;
  double w = 4, d = 4, h = 3;
  std::vector<Opening> openings;  // one per inner wall, in wall order (inner_walls)
};

// An inner wall: on the plane x = c (normal_axis 0) or y = c (normal_axis 1), spanning
// [u_low, u_low + length] along the other horizontal axis; between rooms `a` (below c) and
// `b` (above), rooms numbered i + nx j.
struct InnerWall {
  int normal_axis;
  double c, u_low, length;
  int a, b;
};

// Vertical walls x = i w (i = 1..nx-1, row j) first, then y = j d (j = 1..ny-1, column i).
inline std::vector<InnerWall> inner_walls(const RoomGrid& g) {
  std::vector<InnerWall> out;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 1; i < g.nx; ++i) out.push_back({0, i * g.w, j * g.d, g.d, (i - 1) + g.nx * j, i + g.nx * j});
  for (int j = 1; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) out.push_back({1, j * g.d, i * g.w, g.w, i + g.nx * (j - 1), i + g.nx * j});
  return out;
}

// A point of wall `iw` at wall coordinates (u, z).
inline std::array<double, 3> wall_point(const InnerWall& iw, double u, double z) {
  return iw.normal_axis == 0 ? std::array<double, 3>{iw.c, iw.u_low + u, z} : std::array<double, 3>{iw.u_low + u, iw.c, z};
}

// The convex pieces of every inner wall around its opening (rectangles of positive area);
// `owner`, when given, receives each piece's inner wall (its index in inner_walls).
inline ScenePoints room_grid_walls(const RoomGrid& g, std::vector<std::size_t>* owner = nullptr) {
  ScenePoints s;
  const auto walls = inner_walls(g);
  std::size_t current = 0;
  auto rect = [&](const InnerWall& iw, double u0, double u1, double z0, double z1) {
    if (!(u0 < u1 && z0 < z1)) return;
    s.push_back({wall_point(iw, u0, z0), wall_point(iw, u1, z0), wall_point(iw, u1, z1), wall_point(iw, u0, z1)});
    if (owner) owner->push_back(current);
  };
  for (std::size_t i = 0; i < walls.size(); ++i) {
    current = i;
    const InnerWall& iw = walls[i];
    const Opening o = i < g.openings.size() ? g.openings[i] : Opening{};
    if (!o.present()) {
      rect(iw, 0, iw.length, 0, g.h);
      continue;
    }
    rect(iw, 0, o.u0, 0, g.h);
    rect(iw, o.u1, iw.length, 0, g.h);
    rect(iw, o.u0, o.u1, 0, o.z0);
    rect(iw, o.u0, o.u1, o.z1, g.h);
  }
  return s;
}

// Indoor scene families: 0 a grid of rooms with windows and doors at random positions,
// 1 a long corridor (a row of rooms) with openings at awkward positions (touching a side
// wall, the floor or the ceiling, a few float ulps wide), 2 solid walls here and there.
inline RoomGrid random_room_grid(Rng& rng, int family, std::size_t max_walls) {
  RoomGrid g;
  if (family == 1) g.nx = int(rng.uniform_int(3, 12)), g.ny = 1;
  else g.nx = int(rng.uniform_int(1, 4)), g.ny = int(rng.uniform_int(1, 4));
  while (inner_walls(g).size() > max_walls) g.nx > 1 ? --g.nx : --g.ny;
  g.w = float(rng.uniform(2, 8)), g.d = float(rng.uniform(2, 8)), g.h = float(rng.uniform(2, 4));
  for (const InnerWall& iw : inner_walls(g)) {
    Opening o;
    if (family == 2 && rng.uniform_int(0, 2) == 0) {
      g.openings.push_back(o);
      continue;
    }
    const double len = iw.length;
    double a = rng.uniform(0, len), b = rng.uniform(0, len);
    if (a > b) std::swap(a, b);
    if (family == 1) {
      switch (rng.uniform_int(0, 3)) {
        case 0: a = 0; break;                                          // touching the low side wall
        case 1: b = len; break;                                        // touching the high side wall
        case 2: b = std::nextafter(float(a), float(len)); break;       // one float ulp wide
        default: break;
      }
    }
    double z0 = rng.coin() ? 0 : rng.uniform(0, g.h), z1 = rng.uniform(z0, g.h);
    if (family == 1 && rng.coin()) z1 = g.h;
    o.u0 = float(a), o.u1 = float(b), o.z0 = float(z0), o.z1 = float(z1);
    if (!(o.u0 < o.u1)) o.u1 = std::nextafter(float(o.u0), float(len) + 1);
    if (!(o.z0 < o.z1)) o.z1 = std::nextafter(float(o.z0), float(g.h) + 1);
    o.u1 = std::min(o.u1, len), o.z1 = std::min(o.z1, g.h);
    g.openings.push_back(o);
  }
  return g;
}

// A room grid whose inner walls `mirror` (one mark per inner wall) are mirrors: every piece
// of such a wall reflects, on both faces.
struct MirrorGrid {
  RoomGrid grid;
  std::vector<bool> mirror;
};

// The marks of room_grid_walls(g)'s pieces: a piece of a mirror wall is a mirror.
inline std::vector<bool> room_grid_mirror_marks(const RoomGrid& g, const std::vector<bool>& mirror_walls) {
  std::vector<std::size_t> owner;
  room_grid_walls(g, &owner);
  std::vector<bool> out;
  for (std::size_t o : owner) out.push_back(o < mirror_walls.size() && mirror_walls[o]);
  return out;
}

// Mirrors facing mirrors, in two rows of rooms (so that rooms seen in a mirror have a wall
// beside them, the row behind): half the grids are three rooms a row whose middle room in
// row 0 has a mirror on both its walls (each solid, or with a window in it, so the rooms
// beside are seen through the mirror's frame); half are a corridor of 3 to 8 rooms a row
// whose row 0 ends in a solid mirror, with a mirror on its first wall at times. The other
// walls have random openings (a third of the walls between the rows are solid).
inline MirrorGrid random_mirror_grid(Rng& rng) {
  MirrorGrid m;
  RoomGrid& g = m.grid;
  const bool parallel = rng.coin();
  g.nx = parallel ? 3 : int(rng.uniform_int(3, 8)), g.ny = 2;
  // Out of line: GCC 12's SLP vectorizer drops all but one of three inline float round trips
  // (docs/kernels.md), and a room size off the float grid puts a wall's end an ulp past the
  // bounds (nx w computed two ways).
  g.w = to_float_grid(rng.uniform(2, 8)), g.d = to_float_grid(rng.uniform(2, 8)), g.h = to_float_grid(rng.uniform(2, 4));
  const auto walls = inner_walls(g);
  const std::size_t row0 = std::size_t(g.nx - 1);  // the walls x = i w of row 0 come first
  m.mirror.assign(walls.size(), false);
  for (std::size_t i = 0; i < walls.size(); ++i) {
    const bool end = i + 1 == row0;
    const bool mirror = i < row0 && (parallel || end || (i == 0 && rng.coin()));
    m.mirror[i] = mirror;
    Opening o;
    const bool solid = (mirror && !parallel && end) || (mirror && rng.coin()) || (i >= 2 * row0 && rng.uniform_int(0, 2) == 0);
    if (!solid) {
      double a = rng.uniform(0, walls[i].length), b = rng.uniform(0, walls[i].length);
      if (a > b) std::swap(a, b);
      const double z0 = rng.coin() ? 0 : rng.uniform(0, g.h), z1 = rng.uniform(z0, g.h);
      o = {float(a), float(b), float(z0), float(z1)};
      if (!(o.u0 < o.u1) || !(o.z0 < o.z1)) o = {};
    }
    g.openings.push_back(o);
  }
  return m;
}

// A room grid turned about the z axis, for walls that are not axis-aligned: grid point
// (a, b, z) goes to ((4a − 3b) / 8 + 3 ny d / 8, (3a + 4b) / 8, z), a turn by atan(3/4)
// (about 36.87°) scaled by 5/8. With every grid coordinate a multiple of 1/64 below 2^10
// (quantize_grid), each image is a float, so every kernel reads the same walls, and a
// wall's pieces stay exactly in its plane.
inline std::array<double, 3> turned_point(const RoomGrid& g, const std::array<double, 3>& p) {
  return {(4 * p[0] - 3 * p[1]) / 8 + 3 * g.ny * g.d / 8, (3 * p[0] + 4 * p[1]) / 8, p[2]};
}

// The grid's sizes and openings rounded to multiples of 1/64 (an opening that closes up gets
// one step).
inline void quantize_grid(RoomGrid& g) {
  auto q = [](double x) { return std::round(x * 64) / 64; };
  g.w = std::max(q(g.w), 1.0), g.d = std::max(q(g.d), 1.0), g.h = std::max(q(g.h), 1.0);
  const auto walls = inner_walls(g);
  for (std::size_t i = 0; i < g.openings.size() && i < walls.size(); ++i) {
    Opening& o = g.openings[i];
    if (!o.present()) continue;
    o.u0 = std::min(q(o.u0), walls[i].length - 1.0 / 64), o.u1 = std::min(std::max(q(o.u1), o.u0 + 1.0 / 64), walls[i].length);
    o.z0 = std::min(q(o.z0), g.h - 1.0 / 64), o.z1 = std::min(std::max(q(o.z1), o.z0 + 1.0 / 64), g.h);
  }
}

// room_grid_walls(g) turned, and the box of the turned grid.
inline ScenePoints turned_grid_walls(const RoomGrid& g) {
  ScenePoints s = room_grid_walls(g);
  for (auto& poly : s)
    for (auto& p : poly) p = turned_point(g, p);
  return s;
}
inline std::array<std::array<double, 3>, 2> turned_grid_box(const RoomGrid& g) {
  const double a = g.nx * g.w, b = g.ny * g.d;
  return {std::array<double, 3>{0, 0, 0}, std::array<double, 3>{(4 * a + 3 * b) / 8, (3 * a + 4 * b) / 8, g.h}};
}

// The six faces of the box centre ± half (a detail object: a crate or a pillar), each a
// quadrilateral.
inline ScenePoints box_faces(const std::array<double, 3>& centre, const std::array<double, 3>& half) {
  auto corner = [&](int i) {
    return std::array<double, 3>{centre[0] + (i & 1 ? half[0] : -half[0]), centre[1] + (i & 2 ? half[1] : -half[1]), centre[2] + (i & 4 ? half[2] : -half[2])};
  };
  const int faces[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
  ScenePoints out;
  for (const auto& f : faces) out.push_back({corner(f[0]), corner(f[1]), corner(f[2]), corner(f[3])});
  return out;
}

// The sectors of a grid's walls in its box [0, nx w] × [0, ny d] × [0, h], under kernel k.
template <class K>
Sectors<K> room_grid_sectors(const K& k, const RoomGrid& g) {
  using FT = typename K::FT;
  const Box3<FT> box{{k.number(0.0), k.number(0.0), k.number(0.0)}, {k.number(g.nx * g.w), k.number(g.ny * g.d), k.number(g.h)}};
  return Sectors<K>(k, to_scene(k, room_grid_walls(g)), box);
}

}  // namespace sightline::gen
