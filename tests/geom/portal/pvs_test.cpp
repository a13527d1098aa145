// Potentially visible sets: conservative against an independent brute-force sampling of
// exact segments (fuzz/portal_oracle.hpp), tight where separating planes prove a room
// invisible, the chapter's check (north, then east, but not south out of that room), and
// typed errors.
#include <sightline/geom/portal/pvs.hpp>

#include <gtest/gtest.h>

#include <cstdio>
#include <set>

#include <sightline/fuzz/indoor_scenes.hpp>
#include <sightline/fuzz/portal_oracle.hpp>
#include <sightline/geom/kernel/kernels.hpp>

namespace sightline {
namespace {

using Q = mpq_class;

Point3<Q> room_centre(const gen::RoomGrid& g, int room) {
  const int i = room % g.nx, j = room / g.nx;
  return {(Q(i) + Q(1, 2)) * Q(g.w), (Q(j) + Q(1, 2)) * Q(g.d), Q(g.h) / 2};
}

// The sector of each room (its centre lies in exactly one).
std::vector<std::size_t> room_sectors(const Sectors<ExactKernel>& s, const gen::RoomGrid& g) {
  std::vector<std::size_t> out;
  for (int r = 0; r < g.nx * g.ny; ++r) {
    const auto in = s.sectors_containing(room_centre(g, r));
    EXPECT_EQ(in.size(), 1u);
    out.push_back(in.empty() ? 0 : in[0]);
  }
  return out;
}

gen::RoomGrid windows_everywhere(int nx, int ny) {
  gen::RoomGrid g;
  g.nx = nx, g.ny = ny, g.w = 4, g.d = 4, g.h = 3;
  for (std::size_t i = 0; i < gen::inner_walls(g).size(); ++i) g.openings.push_back({1.5, 2.5, 1, 2});
  return g;
}

// The portal between two sectors (the grid has one per wall).
std::size_t portal_between(const Sectors<ExactKernel>& s, std::size_t a, std::size_t b) {
  for (std::size_t i = 0; i < s.portals().size(); ++i)
    if ((s.portals()[i].back == a && s.portals()[i].front == b) || (s.portals()[i].back == b && s.portals()[i].front == a)) return i;
  ADD_FAILURE() << "no portal between sectors " << a << " and " << b;
  return 0;
}

// The chapter's check: from room A (0, 0) a viewer sees north into B (0, 1) and then east
// into C (1, 1), but not south out of C into D (1, 0) (a ray would have to bend): the
// sequence A→B→C passes the portal test and A→B→C→D does not, an exact segment from A
// through both windows reaches C, and no exact sample segment goes A, B, C, then D.
TEST(Pvs, ChapterNorthThenEastButNotSouth) {
  const ExactKernel k;
  const gen::RoomGrid g = windows_everywhere(3, 3);
  const auto s = gen::room_grid_sectors(k, g);
  const auto sec = room_sectors(s, g);
  const int A = 0, B = 3, C = 4, D = 1;
  const std::size_t ab = portal_between(s, sec[A], sec[B]), bc = portal_between(s, sec[B], sec[C]), cd = portal_between(s, sec[C], sec[D]);
  EXPECT_TRUE(portal_sequence_passes(k, s, sec[A], {ab, bc}));
  EXPECT_FALSE(portal_sequence_passes(k, s, sec[A], {ab, bc, cd}));
  const PvsResult pvs = potentially_visible_sectors(k, s, sec[A]);
  EXPECT_TRUE(pvs.visible[sec[B]]);
  EXPECT_TRUE(pvs.visible[sec[C]]);
  // A witness: through the window A|B (y = 4, x in [1.5, 2.5], z in [1, 2]) at (2.4, 4, 1.5)
  // and the window B|C (x = 4, y in [5.5, 6.5]) at (4, 5.6, 1.5), extended both ways.
  const RayScene<ExactKernel> rays(k, gen::to_scene(k, gen::room_grid_walls(g)), {RayMethod::exact});
  const Point3<Q> a{Q(12, 5), 4, Q(3, 2)}, b{4, Q(28, 5), Q(3, 2)};
  const Vector3<Q> v = b - a;
  const Point3<Q> p = a + Q(-1, 2) * v, q = a + Q(3, 2) * v;
  EXPECT_EQ(oracle::room_of(g, p), A);
  EXPECT_EQ(oracle::room_of(g, q), C);
  EXPECT_TRUE(rays.visible(p, q, BumpPolicy::none, Q(0)));
  const auto seen = oracle::sampled_room_visibility(g, 40, 7, true);
  std::size_t via_b_c = 0;
  for (const auto& path : seen.paths)
    for (std::size_t i = 0; i + 2 < path.size(); ++i)
      if (path[i] == A && path[i + 1] == B && path[i + 2] == C) {
        ++via_b_c;
        EXPECT_TRUE(i + 3 == path.size() || path[i + 3] != D) << "an exact segment went A, B, C, D";
      }
  EXPECT_GT(via_b_c, 0u) << "the sampling found no segment A, B, C";
}

// Whether p lies in the closed convex polygon `poly` on the plane x = const (orient2d on y, z).
bool in_polygon_yz_or_xz(const ExactKernel& k, const Polygon3<Q>& poly, const Point3<Q>& p, bool drop_x) {
  auto flat = [&](const Point3<Q>& a) { return drop_x ? Point2<Q>{a.y, a.z} : Point2<Q>{a.x, a.z}; };
  bool pos = false, neg = false;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Sign s = k.orient2d(flat(poly[i]), flat(poly[(i + 1) % poly.size()]), flat(p));
    pos = pos || s == Sign::positive, neg = neg || s == Sign::negative;
  }
  return !(pos && neg);
}

// Twice the area of a polygon on a plane x = const or y = const (projected along its normal).
Q area2(const Polygon3<Q>& poly) {
  Q ax = 0, ay = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const auto &u = poly[i], &v = poly[(i + 1) % poly.size()];
    ax += u.y * v.z - u.z * v.y, ay += u.x * v.z - u.z * v.x;
  }
  return Q(abs(ax) + abs(ay));
}

