// The brute-force reference for potentially visible sets of room grids
// (fuzz/indoor_scenes.hpp): exact sample segments through the openings, each tested by the
// exact ray oracle (RayScene with the exact method: the open segment meets no closed
// wall), marking which rooms see each other. It knows the rooms from the grid's own
// numbers, never from the sectors under test, so a PVS that leaves out a room this finds
// visible is wrong. Sampling finds a subset of the truly visible pairs: over-inclusion
// measured against it is an upper bound.
#pragma once

#include <algorithm>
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

// What the rays of a camera meet first (the reference of portal rendering). Everything is
// in exact camera space, sharing no code with geom/portal: a wall vertex p becomes
// ((p − eye)·right, (p − eye)·up, −(p − eye)·forward), and the screen point (sx, sy) is the
// ray t (sx, sy, −1), t > 0. A wall (a convex planar polygon) is met at t = n·a / n·d when
// t ≥ near (what is nearer is clipped away) and the point lies in the closed polygon; a ray
// in the wall's plane meets nothing. first_hits lists every wall met at the least t
// (several on a shared edge), empty when the ray meets none.
struct ExactCamera {
  Point3<mpq_class> eye;
  Vector3<mpq_class> right, up, forward;
  mpq_class tan_x, tan_y, near_;
};

class CameraWalls {
 public:
  using Q = mpq_class;
  CameraWalls(const std::vector<Polygon3<Q>>& walls, const ExactCamera& cam) : near_(cam.near_) {
    for (const auto& w : walls) {
      std::vector<V> c;
      for (const auto& p : w) {
        const Vector3<Q> d = p - cam.eye;
        c.push_back({dot(d, cam.right), dot(d, cam.up), Q(-dot(d, cam.forward))});
      }
      V n{0, 0, 0};
      for (std::size_t i = 1; i + 1 < c.size(); ++i) {  // convex and planar: every fan triangle turns the same way
        const V t = cross3(sub(c[i], c[0]), sub(c[i + 1], c[0]));
        n = {n.x + t.x, n.y + t.y, n.z + t.z};
      }
      walls_.push_back(std::move(c));
      normals_.push_back(n);
    }
  }

  std::vector<std::size_t> first_hits(const Q& sx, const Q& sy) const {
    const V d{sx, sy, Q(-1)};
    std::optional<Q> best;
    std::vector<std::size_t> at;
    for (std::size_t w = 0; w < walls_.size(); ++w) {
      const V& n = normals_[w];
      const Q nd = dot3(n, d);
      if (sgn(nd) == 0) continue;
      const Q t = dot3(n, walls_[w][0]) / nd;
      if (t < near_ || (best && t > *best)) continue;
      const V q{t * d.x, t * d.y, t * d.z};
      bool in = true;
      const auto& c = walls_[w];
      for (std::size_t e = 0; e < c.size() && in; ++e) in = sgn(dot3(cross3(sub(c[(e + 1) % c.size()], c[e]), sub(q, c[e])), n)) >= 0;
      if (!in) continue;
      if (!best || t < *best) best = t, at.clear();
      at.push_back(w);
    }
    return at;
  }

