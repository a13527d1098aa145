// Portal rendering, judged by the exact ray oracle at pixel centres (fuzz/portal_oracle.hpp,
// which shares no code with geom/portal): the chapter's check (north, then east, but not
// south out of that room), exact visibility on random room grids under the exact kernel
// (every pixel shows a drawn wall; every wall drawn with area under the polygon region is
// met first by the ray through its drawn part), the rectangle region drawing a superset of
// the polygon region, an eye on a window's plane, and typed errors.
#include <sightline/geom/portal/portal_render.hpp>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <set>
#include <type_traits>

#include <sightline/fuzz/indoor_scenes.hpp>
#include <sightline/fuzz/portal_oracle.hpp>
#include <sightline/fuzz/rng.hpp>
#include <sightline/geom/kernel/kernels.hpp>

namespace sightline {
namespace {

using Q = mpq_class;

// A camera frame in doubles: every kernel and the oracle receive the same numbers.
struct Frame {
  std::array<double, 3> eye, right, up, forward;
  double tan_x, tan_y, near_;
};

// forward = unit(target − eye), right = unit(forward × up), up = right × forward (as
// `sightline render` builds it), fov the full vertical angle.
Frame look(std::array<double, 3> eye, std::array<double, 3> target, double fov_degrees, int w, int h, double near_ = 0.01) {
  auto unit = [](std::array<double, 3> a) {
    const double l = std::hypot(a[0], a[1], a[2]);
    return std::array<double, 3>{a[0] / l, a[1] / l, a[2] / l};
  };
  auto crs = [](auto a, auto b) { return std::array<double, 3>{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; };
  Frame f;
  f.eye = eye;
  f.forward = unit({target[0] - eye[0], target[1] - eye[1], target[2] - eye[2]});
  f.right = unit(crs(f.forward, std::array<double, 3>{0, 0, 1}));
  f.up = crs(f.right, f.forward);
  f.tan_y = std::tan(fov_degrees * 3.14159265358979323846 / 360);
  f.tan_x = f.tan_y * w / h;
  f.near_ = near_;
  return f;
}

template <class K>
PortalCamera<typename K::FT> camera(const K& k, const Frame& f) {
  auto p = [&](const std::array<double, 3>& a) { return Point3<typename K::FT>{k.number(a[0]), k.number(a[1]), k.number(a[2])}; };
  auto v = [&](const std::array<double, 3>& a) { return Vector3<typename K::FT>{k.number(a[0]), k.number(a[1]), k.number(a[2])}; };
  return {p(f.eye), v(f.right), v(f.up), v(f.forward), k.number(f.tan_x), k.number(f.tan_y), k.number(f.near_)};
}

oracle::ExactCamera exact_camera(const Frame& f) {
  auto p = [](const std::array<double, 3>& a) { return Point3<Q>{a[0], a[1], a[2]}; };
  auto v = [](const std::array<double, 3>& a) { return Vector3<Q>{a[0], a[1], a[2]}; };
  return {p(f.eye), v(f.right), v(f.up), v(f.forward), f.tan_x, f.tan_y, f.near_};
}

std::vector<Polygon3<Q>> exact_walls(const gen::RoomGrid& g) { return gen::to_scene(ExactKernel{}, gen::room_grid_walls(g)).polygons; }

gen::RoomGrid windows_everywhere(int nx, int ny) {
  gen::RoomGrid g;
  g.nx = nx, g.ny = ny, g.w = 4, g.d = 4, g.h = 3;
  for (std::size_t i = 0; i < gen::inner_walls(g).size(); ++i) g.openings.push_back({1.5, 2.5, 1, 2});
  return g;
}

std::size_t room_sector(const Sectors<ExactKernel>& s, const gen::RoomGrid& g, int room) {
  const int i = room % g.nx, j = room / g.nx;
  const auto in = s.sectors_containing({(Q(i) + Q(1, 2)) * Q(g.w), (Q(j) + Q(1, 2)) * Q(g.d), Q(g.h) / 2});
  EXPECT_EQ(in.size(), 1u);
  return in.empty() ? 0 : in[0];
}

std::set<std::size_t> drawn_faces(const PortalRenderResult<Q>& r) {
  std::set<std::size_t> out;
  for (const auto& d : r.drawn) out.insert(d.face);
  return out;
}

// The chapter's check. Rooms of 4 × 4 × 3, a 1 × 1 window in the middle of every wall; the
// viewer in A = (0, 0) looks north-east along the line through the window A|B (y = 4) at
// (2.4, 4, 1.5) and the window B|C (x = 4) at (4, 5.6, 1.5). The camera frame is exact
// (forward (1, 1, 0), right (1, −1, 0), up (0, 0, 1): orthogonal, so camera space maps back
// to the world exactly), which lets the oracle name the room each pixel ray is in just
// before its first hit.
TEST(PortalRender, ChapterNorthThenEastButNotSouth) {
  const ExactKernel k;
  const gen::RoomGrid g = windows_everywhere(3, 3);
  const auto s = gen::room_grid_sectors(k, g);
  const int A = 0, B = 3, C = 4, D = 1;
  const std::size_t sa = room_sector(s, g, A), sb = room_sector(s, g, B), sc = room_sector(s, g, C), sd = room_sector(s, g, D);
  const Point3<Q> eye{Q(4, 5), Q(12, 5), Q(3, 2)};
  const Vector3<Q> F{1, 1, 0}, R{1, -1, 0}, U{0, 0, 1};
  const int w = 48, h = 32;
  const PortalCamera<Q> cam{eye, R, U, F, Q(3, 5), Q(2, 5), Q(1, 100)};
  for (const ClipRegion region : {ClipRegion::polygon, ClipRegion::rectangle}) {
    const auto r = portal_render(k, s, cam, {region});
    bool abc = false, into_d = false;
    for (const auto& v : r.visits) {
      into_d = into_d || v.sector == sd;
      if (v.sector == sc && v.parent != PortalVisit::none && r.visits[v.parent].sector == sb && r.visits[v.parent].parent != PortalVisit::none &&
          r.visits[r.visits[v.parent].parent].sector == sa)
        abc = true;
    }
    EXPECT_TRUE(abc) << "north into B, then east into C";
    EXPECT_FALSE(into_d) << "D is not reached: south out of C is back-facing, and A's window into D is outside the picture";
    bool drew_c = false;
    for (const auto& d : r.drawn) drew_c = drew_c || d.sector == sc;
    EXPECT_TRUE(drew_c);
    EXPECT_GE(r.depth, 2u);
  }
  // The oracle: the room just before each pixel ray's first hit (t back off by t/1000; every
  // feature of this scene is far wider). Pixel ray (sx, sy, −1) in camera space is the world
  // direction sx R / |R|² + sy U / |U|² + F / |F|².
  const oracle::ExactCamera ec{eye, R, U, F, Q(3, 5), Q(2, 5), Q(1, 100)};
  const oracle::CameraWalls cw(exact_walls(g), ec);
  std::set<int> seen_rooms;
  const auto walls = exact_walls(g);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const Q sx = Q(2 * i + 1 - w) / w * Q(3, 5), sy = Q(h - 2 * j - 1) / h * Q(2, 5);
      const auto hits = cw.first_hits(sx, sy);
      if (hits.empty()) continue;
      const Vector3<Q> dir = Q(sx / 2) * R + sy * U + Q(1, 2) * F;
      // The hit distance along dir: the first wall's plane (camera depth t is the parameter).
      const auto& wall = walls[hits[0]];
      const Vector3<Q> n = cross(wall[1] - wall[0], wall[2] - wall[0]);
      const Q t = dot(n, wall[0] - eye) / dot(n, dir);
      if (const auto room = oracle::room_of(g, eye + Q(t * Q(999, 1000)) * dir)) seen_rooms.insert(*room);
    }
  EXPECT_TRUE(seen_rooms.count(C)) << "a pixel ray reaches C";
  EXPECT_FALSE(seen_rooms.count(D)) << "no pixel ray reaches D";
}

struct RandomCase {
  gen::RoomGrid grid;
  Frame frame;
};

// A room grid of a family, an eye inside a room at least an eighth of the room from its
// walls (so no wall or portal in view is nearer than the near plane), a random horizontal
// view direction tilted up or down a little, a field of view of 40 to 100 degrees.
RandomCase random_case(std::uint64_t seed, int w, int h) {
  Rng rng(seed);
  RandomCase c;
  c.grid = gen::random_room_grid(rng, int(seed % 3), 24);
  const auto& g = c.grid;
  const int i = int(rng.uniform_int(0, g.nx - 1)), j = int(rng.uniform_int(0, g.ny - 1));
  const double ex = float((i + rng.uniform(0.125, 0.875)) * g.w), ey = float((j + rng.uniform(0.125, 0.875)) * g.d);
  const double ez = float(rng.uniform(0.125, 0.875) * g.h);
  const double a = rng.uniform(0, 6.283185307179586), tilt = rng.uniform(-0.3, 0.3), fov = rng.uniform(40, 100);
  c.frame = look({ex, ey, ez}, {ex + std::cos(a), ey + std::sin(a), ez + tilt}, fov, w, h);
  return c;
}

int area_sign(const ScreenPolygon<Q>& p) {
  Q a = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& u = p[i].point;
    const auto& v = p[(i + 1) % p.size()].point;
    a += u.x * v.y - u.y * v.x;
  }
  return sgn(a);
}

// Exact visibility without a depth buffer, as the chapter says, for convex sectors without
// detail objects, judged at pixel centres by the exact oracle:
//  - every pixel whose ray meets a wall shows a drawn wall: one of the walls it meets first
//    is drawn (several tie on a shared edge), in both regions;
//  - under the polygon region every wall drawn with area is met first by the ray through
//    its drawn part (the vertex average, an interior point): nothing is drawn that no ray
//    through the region sees. A wall that touches the region in a segment or a point only
//    is drawn too (a sight line through a corner of windows is one); those are counted;
//  - the rectangle region draws a superset of the polygon region's pairs.
// The over-inclusion against pixel centres (drawn walls that no pixel ray meets first) is
// printed for both regions.
TEST(PortalRender, ExactVisibilityOnRandomRoomGrids) {
  const ExactKernel k;
  const int w = 24, h = 18;
  std::size_t pixels = 0, shown = 0, witnesses = 0, touches = 0;
  std::size_t drawn[2] = {0, 0}, unseen[2] = {0, 0}, max_depth = 0;
  for (std::uint64_t seed = 0; seed < 36; ++seed) {
    const RandomCase c = random_case(seed, w, h);
    const auto s = gen::room_grid_sectors(k, c.grid);
    const auto cam = camera(k, c.frame);
    const auto first = oracle::pixel_first_hits(exact_walls(c.grid), exact_camera(c.frame), w, h);
    std::set<std::size_t> seen;
    for (const auto& f : first) seen.insert(f.begin(), f.end());
    std::vector<std::pair<std::size_t, std::size_t>> pairs[2];
    for (int m = 0; m < 2; ++m) {
      const auto r = portal_render(k, s, cam, {m == 0 ? ClipRegion::polygon : ClipRegion::rectangle});
      max_depth = std::max(max_depth, r.depth);
      pairs[m] = r.drawn_pairs();
      const auto faces = drawn_faces(r);
      for (std::size_t p = 0; p < first.size(); ++p) {
        if (first[p].empty()) continue;
        bool any = false;
        for (std::size_t x : first[p]) any = any || faces.count(x);
        EXPECT_TRUE(any) << "seed " << seed << " region " << m << " pixel " << p << ": the wall met first is not drawn";
        if (m == 0) ++pixels, shown += any;
      }
      drawn[m] += faces.size();
      for (std::size_t f : faces) unseen[m] += !seen.count(f);
      if (m != 0) continue;
      const oracle::CameraWalls cw(exact_walls(c.grid), exact_camera(c.frame));
      for (const auto& d : r.drawn) {
        if (area_sign(d.polygon) == 0) {
          ++touches;
          continue;
        }
        Q sx = 0, sy = 0;
        for (const auto& v : d.polygon) sx += v.point.x, sy += v.point.y;
        sx /= Q(d.polygon.size()), sy /= Q(d.polygon.size());
        const auto hit = cw.first_hits(sx, sy);
        EXPECT_EQ(hit, std::vector<std::size_t>{d.face}) << "seed " << seed << ": wall " << d.face << " drawn in sector " << d.sector
                                                         << " is not what the ray through its drawn part meets first";
        ++witnesses;
      }
    }
    for (const auto& pr : pairs[0])
      EXPECT_TRUE(std::binary_search(pairs[1].begin(), pairs[1].end(), pr)) << "seed " << seed << ": the rectangle region lost a pair";
  }
  EXPECT_GT(witnesses, 60u);
  // On these generic eyes no front-facing wall meets a region in a segment or a point only;
  // a wall that does not face the eye would (the walls around a window, seen from the room
  // behind it, touch the window's region along its edges).
  EXPECT_EQ(touches, 0u);
  EXPECT_GE(max_depth, 2u);
  std::printf("pixels with a wall %zu, showing a drawn wall %zu; polygon draws with area %zu (each met first by its ray), touches %zu;\n"
              "distinct walls drawn: polygon %zu (not met first by any pixel ray %zu), rectangle %zu (%zu); deepest path %zu portals\n",
              pixels, shown, witnesses, touches, drawn[0], unseen[0], drawn[1], unseen[1], max_depth);
}

// Rounded kernels on the same cases: how many pixels show no drawn wall (printed, not
// asserted: float and double may lose slivers; filtered decides exactly on rounded cuts).
TEST(PortalRender, RoundedKernelsOnRandomRoomGrids) {
  const int w = 24, h = 18;
  auto run = [&](const auto& k, const char* name) {
    std::size_t missed = 0, cases_missed = 0, failed = 0;
    for (std::uint64_t seed = 0; seed < 18; ++seed) {
      const RandomCase c = random_case(seed, w, h);
      const auto first = oracle::pixel_first_hits(exact_walls(c.grid), exact_camera(c.frame), w, h);
      std::set<std::size_t> faces;
      try {
        const auto s = gen::room_grid_sectors(k, c.grid);
        for (const auto& d : portal_render(k, s, camera(k, c.frame)).drawn) faces.insert(d.face);
      } catch (const Error&) {
        ++failed;
        continue;
      }
      std::size_t here = 0;
      for (const auto& f : first) {
        bool any = f.empty();
        for (std::size_t x : f) any = any || faces.count(x);
        here += !any;
      }
      missed += here, cases_missed += here != 0;
    }
    std::printf("%s: %zu pixels without a drawn wall in %zu of 18 cases; %zu cases refused\n", name, missed, cases_missed, failed);
    return missed;
  };
  EXPECT_EQ(run(FilteredKernel{}, "filtered"), 0u);
  run(DoubleKernel{}, "double");
  run(FloatKernel{}, "float");
}

// Two rooms and a window, the eye looking at the window wall: the four wall pieces around
// the window are drawn from the eye's room. The room behind has the same pieces on its face
// x = 4, but they face away from the eye; they touch the window's region along its edges
// and are not drawn.
TEST(PortalRender, WallsFacingAwayAreNotDrawn) {
  const ExactKernel k;
  const gen::RoomGrid g = windows_everywhere(2, 1);
  const auto s = gen::room_grid_sectors(k, g);
  const PortalCamera<Q> cam{{1, 2, Q(3, 2)}, {0, -1, 0}, {0, 0, 1}, {1, 0, 0}, 1, Q(3, 4), Q(1, 100)};
  for (const ClipRegion region : {ClipRegion::polygon, ClipRegion::rectangle}) {
    const auto r = portal_render(k, s, cam, {region});
    const std::size_t here = s.sectors_containing(cam.eye).at(0);
    EXPECT_EQ(r.depth, 1u);
    const auto pairs = r.drawn_pairs();
    ASSERT_EQ(pairs.size(), 4u);
    for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(pairs[i], std::make_pair(here, i));
  }
}

// An eye on the window's plane, inside the window, is in both rooms' closed cells: the
// render starts in both, and the window (edge-on) leads nowhere.
TEST(PortalRender, EyeInAWindowStartsInBothRooms) {
  const ExactKernel k;
  const gen::RoomGrid g = windows_everywhere(2, 1);
  const auto s = gen::room_grid_sectors(k, g);
  const PortalCamera<Q> cam{{4, 2, Q(3, 2)}, {1, 0, 0}, {0, 0, 1}, {0, 1, 0}, 1, 1, Q(1, 100)};
  const auto r = portal_render(k, s, cam);
  std::set<std::size_t> start;
  for (const auto& v : r.visits)
    if (v.parent == PortalVisit::none) start.insert(v.sector);
  EXPECT_EQ(start.size(), 2u);
  EXPECT_EQ(r.visits.size(), 2u);
  EXPECT_EQ(r.depth, 0u);
}

// A room [0, 4] × [0, 4] × [0, 3] of four walls inside bounds one unit wider (walls on the
// bounds would be bounds, and the bounds are never drawn): wall 0 at x = 0, wall 1 at x = 4
// (the mirror), walls 2 and 3 at y = 0 and y = 4.
Scene<Q> mirror_room() {
  Scene<Q> s;
  s.polygons = {{{0, 0, 0}, {0, 4, 0}, {0, 4, 3}, {0, 0, 3}},
                {{4, 0, 0}, {4, 4, 0}, {4, 4, 3}, {4, 0, 3}},
                {{0, 0, 0}, {4, 0, 0}, {4, 0, 3}, {0, 0, 3}},
                {{0, 4, 0}, {4, 4, 0}, {4, 4, 3}, {0, 4, 3}}};
  return s;
}

std::set<std::pair<std::vector<std::size_t>, std::size_t>> drawn_through(const PortalRenderResult<Q>& r) {
  std::set<std::pair<std::vector<std::size_t>, std::size_t>> out;
  for (const auto& d : r.drawn) out.insert({d.mirrors, d.face});
  return out;
}

// The chapter's mirror: a viewer facing a mirror sees its own room reflected, and the wall
// behind the viewer appears through the mirror. The viewer at (1, 2, 3/2) looks at the mirror
// x = 4 with an exact frame. Judged by the reflecting pixel rays of the oracle: the centre
// pixel's ray comes back off the mirror onto wall 0, behind the viewer; the render draws
// wall 0 through mirror 1 and never directly, and the side walls both directly and
// reflected. With the mirror's reflections limited to 0 the mirror is an opaque wall.
TEST(PortalRender, MirrorShowsTheViewersRoomAndTheWallBehind) {
  const ExactKernel k;
  const Sectors<ExactKernel> s(k, mirror_room(), Box3<Q>{{-1, -1, 0}, {5, 5, 3}});
  const PortalCamera<Q> cam{{1, 2, Q(3, 2)}, {0, -1, 0}, {0, 0, 1}, {1, 0, 0}, Q(4, 5), Q(3, 5), Q(1, 100)};
  const oracle::ExactCamera ec{cam.eye, cam.right, cam.up, cam.forward, cam.tan_x, cam.tan_y, cam.near_};
  const oracle::MirrorRays rays(mirror_room().polygons, {false, true, false, false}, ec, 4);
  using Path = std::vector<std::size_t>;
  EXPECT_EQ(rays.outcomes(0, 0), (std::vector<oracle::RayOutcome>{{Path{1}, 0}})) << "the centre ray comes back onto the wall behind the eye";
  const auto pixels = oracle::pixel_outcomes(rays, ec, 32, 24);
  for (const ClipRegion region : {ClipRegion::polygon, ClipRegion::rectangle}) {
    PortalRenderOptions o;
    o.region = region, o.mirrors = {false, true, false, false};
    const auto r = portal_render(k, s, cam, o);
    const auto through = drawn_through(r);
    EXPECT_TRUE(through.count({Path{1}, 0})) << "the wall behind the viewer, through the mirror";
    EXPECT_FALSE(through.count({Path{}, 0})) << "the wall behind the viewer is not in view";
    for (std::size_t side : {2u, 3u}) {
      EXPECT_TRUE(through.count({Path{}, side}));
      EXPECT_TRUE(through.count({Path{1}, side})) << "the room reflected";
    }
    EXPECT_TRUE(through.count({Path{}, 1})) << "the mirror is drawn (the glass)";
    EXPECT_EQ(r.reflections, 1u);
    for (const auto& px : pixels) {
      bool shown = px.empty();
      for (const auto& out : px) shown = shown || through.count({out.mirrors, out.face});
      EXPECT_TRUE(shown);
    }
    o.max_reflections = 0;
    const auto opaque = portal_render(k, s, cam, o);
    EXPECT_EQ(opaque.reflections, 0u);
    EXPECT_FALSE(drawn_through(opaque).count({Path{1}, 0}));
  }
}

// The reflecting pixel-ray oracle without mirrors is the camera-space oracle: two
// independent computations of the first hits (world space with A⁻¹, camera space), the
// same on random room grids.
TEST(PortalRender, MirrorOracleWithoutMirrorsIsTheCameraOracle) {
  for (std::uint64_t seed = 0; seed < 6; ++seed) {
    const RandomCase c = random_case(seed, 12, 9);
    const auto first = oracle::pixel_first_hits(exact_walls(c.grid), exact_camera(c.frame), 12, 9);
    const oracle::MirrorRays rays(exact_walls(c.grid), {}, exact_camera(c.frame), 4);
    const auto out = oracle::pixel_outcomes(rays, exact_camera(c.frame), 12, 9);
    ASSERT_EQ(out.size(), first.size());
    for (std::size_t p = 0; p < out.size(); ++p) {
      std::vector<std::size_t> faces;
      for (const auto& o : out[p]) faces.push_back(o.face);
      EXPECT_EQ(faces, first[p]) << "seed " << seed << " pixel " << p;
    }
  }
}

// Mirrors facing mirrors (gen::random_mirror_grid: two parallel mirrors around a room, a
// corridor with a mirror at its end), exact kernel, both regions, judged by the reflecting
// pixel rays: every pixel ray's outcome (the wall it shows and the mirrors it passed) is
// drawn with that mirror path: zero missed-visible. Under the polygon region every draw with
// area that is not a mirror passed on is what the ray through its drawn part shows, with
// the same path.
TEST(PortalRender, MirrorsFacingMirrorsExactAgainstTheOracle) {
  const ExactKernel k;
  const int w = 20, h = 15;
  std::size_t pixels = 0, reflected = 0, witnesses = 0, missed = 0, deepest = 0, entries[2] = {0, 0}, unseen[2] = {0, 0};
  for (std::uint64_t seed = 0; seed < 24; ++seed) {
    Rng rng(seed + 1000);
    const gen::MirrorGrid m = gen::random_mirror_grid(rng);
    const auto& g = m.grid;
    const std::size_t max_reflections = std::size_t(rng.uniform_int(1, 5));
    const int room = g.nx == 3 ? 1 : int(rng.uniform_int(0, g.nx - 2));
    const double ex = float((room + rng.uniform(0.125, 0.875)) * g.w), ey = float(rng.uniform(0.125, 0.875) * g.d);
    const double ez = float(rng.uniform(0.125, 0.875) * g.h);
    const double a = (rng.coin() ? 0 : 3.141592653589793) + rng.uniform(-0.6, 0.6);
    const Frame f = look({ex, ey, ez}, {ex + std::cos(a), ey + std::sin(a), ez + rng.uniform(-0.3, 0.3)}, rng.uniform(40, 100), w, h);
    const auto marks = gen::room_grid_mirror_marks(g, m.mirror);
    const auto s = gen::room_grid_sectors(k, g);
    const oracle::MirrorRays rays(exact_walls(g), marks, exact_camera(f), max_reflections);
    const auto truth = oracle::pixel_outcomes(rays, exact_camera(f), w, h);
    for (int region = 0; region < 2; ++region) {
      PortalRenderOptions o;
      o.region = region == 0 ? ClipRegion::polygon : ClipRegion::rectangle;
      o.mirrors = marks, o.max_reflections = max_reflections;
      const auto r = portal_render(k, s, camera(k, f), o);
      deepest = std::max(deepest, r.reflections);
      const auto through = drawn_through(r);
      std::set<std::pair<std::vector<std::size_t>, std::size_t>> shown_somewhere;
      for (const auto& px : truth)
        for (const auto& out : px) shown_somewhere.insert({out.mirrors, out.face});
      for (const auto& e : through) {
        if (marks[e.second] && e.first.size() < max_reflections) continue;  // glass passed on: its ray shows the reflection
        ++entries[region], unseen[region] += !shown_somewhere.count(e);
      }
      for (std::size_t p = 0; p < truth.size(); ++p) {
        if (truth[p].empty()) continue;
        bool shown = false;
        for (const auto& out : truth[p]) shown = shown || through.count({out.mirrors, out.face});
        missed += !shown;
        EXPECT_TRUE(shown) << "seed " << seed << " region " << region << " pixel " << p;
        if (region == 0) ++pixels, reflected += !truth[p][0].mirrors.empty();
      }
      if (region != 0) continue;
      for (const auto& d : r.drawn) {
        if (area_sign(d.polygon) == 0 || (marks[d.face] && d.mirrors.size() < max_reflections)) continue;
        Q sx = 0, sy = 0;
        for (const auto& v : d.polygon) sx += v.point.x, sy += v.point.y;
        sx /= Q(d.polygon.size()), sy /= Q(d.polygon.size());
        EXPECT_EQ(rays.outcomes(sx, sy), (std::vector<oracle::RayOutcome>{{d.mirrors, d.face}}))
            << "seed " << seed << ": wall " << d.face << " drawn through " << d.mirrors.size() << " mirrors is not what its ray shows";
        ++witnesses;
      }
    }
  }
  EXPECT_EQ(missed, 0u);
  EXPECT_GT(reflected, pixels / 5) << "the family shows reflections";
  EXPECT_GE(deepest, 3u) << "mirrors facing mirrors";
  std::printf("mirror grids: pixels with an outcome %zu (through a mirror %zu), missed %zu; polygon draws witnessed %zu; deepest %zu reflections;\n"
              "(path, wall) drawn, mirrors passed on aside: polygon %zu (shown by no pixel centre %zu), rectangle %zu (%zu)\n",
              pixels, reflected, missed, witnesses, deepest, entries[0], unseen[0], entries[1], unseen[1]);
}

// Detail objects: a triangle through a window lies in both rooms and is assigned to both
// sectors (clipped to each cell); one that leaves the bounds, or is not planar, is a typed
// error naming it.
TEST(PortalRender, DetailsAreAssignedToTheSectorsTheyMeet) {
  const ExactKernel k;
  const gen::RoomGrid g = windows_everywhere(2, 1);
  const auto s = gen::room_grid_sectors(k, g);
  Scene<Q> details;
  details.polygons = {{{3, 2, Q(3, 2)}, {5, 2, Q(3, 2)}, {4, 2, Q(7, 4)}},  // through the window x = 4
                      {{1, 1, 1}, {2, 1, 1}, {1, 2, 1}}};                    // inside room 0
  const SectorDetails<ExactKernel> d(k, s, details);
  std::size_t pieces[2] = {0, 0};
  std::set<std::size_t> sectors_of_first;
  for (std::size_t sec = 0; sec < d.per_sector().size(); ++sec)
    for (const auto& piece : d.per_sector()[sec]) {
      ++pieces[piece.detail];
      if (piece.detail == 0) sectors_of_first.insert(sec);
      for (const auto& p : piece.polygon) EXPECT_EQ(piece.detail == 0 ? p.y : p.z, piece.detail == 0 ? 2 : 1) << "a piece stays in its polygon's plane";
    }
  EXPECT_EQ(pieces[0], 2u) << "the triangle through the window is in both rooms";
  EXPECT_EQ(sectors_of_first.size(), 2u);
  EXPECT_EQ(pieces[1], 1u);
  auto code = [&](Scene<Q> bad) {
    try {
      SectorDetails<ExactKernel>(k, s, bad);
    } catch (const Error& e) {
      return std::string(to_string(e.code())) + ": " + e.what();
    }
    return std::string("none");
  };
  Scene<Q> outside, skew;
  outside.polygons = {{{1, 1, 1}, {2, 1, 1}, {1, 2, 9}}};
  skew.polygons = {{{1, 1, 1}, {2, 1, 1}, {2, 2, 1}, {1, 2, 2}}};
  EXPECT_NE(code(outside).find("details polygon 0 leaves the bounds"), std::string::npos) << code(outside);
  EXPECT_EQ(code(skew).substr(0, 12), "bad_argument");
}

// With detail objects portal rendering is conservative, not exact (the chapter: exact only
// for convex sectors without detail objects), judged by the exact pixel rays, which meet the
// details as they meet the walls: 36 random grids, each with a crate in a room and a triangle
// through three random room points, both regions: every pixel's first hit, wall or detail,
// is drawn (zero missed). Over-inclusion, measured: polygon-region draws with area whose ray
// shows something else (a wall behind a detail; 0 without details, as tested above), and
// distinct walls and details drawn that no pixel centre shows.
TEST(PortalRender, DetailsConservativeAgainstTheOracle) {
  const ExactKernel k;
  const int w = 24, h = 18;
  std::size_t pixels = 0, on_details = 0, missed = 0, draws = 0, hidden = 0, distinct = 0, unseen = 0;
  for (std::uint64_t seed = 0; seed < 36; ++seed) {
    const RandomCase c = random_case(seed, w, h);
    const auto& g = c.grid;
    Rng rng(seed + 77);
    auto room_point = [&] {
      const int i = int(rng.uniform_int(0, g.nx - 1)), j = int(rng.uniform_int(0, g.ny - 1));
      return std::array<double, 3>{float((i + rng.uniform(0.125, 0.875)) * g.w), float((j + rng.uniform(0.125, 0.875)) * g.d),
                                   float(rng.uniform(0.125, 0.875) * g.h)};
    };
    gen::ScenePoints pts = gen::box_faces(room_point(), {float(0.1 * g.w), float(0.1 * g.d), float(0.1 * g.h)});
    pts.push_back({room_point(), room_point(), room_point()});
    const Scene<Q> details = gen::to_scene(k, pts);
    const auto s = gen::room_grid_sectors(k, g);
    const SectorDetails<ExactKernel> sd(k, s, details);
    std::vector<Polygon3<Q>> all = exact_walls(g);
    const std::size_t walls = all.size();
    all.insert(all.end(), details.polygons.begin(), details.polygons.end());
    const oracle::MirrorRays rays(all, {}, exact_camera(c.frame), 0);
    const auto truth = oracle::pixel_outcomes(rays, exact_camera(c.frame), w, h);
    std::set<std::size_t> shown_somewhere;
    for (const auto& px : truth)
      for (const auto& o : px) shown_somewhere.insert(o.face);
    for (int region = 0; region < 2; ++region) {
      const auto r = portal_render(k, s, camera(k, c.frame), {region == 0 ? ClipRegion::polygon : ClipRegion::rectangle}, &sd);
      std::set<std::size_t> faces;  // walls, then details from `walls` on, as the oracle numbers them
      for (const auto& d : r.drawn) faces.insert(d.detail ? walls + d.face : d.face);
      for (std::size_t p = 0; p < truth.size(); ++p) {
        if (truth[p].empty()) continue;
        bool shown = false;
        for (const auto& o : truth[p]) shown = shown || faces.count(o.face);
        EXPECT_TRUE(shown) << "seed " << seed << " region " << region << " pixel " << p;
        missed += !shown;
        if (region == 0) ++pixels, on_details += truth[p][0].face >= walls;
      }
      if (region != 0) continue;
      distinct += faces.size();
      for (std::size_t f : faces) unseen += !shown_somewhere.count(f);
      for (const auto& d : r.drawn) {
        if (area_sign(d.polygon) == 0) continue;
        Q sx = 0, sy = 0;
        for (const auto& v : d.polygon) sx += v.point.x, sy += v.point.y;
        sx /= Q(d.polygon.size()), sy /= Q(d.polygon.size());
        const auto out = rays.outcomes(sx, sy);
        ++draws;
        hidden += out.size() != 1 || out[0].face != (d.detail ? walls + d.face : d.face);
      }
    }
  }
  EXPECT_EQ(missed, 0u);
  EXPECT_GT(on_details, pixels / 20) << "the details are in view";
  EXPECT_GT(hidden, 0u) << "with details, some wall drawn is hidden behind one (not exact)";
  std::printf("details: pixels with a hit %zu (on a detail %zu), missed %zu; polygon draws with area %zu, whose ray shows something else %zu (%.1f %%);\n"
              "distinct walls and details drawn %zu, shown by no pixel centre %zu (%.1f %%)\n",
              pixels, on_details, missed, draws, hidden, 100.0 * double(hidden) / double(draws), distinct, unseen, 100.0 * double(unseen) / double(distinct));
}

// A corridor of k + 2 rooms turned by atan(3/4) (gen::turned_point: walls not axis-aligned,
// so no cut is snapped), a small window in each of its first k inner walls (centred on the
// corridor's axis within a quarter of its size), a solid last wall; the eye in room 0 on the
// axis looking down it through all k windows.
struct TurnedCorridor {
  gen::RoomGrid grid;
  Frame frame;
  std::size_t end_wall;  // the solid last wall's index in the scene
};

TurnedCorridor turned_corridor(std::size_t k, std::uint64_t seed) {
  Rng rng(seed);
  TurnedCorridor c;
  gen::RoomGrid& g = c.grid;
  g.nx = int(k) + 2, g.ny = 1, g.w = 4, g.d = 4, g.h = 3;
  for (std::size_t i = 0; i + 1 < std::size_t(g.nx); ++i) {
    const double half = rng.uniform(0.1, 0.4), du = rng.uniform(-0.25, 0.25) * half, dz = rng.uniform(-0.25, 0.25) * half;
    if (i < k) g.openings.push_back({2 + du - half, 2 + du + half, 1.5 + dz - half, 1.5 + dz + half});
    else g.openings.push_back({});
  }
  gen::quantize_grid(g);
  c.end_wall = gen::room_grid_walls(g).size() - 1;
  const auto eye = gen::turned_point(g, {rng.uniform(0.3, 1.0), 2, 1.5});
  const auto ahead = gen::turned_point(g, {double(g.nx) * 4, 2, 1.5});
  c.frame = look(eye, ahead, 20, 32, 32);
  return c;
}

using Parts = std::vector<std::vector<Point2<Q>>>;

// How far p lies outside the closed convex polygon `poly` (0 inside), decided exactly; the
// distance in double.
double outside(const Point2<Q>& p, std::vector<Point2<Q>> poly) {
  Q area = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) area += poly[i].x * poly[(i + 1) % poly.size()].y - poly[i].y * poly[(i + 1) % poly.size()].x;
  if (area < 0) std::reverse(poly.begin(), poly.end());
  double worst = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const auto& a = poly[i];
    const auto& b = poly[(i + 1) % poly.size()];
    const Q cr = (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
    const double len = std::hypot(Q(b.x - a.x).get_d(), Q(b.y - a.y).get_d());
    if (cr < 0) worst = std::max(worst, len > 0 ? -cr.get_d() / len : 1e300);
  }
  return worst;
}

