// The brute-force reference for potentially visible sets of room grids
// (fuzz/indoor_scenes.hpp): exact sample segments through the openings, each tested by the
// exact ray oracle (RayScene with the exact method: the open segment meets no closed
// wall), marking which rooms see each other. It knows the rooms from the grid's own
// numbers, never from the sectors under test, so a PVS that leaves out a room this finds
// visible is wrong. Sampling finds a subset of the truly visible pairs: over-inclusion
// measured against it is an upper bound.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include <sightline/fuzz/indoor_scenes.hpp>
#include <sightline/fuzz/rng.hpp>
#include <sightline/geom/kernel/kernels.hpp>
#include <sightline/geom/ray/scene_queries.hpp>

namespace sightline::oracle {

// The room whose open interior holds p, or nothing (on a wall plane, outside the grid).
inline std::optional<int> room_of(const gen::RoomGrid& g, const Point3<mpq_class>& p) {
  if (p.z <= 0 || p.z >= g.h) return std::nullopt;
  const mpq_class fx = p.x / g.w, fy = p.y / g.d;
  if (fx <= 0 || fy <= 0 || fx >= g.nx || fy >= g.ny) return std::nullopt;
  const mpz_class ix = fx.get_num() / fx.get_den(), iy = fy.get_num() / fy.get_den();  // floor: positive
  if (mpq_class(ix) == fx || mpq_class(iy) == fy) return std::nullopt;
  return int(ix.get_si()) + g.nx * int(iy.get_si());
}

// seen[a][b]: some sampled exact segment from room a's interior reaches room b's.
struct RoomVisibility {
  std::vector<std::vector<bool>> seen;
  std::size_t segments = 0, visible_segments = 0;
  std::vector<std::vector<int>> paths;  // with keep_paths: the rooms along each visible segment, in order
};

// For every ordered pair of openings (and each opening with itself), `samples` lines
// through a random interior point of each (a random direction for a single opening),
// extended inside the box to random lengths past both; rooms along each visible segment
// (at 17 points) all see each other. Rooms also see themselves.
inline RoomVisibility sampled_room_visibility(const gen::RoomGrid& g, std::size_t samples, std::uint64_t seed, bool keep_paths = false) {
  const ExactKernel k;
  const Scene<mpq_class> scene = gen::to_scene(k, gen::room_grid_walls(g));
  const RayScene<ExactKernel> rays(k, scene, {RayMethod::exact});
  const int rooms = g.nx * g.ny;
  RoomVisibility out;
  out.seen.assign(rooms, std::vector<bool>(rooms, false));
  for (int r = 0; r < rooms; ++r) out.seen[r][r] = true;
  const auto walls = gen::inner_walls(g);
  std::vector<std::size_t> open;
  for (std::size_t i = 0; i < walls.size() && i < g.openings.size(); ++i)
    if (g.openings[i].present()) open.push_back(i);
  Rng rng(seed);
  auto point_in = [&](std::size_t w) {
    const gen::Opening& o = g.openings[w];
    const auto p = gen::wall_point(walls[w], rng.uniform(o.u0, o.u1), rng.uniform(o.z0, o.z1));
    return Point3<mpq_class>{p[0], p[1], p[2]};
  };
  const mpq_class hi[3] = {mpq_class(g.nx * g.w), mpq_class(g.ny * g.d), mpq_class(g.h)};
  auto try_line = [&](const Point3<mpq_class>& a, const Vector3<mpq_class>& v) {
    // The parameters where the line a + λ v is inside the box: [lo, up].
    mpq_class lo = -1e30, up = 1e30;
    const mpq_class av[3] = {a.x, a.y, a.z}, vv[3] = {v.x, v.y, v.z};
    for (int i = 0; i < 3; ++i) {
      if (vv[i] == 0) continue;
      mpq_class t0 = (0 - av[i]) / vv[i], t1 = (hi[i] - av[i]) / vv[i];
      if (t0 > t1) std::swap(t0, t1);
      lo = std::max(lo, t0), up = std::min(up, t1);
    }
    if (!(lo < 0 && up > 1)) return;
    const mpq_class l0 = lo * mpq_class(rng.uniform(0.02, 1)), l1 = 1 + (up - 1) * mpq_class(rng.uniform(0.02, 1));
    const Point3<mpq_class> p = a + l0 * v, q = a + l1 * v;
    ++out.segments;
    if (!rays.visible(p, q, BumpPolicy::none, mpq_class(0))) return;
    ++out.visible_segments;
    std::vector<int> along;
    for (int s = 0; s <= 16; ++s) {
      const mpq_class t = l0 + (l1 - l0) * mpq_class(s, 16);
      if (const auto r = room_of(g, a + t * v); r && (along.empty() || along.back() != *r)) along.push_back(*r);
    }
    if (keep_paths) out.paths.push_back(along);
    for (int x : along)
      for (int y : along) out.seen[x][y] = true;
  };
  for (std::size_t i : open)
    for (std::size_t j : open)
      for (std::size_t s = 0; s < samples; ++s) {
        const Point3<mpq_class> a = point_in(i);
        Vector3<mpq_class> v;
        if (i == j) v = {mpq_class(rng.uniform(-1, 1)), mpq_class(rng.uniform(-1, 1)), mpq_class(rng.uniform(-1, 1))};
        else v = point_in(j) - a;
        if (v.x == 0 && v.y == 0 && v.z == 0) continue;
        try_line(a, v);
      }
  return out;
}

}  // namespace sightline::oracle
