// Sectors and portals: the cells tile the box exactly (their volumes, computed here from
// the faces independently of the construction, sum to the box's), each room of a grid is
// one sector, each opening one portal of exactly its area between the two rooms it joins,
// and bad input is a typed error.
#include <sightline/geom/portal/sectors.hpp>

#include <gtest/gtest.h>

#include <cstdio>
#include <set>

#include <sightline/fuzz/bsp_scenes.hpp>
#include <sightline/fuzz/indoor_scenes.hpp>
#include <sightline/geom/kernel/kernels.hpp>

namespace sightline {
namespace {

using Q = mpq_class;

Box3<Q> box_of(const gen::RoomGrid& g) { return {{0, 0, 0}, {Q(g.nx * g.w), Q(g.ny * g.d), Q(g.h)}}; }

Q det3(const Vector3<Q>& a, const Vector3<Q>& b, const Vector3<Q>& c) { return dot(a, cross(b, c)); }

// The volume of a convex cell from its faces: the fan of tetrahedra from the average of
// its face vertices (inside the cell), each |det| / 6.
Q volume(const Sector<Q>& s) {
  Point3<Q> c{0, 0, 0};
  std::size_t n = 0;
  for (const auto& f : s.faces)
    for (const auto& p : f.polygon) c.x += p.x, c.y += p.y, c.z += p.z, ++n;
  c = {c.x / n, c.y / n, c.z / n};
  Q v = 0;
  for (const auto& f : s.faces)
    for (std::size_t i = 1; i + 1 < f.polygon.size(); ++i) v += abs(det3(f.polygon[0] - c, f.polygon[i] - c, f.polygon[i + 1] - c));
  return v / 6;
}

// Twice the area of a polygon in a plane x = c or y = c (its projection along that axis).
Q vertical_area(const Polygon3<Q>& poly) {
  Q sx = 0, sy = 0;  // twice the areas projected along x (y, z) and along y (z, x)
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const auto& a = poly[i];
    const auto& b = poly[(i + 1) % poly.size()];
    sx += a.y * b.z - b.y * a.z;
    sy += a.z * b.x - b.z * a.x;
  }
  return abs(sx) + abs(sy);
}

std::size_t sector_at(const Sectors<ExactKernel>& s, const Point3<Q>& p) {
  const auto in = s.sectors_containing(p);
  EXPECT_EQ(in.size(), 1u);
  return in.empty() ? std::size_t(-1) : in[0];
}

Point3<Q> room_centre(const gen::RoomGrid& g, int room) {
  const int i = room % g.nx, j = room / g.nx;
  return {(Q(i) + Q(1, 2)) * Q(g.w), (Q(j) + Q(1, 2)) * Q(g.d), Q(g.h) / 2};
}

TEST(Sectors, NoWallsIsTheBox) {
  const ExactKernel k;
  const Sectors<ExactKernel> s(k, Scene<Q>{}, {{0, 0, 0}, {2, 3, 5}});
  ASSERT_EQ(s.sectors().size(), 1u);
  EXPECT_EQ(s.sectors()[0].faces.size(), 6u);
  EXPECT_EQ(volume(s.sectors()[0]), 30);
  EXPECT_TRUE(s.portals().empty());
}

// The chapter's grid: 3 × 3 rooms, one window in the middle of each wall.
gen::RoomGrid windows_everywhere(int nx, int ny) {
  gen::RoomGrid g;
  g.nx = nx, g.ny = ny, g.w = 4, g.d = 4, g.h = 3;
  for (std::size_t i = 0; i < gen::inner_walls(g).size(); ++i) g.openings.push_back({1.5, 2.5, 1, 2});
  return g;
}

TEST(Sectors, EachRoomIsASectorAndEachWindowAPortal) {
  const ExactKernel k;
  const gen::RoomGrid g = windows_everywhere(3, 3);
  const Sectors<ExactKernel> s(k, gen::to_scene(k, gen::room_grid_walls(g)), box_of(g));
  ASSERT_EQ(s.sectors().size(), 9u);
  ASSERT_EQ(s.portals().size(), 12u);
  std::set<std::pair<std::size_t, std::size_t>> expected, got;
  for (const auto& w : gen::inner_walls(g)) {
    const std::size_t a = sector_at(s, room_centre(g, w.a)), b = sector_at(s, room_centre(g, w.b));
    expected.insert({std::min(a, b), std::max(a, b)});
  }
  for (const auto& p : s.portals()) {
    got.insert({std::min(p.back, p.front), std::max(p.back, p.front)});
    EXPECT_EQ(vertical_area(p.polygon), 2 * Q(1)) << "a window is 1 × 1";
  }
  EXPECT_EQ(got, expected);
  for (const auto& sec : s.sectors()) EXPECT_EQ(volume(sec), 48);
}

// A wall with its window at the wall's end and one touching the floor (a door), a solid
// wall, and a wall that is all opening (no wall: the two rooms are one sector).
TEST(Sectors, OpeningsAtTheEdgesOfWalls) {
  const ExactKernel k;
  gen::RoomGrid g;
  g.nx = 4, g.ny = 1, g.w = 4, g.d = 4, g.h = 3;
  g.openings = {{0, 1, 0, 2}, {2, 4, 1, 3}, {}};
  const Sectors<ExactKernel> s(k, gen::to_scene(k, gen::room_grid_walls(g)), box_of(g));
  ASSERT_EQ(s.sectors().size(), 4u);
  ASSERT_EQ(s.portals().size(), 2u);
  EXPECT_EQ(vertical_area(s.portals()[0].polygon) + vertical_area(s.portals()[1].polygon), 2 * Q(2 + 4));
  g.openings = {{0, 4, 0, 3}, {1, 2, 1, 2}, {1, 2, 1, 2}};
  const Sectors<ExactKernel> merged(k, gen::to_scene(k, gen::room_grid_walls(g)), box_of(g));
  EXPECT_EQ(merged.sectors().size(), 3u);
  EXPECT_EQ(merged.portals().size(), 2u);
}

// Random walls in general position (triangles through the box): the cells still tile the
// box exactly, and every random point lies in exactly one cell's interior.
TEST(Sectors, CellsTileTheBoxExactly) {
  const ExactKernel k;
  for (std::uint64_t seed = 0; seed < 8; ++seed) {
    Rng rng(seed);
    const auto scene = gen::to_scene(k, gen::random_triangles(rng, 5));
    const Box3<Q> box{{-1, -1, -1}, {1, 1, 1}};
    const Sectors<ExactKernel> s(k, scene, box);
    Q total = 0;
    for (const auto& sec : s.sectors()) total += volume(sec);
    EXPECT_EQ(total, 8) << "seed " << seed;
    EXPECT_GE(s.sectors().size(), 2u);
    for (int i = 0; i < 20; ++i) {
      const Point3<Q> p{Q(rng.uniform(-1, 1)), Q(rng.uniform(-1, 1)), Q(rng.uniform(-1, 1))};
      EXPECT_EQ(s.sectors_containing(p).size(), 1u);
    }
    // Every portal lies in a face of both its sectors' cells: its vertices are in both.
    for (const auto& p : s.portals())
      for (const auto& v : p.polygon) {
        const auto in = s.sectors_containing(v);
        EXPECT_TRUE(std::find(in.begin(), in.end(), p.back) != in.end());
        EXPECT_TRUE(std::find(in.begin(), in.end(), p.front) != in.end());
      }
  }
}

// Under the filtered kernel the float room grids give the exact sectors and portals.
TEST(Sectors, InexactKernelsOnRoomGrids) {
  std::size_t extra = 0, portals = 0;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    Rng rng(seed);
    const gen::RoomGrid g = gen::random_room_grid(rng, int(seed % 3), 24);
    const ExactKernel ek;
    const Sectors<ExactKernel> exact(ek, gen::to_scene(ek, gen::room_grid_walls(g)), box_of(g));
    const FilteredKernel fk;
    const Box3<double> box{{0, 0, 0}, {g.nx * g.w, g.ny * g.d, g.h}};
    const Sectors<FilteredKernel> filtered(fk, gen::to_scene(fk, gen::room_grid_walls(g)), box);
    EXPECT_EQ(filtered.sectors().size(), exact.sectors().size());
    extra += filtered.portals().size() - std::min(filtered.portals().size(), exact.portals().size());
    portals += exact.portals().size();
  }
  // Axis-aligned cuts are snapped to their plane (keep_side): without that, rounded cuts of
  // the shared faces leave slivers beside the walls (11 extra portals of 58 here).
  std::printf("filtered kernel: %zu portals more than the exact %zu\n", extra, portals);
  EXPECT_EQ(extra, 0u);
}

TEST(Sectors, BadInputIsATypedError) {
  const ExactKernel k;
  const Scene<Q> wall{{{{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1}}}};
  auto code = [&](const Scene<Q>& s, const Box3<Q>& b) {
    try {
      Sectors<ExactKernel>(k, s, b);
    } catch (const Error& e) {
      return e.code();
    }
    return ErrorCode::internal;  // no error
  };
  EXPECT_EQ(code(wall, {{0, 0, 0}, {1, 0, 1}}), ErrorCode::degenerate);        // a flat box
  EXPECT_EQ(code(wall, {{0, 0, 0}, {Q(1, 2), 1, 1}}), ErrorCode::bad_argument);  // the wall leaves it
  const Scene<Q> bent{{{{0, 0, 0}, {1, 0, 0}, {1, 1, 1}, {0, 0, 1}}}};
  EXPECT_EQ(code(bent, {{-1, -1, -1}, {2, 2, 2}}), ErrorCode::bad_argument);  // not planar
  const Scene<Q> line{{{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}}};
  EXPECT_EQ(code(line, {{-1, -1, -1}, {2, 2, 2}}), ErrorCode::degenerate);
}

}  // namespace
}  // namespace sightline