// The sequences the visitor sees from `source`, checked: their last sectors (and the
// source) are the PVS, each passes portal_sequence_passes on its own, its prefix was kept
// before it, and its target lies on its last portal's plane. `shrinks`: some target is
// smaller than its portal.
std::vector<KeptSequence<Q>> checked_sequences(const ExactKernel& k, const Sectors<ExactKernel>& s, std::size_t source, bool& shrinks) {
  std::vector<KeptSequence<Q>> kept;
  const PvsResult pvs = potentially_visible_sectors(k, s, source, {}, [&](const KeptSequence<Q>& q) { kept.push_back(q); });
  EXPECT_EQ(pvs.visible, potentially_visible_sectors(k, s, source).visible);
  std::vector<bool> reached(s.sectors().size(), false);
  reached[source] = true;
  std::set<std::vector<std::size_t>> seen;
  for (const auto& q : kept) {
    EXPECT_EQ(q.portals.size(), q.sectors.size());
    reached[q.sectors.back()] = true;
    EXPECT_TRUE(portal_sequence_passes(k, s, source, q.portals));
    const std::vector<std::size_t> prefix(q.portals.begin(), q.portals.end() - 1);
    EXPECT_TRUE(prefix.empty() || seen.count(prefix)) << "a sequence kept before its prefix";
    seen.insert(q.portals);
    const Portal<Q>& portal = s.portals()[q.portals.back()];
    for (const auto& v : q.target) EXPECT_EQ(k.side_of_plane(s.planes()[portal.plane].through, v), Sign::zero);
    shrinks = shrinks || area2(q.target) < area2(portal.polygon);
  }
  EXPECT_EQ(reached, pvs.visible);
  return kept;
}