// The vertices of `inner`'s parts outside every part of `outer`: whether any, and the
// greatest distance outside, relative to the size of `size_of`'s largest part (sqrt of area).
std::pair<bool, double> escapes(const Parts& inner, const Parts& outer, const Parts& size_of) {
  double size = 0;
  for (const auto& part : size_of) {
    Q a = 0;
    for (std::size_t i = 0; i < part.size(); ++i) a += part[i].x * part[(i + 1) % part.size()].y - part[i].y * part[(i + 1) % part.size()].x;
    size = std::max(size, std::sqrt(std::fabs(a.get_d()) / 2));
  }
  bool out = false;
  double worst = 0;
  for (const auto& part : inner)
    for (const auto& p : part) {
      double d = 1e300;
      for (const auto& o : outer) d = std::min(d, outside(p, o));
      out = out || d > 0, worst = std::max(worst, d / size);
    }
  return {out, worst};
}

// How float and double portal clipping fail as the sequence grows: on turned corridors of k
// windows, the end wall's drawn part (the region after k portals) under a rounded kernel
// against the exact one. Lost: an exact vertex outside the rounded region (a sliver of what
// is seen is gone); invented: a rounded vertex outside the exact region; sizes relative to
// the region's. Printed as a table (docs/portals.md); the exact render reaches the end wall
// on every corridor, and the rounded regions stay within a bound of roundoff size.
TEST(PortalRender, TurnedCorridorRoundingGrowsWithPortals) {
  const ExactKernel ek;
  const std::size_t corridors = 12;
  std::printf("| k | kernel | lost | worst lost | invented | worst invented | end wall not drawn | refused |\n|---:|---|---:|---:|---:|---:|---:|---:|\n");
  for (std::size_t k : {2u, 4u, 6u, 8u, 10u, 12u, 14u, 16u}) {
    std::size_t lost[3] = {0, 0, 0}, invented[3] = {0, 0, 0}, none[3] = {0, 0, 0}, errors[3] = {0, 0, 0};
    double worst_lost[3] = {0, 0, 0}, worst_invented[3] = {0, 0, 0};
    for (std::uint64_t seed = 0; seed < corridors; ++seed) {
      const TurnedCorridor c = turned_corridor(k, seed * 31 + k);
      const Box3<Q> box{{0, 0, 0}, {Q(gen::turned_grid_box(c.grid)[1][0]), Q(gen::turned_grid_box(c.grid)[1][1]), Q(c.grid.h)}};
      const Sectors<ExactKernel> es(ek, gen::to_scene(ek, gen::turned_grid_walls(c.grid)), box);
      const auto er = portal_render(ek, es, camera(ek, c.frame));
      Parts exact_parts;
      for (const auto& d : er.drawn)
        if (d.face == c.end_wall && area_sign(d.polygon) != 0) {
          exact_parts.emplace_back();
          for (const auto& v : d.polygon) exact_parts.back().push_back(v.point);
        }
      ASSERT_FALSE(exact_parts.empty()) << "k " << k << " seed " << seed << ": the exact render sees the end wall through every window";
      auto run = [&](const auto& k2, int slot) {
        using K2 = std::decay_t<decltype(k2)>;
        try {
          const auto bx = gen::turned_grid_box(c.grid);
          const Box3<typename K2::FT> b2{{k2.number(0.0), k2.number(0.0), k2.number(0.0)}, {k2.number(bx[1][0]), k2.number(bx[1][1]), k2.number(c.grid.h)}};
          const Sectors<K2> s2(k2, gen::to_scene(k2, gen::turned_grid_walls(c.grid)), b2);
          const auto r2 = portal_render(k2, s2, camera(k2, c.frame));
          Parts parts;
          for (const auto& d : r2.drawn)
            if (d.face == c.end_wall && d.polygon.size() >= 3) {
              parts.emplace_back();
              for (const auto& v : d.polygon) parts.back().push_back({k2.to_rational(v.point.x), k2.to_rational(v.point.y)});
            }
          if (parts.empty()) {
            ++none[slot];
            return;
          }
          // Either render may draw the end wall in several parts (paths, pieces); compare the
          // unions by their vertices.
          const auto [l, lw] = escapes(exact_parts, parts, exact_parts);
          const auto [n, nw] = escapes(parts, exact_parts, exact_parts);
          lost[slot] += l, invented[slot] += n;
          worst_lost[slot] = std::max(worst_lost[slot], lw), worst_invented[slot] = std::max(worst_invented[slot], nw);
        } catch (const Error&) {
          ++errors[slot];
        }
      };
      run(FloatKernel{}, 0);
      run(DoubleKernel{}, 1);
      run(FilteredKernel{}, 2);
    }
    const char* names[3] = {"float", "double", "filtered"};
    for (int m = 0; m < 3; ++m) {
      std::printf("| %zu | %s | %zu/%zu | %.1e | %zu/%zu | %.1e | %zu | %zu |\n", k, names[m], lost[m], corridors, worst_lost[m], invented[m], corridors,
                  worst_invented[m], none[m], errors[m]);
      // Rounding moves the region's edges by a few units of roundoff per portal, no more:
      // dropping a region line under rounded constructions grew it several-fold.
      const double bound = m == 0 ? 1e-3 : 1e-11;
      EXPECT_LT(worst_lost[m], bound) << names[m] << " k " << k;
      EXPECT_LT(worst_invented[m], bound) << names[m] << " k " << k;
      EXPECT_EQ(none[m] + errors[m], 0u) << names[m] << " k " << k;
    }
  }
}