 private:
  struct V {
    Q x, y, z;
  };
  static V sub(const V& a, const V& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
  static Q dot3(const V& a, const V& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
  static V cross3(const V& a, const V& b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
  Q near_;
  std::vector<std::vector<V>> walls_;
  std::vector<V> normals_;
};

// The first hits of every pixel centre of a width × height picture, row-major from the top
// row: pixel (i, j) is the screen point ((2i + 1 − w) / w · tan_x, (h − 2j − 1) / h · tan_y).
inline std::vector<std::vector<std::size_t>> pixel_first_hits(const std::vector<Polygon3<mpq_class>>& walls, const ExactCamera& cam, int width,
                                                             int height) {
  const CameraWalls cw(walls, cam);
  std::vector<std::vector<std::size_t>> out;
  out.reserve(std::size_t(width) * std::size_t(height));
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i)
      out.push_back(cw.first_hits((mpq_class(2 * i + 1 - width) / width) * cam.tan_x, (mpq_class(height - 2 * j - 1) / height) * cam.tan_y));
  return out;
}

// What a pixel ray shows when some walls are mirrors (the reference of portal rendering with
// mirrors), in exact world space, sharing no code with geom/portal. The pixel ray of screen
// point (sx, sy) is eye + t D with D the world direction whose camera coordinates are
// (sx, sy, −1) (D = A⁻¹ (sx, sy, −1), A the rows right, up, −forward: so t is the camera
// depth, and the near plane is t ≥ near). At a mirror, met at t_m, the ray goes on
// reflected: origin and direction are reflected through the mirror's plane (x − 2 ((x − a)·n
// / n·n) n), which keeps the parameter, so the same t ≥ near holds and only t > t_m counts.
// After max_reflections mirrors a mirror is what the ray shows. An outcome is a wall met
// first and the mirrors passed to reach it; several outcomes when walls tie at the least t
// (a shared edge), none when the ray leaves. Walls are convex planar polygons met in the
// closed polygon; a ray in a wall's plane meets nothing.
struct RayOutcome {
  std::vector<std::size_t> mirrors;
  std::size_t face;
  auto operator<=>(const RayOutcome&) const = default;
};

class MirrorRays {
 public:
  using Q = mpq_class;
  MirrorRays(std::vector<Polygon3<Q>> walls, std::vector<bool> mirror, const ExactCamera& cam, std::size_t max_reflections)
      : walls_(std::move(walls)), mirror_(std::move(mirror)), cam_(cam), max_(max_reflections) {
    mirror_.resize(walls_.size(), false);
    for (const auto& w : walls_) {
      Vector3<Q> n{0, 0, 0};
      for (std::size_t i = 1; i + 1 < w.size(); ++i) n = n + cross(w[i] - w[0], w[i + 1] - w[0]);
      normals_.push_back(n);
    }
    const Vector3<Q> r1 = cam.right, r2 = cam.up, r3 = -cam.forward;
    c1_ = cross(r2, r3), c2_ = cross(r3, r1), c3_ = cross(r1, r2);
    det_ = dot(r1, c1_);
  }

  // The outcomes of screen point (sx, sy), ascending.
  std::vector<RayOutcome> outcomes(const Q& sx, const Q& sy) const {
    const Vector3<Q> d = Q(Q(1) / det_) * (sx * c1_ + sy * c2_ + Q(-1) * c3_);
    std::vector<RayOutcome> out;
    std::vector<std::size_t> path;
    trace(cam_.eye, d, std::nullopt, path, out);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

 private:
  void trace(const Point3<Q>& o, const Vector3<Q>& d, const std::optional<Q>& after, std::vector<std::size_t>& path, std::vector<RayOutcome>& out) const {
    std::optional<Q> best;
    std::vector<std::size_t> at;
    for (std::size_t w = 0; w < walls_.size(); ++w) {
      const Vector3<Q>& n = normals_[w];
      const Q nd = dot(n, d);
      if (sgn(nd) == 0) continue;
      const Q t = dot(n, walls_[w][0] - o) / nd;
      if (t < cam_.near_ || (after && t <= *after) || (best && t > *best)) continue;
      const Point3<Q> q = o + t * d;
      const auto& c = walls_[w];
      bool in = true;
      for (std::size_t e = 0; e < c.size() && in; ++e) in = sgn(dot(cross(c[(e + 1) % c.size()] - c[e], q - c[e]), n)) >= 0;
      if (!in) continue;
      if (!best || t < *best) best = t, at.clear();
      at.push_back(w);
    }
    for (std::size_t w : at) {
      if (!mirror_[w] || path.size() >= max_) {
        out.push_back({path, w});
        continue;
      }
      const Vector3<Q>& n = normals_[w];
      const Q nn = dot(n, n);
      const Point3<Q> o2 = o - Q(2 * dot(o - walls_[w][0], n) / nn) * n;
      const Vector3<Q> d2 = d - Q(2 * dot(d, n) / nn) * n;
      path.push_back(w);
      trace(o2, d2, best, path, out);
      path.pop_back();
    }
  }

  std::vector<Polygon3<Q>> walls_;
  std::vector<bool> mirror_;
  ExactCamera cam_;
  std::size_t max_;
  std::vector<Vector3<Q>> normals_;
  Vector3<Q> c1_, c2_, c3_;
  Q det_;
};

// The outcomes of every pixel centre of a width × height picture, in pixel_first_hits' order.
inline std::vector<std::vector<RayOutcome>> pixel_outcomes(const MirrorRays& rays, const ExactCamera& cam, int width, int height) {
  std::vector<std::vector<RayOutcome>> out;
  out.reserve(std::size_t(width) * std::size_t(height));
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i)
      out.push_back(rays.outcomes((mpq_class(2 * i + 1 - width) / width) * cam.tan_x, (mpq_class(height - 2 * j - 1) / height) * cam.tan_y));
  return out;
}

}  // namespace sightline::oracle