// The visitor sees every kept sequence (checked_sequences). On the chapter's grid, A → B →
// C → D is not kept, and the targets of A → B → C and A → B → C → F hold the points where
// the chapter's exact witness segment crosses them; on random grids some target is
// smaller than its portal (the frustum shrinks).
TEST(Pvs, VisitorSeesEveryKeptSequence) {
  const ExactKernel k;
  const gen::RoomGrid g = windows_everywhere(3, 3);
  const auto s = gen::room_grid_sectors(k, g);
  const auto sec = room_sectors(s, g);
  const int A = 0, B = 3, C = 4, D = 1, F = 7;
  bool shrinks = false;
  const auto kept = checked_sequences(k, s, sec[A], shrinks);
  const std::size_t ab = portal_between(s, sec[A], sec[B]), bc = portal_between(s, sec[B], sec[C]), cd = portal_between(s, sec[C], sec[D]),
                    cf = portal_between(s, sec[C], sec[F]);
  // The witness from A through (2.4, 4, 1.5) and (4, 5.6, 1.5) has slope 1 in x, y: it
  // crosses the window C|F (y = 8) at (6.4, 8, 1.5).
  bool abc = false, abcf = false;
  for (const auto& q : kept) {
    EXPECT_NE(q.portals, (std::vector<std::size_t>{ab, bc, cd}));
    if (q.portals == std::vector<std::size_t>{ab, bc}) abc = in_polygon_yz_or_xz(k, q.target, {4, Q(28, 5), Q(3, 2)}, true);
    if (q.portals == std::vector<std::size_t>{ab, bc, cf}) abcf = in_polygon_yz_or_xz(k, q.target, {Q(32, 5), 8, Q(3, 2)}, false);
  }
  EXPECT_TRUE(abc) << "A, B, C not kept, or its target misses the witness";
  EXPECT_TRUE(abcf) << "A, B, C, F not kept, or its target misses the witness";
  shrinks = false;  // the chapter's windows are all alike: every kept target is its whole window
  for (std::uint64_t seed = 0; seed < 6; ++seed) {
    Rng rng(seed);
    const gen::RoomGrid r = gen::random_room_grid(rng, 0, 24);
    const auto rs = gen::room_grid_sectors(k, r);
    for (std::size_t src = 0; src < rs.sectors().size(); ++src) checked_sequences(k, rs, src, shrinks);
  }
  EXPECT_TRUE(shrinks) << "no target was clipped smaller than its portal";
}

// Conservative: every room that a sampled exact segment from the source room reaches is in
// the source sector's PVS, on random grids, corridors and grids with solid walls. The
// over-inclusion (PVS rooms that no sample reached) is printed: an upper bound. With
// Teller's stabbing-line LP on top of the clips the set is still conservative, a subset of
// the clips' set, and tighter on some grids (printed: how much tighter it is).
TEST(Pvs, ConservativeAgainstSampledSegments) {
  const ExactKernel k;
  std::size_t pairs = 0, in_pvs = 0, in_lp = 0, sampled = 0, missed = 0, refuted = 0;
  PvsOptions with_lp;
  with_lp.stabbing_lines = true;
  for (std::uint64_t seed = 0; seed < 24; ++seed) {
    Rng rng(seed);
    const gen::RoomGrid g = gen::random_room_grid(rng, int(seed % 3), 24);
    const auto s = gen::room_grid_sectors(k, g);
    const auto sec = room_sectors(s, g);
    const auto seen = oracle::sampled_room_visibility(g, 6, seed);
    for (int r = 0; r < g.nx * g.ny; ++r) {
      const PvsResult pvs = potentially_visible_sectors(k, s, sec[r]);
      const PvsResult lp = potentially_visible_sectors(k, s, sec[r], with_lp);
      refuted += lp.stabbing_rejected;
      for (int t = 0; t < g.nx * g.ny; ++t) {
        ++pairs;
        in_pvs += pvs.visible[sec[t]];
        in_lp += lp.visible[sec[t]];
        sampled += seen.seen[r][t];
        if (seen.seen[r][t] && !pvs.visible[sec[t]]) {
          ++missed;
          ADD_FAILURE() << "seed " << seed << ": room " << t << " is seen from room " << r << " but not in its PVS";
        }
        EXPECT_TRUE(!lp.visible[sec[t]] || pvs.visible[sec[t]]) << "the LP added a sector";
        EXPECT_TRUE(!seen.seen[r][t] || lp.visible[sec[t]]) << "seed " << seed << ": room " << t << " is seen from room " << r
                                                            << " but not in its stabbing-line PVS";
      }
    }
  }
  std::printf("room pairs %zu: in the PVS %zu, seen by samples %zu, missed %zu; over-inclusion <= %.3f\n", pairs, in_pvs, sampled,
              missed, in_pvs ? double(in_pvs - sampled) / double(in_pvs) : 0.0);
  std::printf("with stabbing lines: in the PVS %zu; sequences the LP refuted %zu\n", in_lp, refuted);
  EXPECT_GT(sampled, pairs / 4);  // the sampling does see through the openings
  EXPECT_GT(refuted, 0u) << "the LP refutes some sequence that the clips keep";
}