TEST(PortalRender, TypedErrors) {
  const ExactKernel k;
  const auto s = gen::room_grid_sectors(k, windows_everywhere(2, 1));
  auto code = [&](const PortalCamera<Q>& cam) {
    try {
      portal_render(k, s, cam);
    } catch (const Error& e) {
      return e.code();
    }
    return ErrorCode::internal;
  };
  const PortalCamera<Q> ok{{2, 2, 1}, {0, -1, 0}, {0, 0, 1}, {1, 0, 0}, 1, 1, Q(1, 100)};
  PortalCamera<Q> outside = ok, flat = ok, no_near = ok;
  outside.eye = {20, 2, 1};
  flat.tan_y = 0;
  no_near.near_ = 0;
  EXPECT_EQ(code(outside), ErrorCode::bad_argument);
  EXPECT_EQ(code(flat), ErrorCode::bad_argument);
  EXPECT_EQ(code(no_near), ErrorCode::bad_argument);
  PortalRenderOptions few;
  few.max_visits = 1;
  const PortalCamera<Q> through{{1, 2, Q(3, 2)}, {0, -1, 0}, {0, 0, 1}, {1, 0, 0}, 1, 1, Q(1, 100)};
  try {
    portal_render(k, s, through, few);
    ADD_FAILURE() << "one visit is not enough to pass the window";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::limit_exceeded);
  }
}

}  // namespace
}  // namespace sightline