// Tight where it must be: a corridor of four rooms whose windows zigzag (low end, high end,
// low end of each wall) admits no line from room 0 into room 3, and the separating planes
// prove it; rooms 1 and 2 are visible.
TEST(Pvs, SeparatingPlanesExcludeAZigzag) {
  const ExactKernel k;
  gen::RoomGrid g;
  g.nx = 4, g.ny = 1, g.w = 4, g.d = 4, g.h = 3;
  g.openings = {{0, 0.5, 1, 2}, {3.5, 4, 1, 2}, {0, 0.5, 1, 2}};
  const auto s = gen::room_grid_sectors(k, g);
  const auto sec = room_sectors(s, g);
  const PvsResult pvs = potentially_visible_sectors(k, s, sec[0]);
  EXPECT_TRUE(pvs.visible[sec[1]]);
  EXPECT_TRUE(pvs.visible[sec[2]]);
  EXPECT_FALSE(pvs.visible[sec[3]]);
  const auto seen = oracle::sampled_room_visibility(g, 200, 3);
  EXPECT_TRUE(seen.seen[0][2]);
  EXPECT_FALSE(seen.seen[0][3]);
  // Aligned windows: the far room is visible, by the PVS and by a sample.
  g.openings = {{1, 3, 1, 2}, {1, 3, 1, 2}, {1, 3, 1, 2}};
  const auto straight = gen::room_grid_sectors(k, g);
  const auto sec2 = room_sectors(straight, g);
  EXPECT_TRUE(potentially_visible_sectors(k, straight, sec2[0]).visible[sec2[3]]);
  EXPECT_TRUE(oracle::sampled_room_visibility(g, 40, 3).seen[0][3]);
}

// A degenerate line of sight: four windows that meet at the grid's centre line let the
// segment from room 0 to room 3 pass exactly through the corner where the four walls meet
// (on no closed wall piece, so the exact ray oracle says visible); the closed half-spaces
// keep it, so room 3 is in room 0's PVS.
TEST(Pvs, ASightLineThroughTheCornerOfFourRooms) {
  const ExactKernel k;
  gen::RoomGrid g;
  g.nx = 2, g.ny = 2, g.w = 4, g.d = 4, g.h = 3;
  // Walls: x = 4 for row 0 (u = y in [0, 4]) and row 1 (u = y - 4), then y = 4 for column 0
  // (u = x) and column 1 (u = x - 4): each window touches the centre (4, 4).
  g.openings = {{3, 4, 1, 2}, {0, 1, 1, 2}, {3, 4, 1, 2}, {0, 1, 1, 2}};
  const auto s = gen::room_grid_sectors(k, g);
  const auto sec = room_sectors(s, g);
  const RayScene<ExactKernel> rays(k, gen::to_scene(k, gen::room_grid_walls(g)), {RayMethod::exact});
  ASSERT_TRUE(rays.visible({2, 2, Q(3, 2)}, {6, 6, Q(3, 2)}, BumpPolicy::none, Q(0)));
  EXPECT_TRUE(potentially_visible_sectors(k, s, sec[0]).visible[sec[3]]);
}

// The filtered kernel's PVS equals the exact one on the float room grids (axis-aligned
// cuts are snapped; every decision is an exact predicate on the stored points).
TEST(Pvs, FilteredMatchesExactOnRoomGrids) {
  const ExactKernel ek;
  const FilteredKernel fk;
  for (std::uint64_t seed = 0; seed < 18; ++seed) {
    Rng rng(seed + 100);
    const gen::RoomGrid g = gen::random_room_grid(rng, int(seed % 3), 24);
    const auto e = gen::room_grid_sectors(ek, g);
    const auto f = gen::room_grid_sectors(fk, g);
    ASSERT_EQ(e.sectors().size(), f.sectors().size());
    for (std::size_t src = 0; src < e.sectors().size(); ++src)
      EXPECT_EQ(potentially_visible_sectors(ek, e, src).visible, potentially_visible_sectors(fk, f, src).visible) << "seed " << seed;
  }
}

TEST(Pvs, BadInputIsATypedError) {
  const ExactKernel k;
  const gen::RoomGrid g = windows_everywhere(3, 3);
  const auto s = gen::room_grid_sectors(k, g);
  auto code = [](auto&& f) {
    try {
      f();
    } catch (const Error& e) {
      return e.code();
    }
    return ErrorCode::internal;  // no error
  };
  EXPECT_EQ(code([&] { potentially_visible_sectors(k, s, 9); }), ErrorCode::bad_argument);
  PvsOptions tiny;
  tiny.max_sequences = 3;
  EXPECT_EQ(code([&] { potentially_visible_sectors(k, s, 0, tiny); }), ErrorCode::limit_exceeded);
  EXPECT_EQ(code([&] { portal_sequence_passes(k, s, 0, {99}); }), ErrorCode::bad_argument);
}

}  // namespace
}  // namespace sightline
