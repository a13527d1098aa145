// Adversarial cases for ray casting and bumping, shared by the ray ops, the tests and the
// benchmark: each is a fixed-length array of doubles (an op's case layout), generated from
// an Rng, and run under any kernel.
//
// Leak cases (8 doubles: mesh kind, scale exponent, origin, direction). A closed mesh
// (icosphere, torus, icosphere quantized to an integer grid, box), scaled by 2^s with s in
// [-26, 26] (about 1e-8 to 1e8), and a ray whose exact line passes through one of its
// vertices or edge midpoints (or, for `random`, a random face point) toward the mesh centre.
// The origin is x - 2^m d, exact in double (not in float: the float kernel sees the ray
// rounded, which is the realistic near-edge case). The observable is the number of
// crossings; fewer than the exact count is `edge-leak`, more is `double-hit`.
//
// Spawn cases (19 doubles: triangle, ray origin, ray direction, spawn direction w, gap
// exponent). A random triangle at scale 2^s (s in [-27, 27]) offset from the origin, a ray
// aimed at a random point of it, and a ray spawned from the hit point in direction w with
// the origin bumped by a policy. `self-hit`: the spawned ray hits the triangle again.
// `occluder-skipped`: a copy of the triangle translated by g along its dominant normal axis
// (toward w; g = 2^j ulps of float at the largest vertex coordinate of that axis, exact in
// float) is hit by the exact spawned ray but not by the kernel's bumped one.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include <gmpxx.h>

#include <sightline/fuzz/generators.hpp>
#include <sightline/fuzz/meshes.hpp>
#include <sightline/fuzz/rng.hpp>
#include <sightline/geom/kernel/exact_kernel.hpp>
#include <sightline/geom/kernel/filtered_kernel.hpp>
#include <sightline/geom/ray/scene_queries.hpp>
#include <sightline/predicates/expansion.hpp>

namespace sightline::raycases {

// --- Leaks ---------------------------------------------------------------------------------

enum class MeshKind { icosphere = 0, torus = 1, grid_icosphere = 2, box = 3 };
inline constexpr int mesh_kinds = 4;
inline constexpr const char* mesh_names[] = {"icosphere", "torus", "grid-icosphere", "box"};
inline constexpr std::size_t leak_case_size = 8;

inline meshes::Mesh make_mesh(int kind, int scale_exp) {
  meshes::Mesh m;
  switch (kind) {
    case 0: m = meshes::icosphere(1); break;
    case 1: m = meshes::torus(10, 6, 1.0, 0.4); break;
    case 2: m = meshes::icosphere(1), meshes::quantize(m, 256); break;
    default: m = meshes::box({-1, -0.5, -0.75}, {1.25, 0.5, 0.5}); break;
  }
  meshes::scale(m, std::ldexp(1.0, scale_exp));  // a power of two: exact
  return m;
}

// The mesh of a case, built once per thread.
inline const meshes::Mesh& leak_mesh(int kind, int scale_exp) {
  thread_local std::map<std::pair<int, int>, meshes::Mesh> cache;
  auto [it, fresh] = cache.try_emplace({kind, scale_exp});
  if (fresh) it->second = make_mesh(kind, scale_exp);
  return it->second;
}

// Validates the case's mesh fields (a case replayed from a file may hold anything).
inline std::pair<int, int> leak_mesh_id(const double* c) {
  const double kind = c[0], s = c[1];
  if (!(kind >= 0 && kind < mesh_kinds && kind == std::floor(kind)) || !(s >= -60 && s <= 60 && s == std::floor(s)))
    throw Error(ErrorCode::bad_argument, "leak case: mesh kind must be 0..3 and the scale exponent an integer in [-60, 60]");
  return {static_cast<int>(kind), static_cast<int>(s)};
}

// A ray from x - 2^m d through x toward c (every coordinate exact in double).
inline bool aim_through(Rng& rng, const std::array<double, 3>& x, const std::array<double, 3>& c, double* out) {
  const double span = std::max({std::fabs(x[0] - c[0]), std::fabs(x[1] - c[1]), std::fabs(x[2] - c[2]), 1e-300});
  const int e = std::ilogb(span);
  double d[3];
  for (int i = 0; i < 3; ++i)
    d[i] = std::round((c[i] - x[i]) / std::ldexp(1.0, e - 5)) + static_cast<double>(rng.uniform_int(-4, 4));
  if (d[0] == 0 && d[1] == 0 && d[2] == 0) return false;
  const double t = std::ldexp(1.0, e - 3);
  for (int i = 0; i < 3; ++i) {
    double o, err;
    expansion::two_diff(x[i], t * d[i], o, err);
    if (err != 0) return false;
    out[i] = o, out[3 + i] = d[i];
  }
  return true;
}

// The fan triangles of the case's mesh in k's numbers, cached per thread, kernel, method
// and traversal (the BVH, or the brute-force array scan that references use).
template <class K>
const RayScene<K>& leak_scene(const K& k, const double* c, RayMethod method, Traversal traversal = Traversal::bvh) {
  const auto [kind, s] = leak_mesh_id(c);
  using Key = std::tuple<std::string, int, int, int, int>;
  thread_local std::map<Key, std::unique_ptr<RayScene<K>>> cache;
  auto& slot = cache[Key{k.name(), kind, s, static_cast<int>(method), static_cast<int>(traversal)}];
  if (!slot) {
    const meshes::Mesh& m = leak_mesh(kind, s);
    Scene<typename K::FT> scene;
    for (const auto& f : m.faces) {
      Polygon3<typename K::FT> poly;
      for (std::size_t i : f) poly.push_back({k.number(m.points[i][0]), k.number(m.points[i][1]), k.number(m.points[i][2])});
      scene.polygons.push_back(std::move(poly));
    }
    slot = std::make_unique<RayScene<K>>(k, scene, RaySceneOptions{method, traversal});
  }
  return *slot;
}

template <class K>
std::size_t leak_crossings(const K& k, const double* c, RayMethod method) {
  const RayScene<K>& scene = leak_scene(k, c, method);
  const Ray3<typename K::FT> ray{{k.number(c[2]), k.number(c[3]), k.number(c[4])}, {k.number(c[5]), k.number(c[6]), k.number(c[7])}, {}};
  return scene.depth_complexity(ray);
}

// The filtered reference decides with exact predicates, but on its own line, through o and
// a rounded second point. reference_case scales d by a power of two (exact) past the mesh,
// |d'| >= reach = 2^(s+9) + 2 |o| (the grid mesh has radius 2^(s+8)), so that point's
// rounding is 2^-52 of |q|, small against |q - o| and the stability shift. (With
// q = fl(o + d), generated directions of |d| ~ 32 next to |o| ~ 5 |mesh| kept only
// 2^-52 |o| / |d| of the direction: at scale 2^24 on the grid mesh the reference's line
// missed the case's by 2^12, more than the stability shift.)
inline std::array<double, leak_case_size> reference_case(const double* c) {
  std::array<double, leak_case_size> r;
  std::copy(c, c + leak_case_size, r.begin());
  const double omax = std::max({std::fabs(c[2]), std::fabs(c[3]), std::fabs(c[4])});
  const double dmax = std::max({std::fabs(c[5]), std::fabs(c[6]), std::fabs(c[7])});
  const double reach = std::ldexp(1.0, static_cast<int>(c[1]) + 9) + 2 * omax;
  if (!(dmax > 0) || !std::isfinite(dmax) || !std::isfinite(reach)) return r;  // invalid: left as it is
  const int e = std::ilogb(reach) - std::ilogb(dmax) + 1;
  for (int i = 5; i < 8; ++i) r[static_cast<std::size_t>(i)] = std::ldexp(c[i], e);
  return r;
}

// Whether the filtered reference's line (that of reference_case) is close to the case's:
// q = fl(o + d') is off by at most 2^-53 |q| per axis; the mesh lies within |x| <= 2^(s+9),
// so the parameters that reach it are t <= (|o| + 2^(s+9)) / |d'| (max norms), and there
// the two lines are at most t 2^-52 |q| apart. Requiring that to be at most 2^(s-22) keeps
// it 256 times inside the stability shift below (a generated case's is about 2^-50 |o|).
// A scaled direction that underflowed or overflowed fails it: such cases (and any where
// the check fails) take the exact kernel, which decides on the case's own line.
inline bool leak_reference_line_close(const double* c) {
  const auto r = reference_case(c);
  const double scale = std::ldexp(1.0, static_cast<int>(c[1]));
  double omax = 0, dmax = 0, qmax = 0, dmin = INFINITY;
  for (std::size_t i = 0; i < 3; ++i) {
    omax = std::max(omax, std::fabs(r[2 + i]));
    dmax = std::max(dmax, std::fabs(r[5 + i]));
    qmax = std::max(qmax, std::fabs(r[2 + i] + r[5 + i]));
    // A component scaled into the subnormals lost bits: the direction changed.
    if (r[5 + i] != 0) dmin = std::min(dmin, std::fabs(r[5 + i]));
  }
  if (!std::isfinite(dmax) || !(dmin >= 0x1p-1022)) return false;
  const double tmax = (omax + 512 * scale) / dmax;
  return tmax * qmax * 0x1p-52 <= scale * 0x1p-22;
}

// The exact number of crossings of a stable case (see leak_case_stable), by the exact
// method with exact predicates: in the filtered kernel on reference_case when its line is
// close enough to have the same count (fast), else in the exact kernel on the case itself
// (rational q = o + d, the case's own line). with_reference_kernel makes that choice for
// every leak-case op: fn(kernel, case) with the case that kernel should run.
template <class Fn>
auto with_reference_kernel(const double* c, Fn&& fn) {
  if (leak_reference_line_close(c)) {
    const auto r = reference_case(c);
    return fn(FilteredKernel{}, r.data());
  }
  return fn(ExactKernel{}, c);
}
inline std::size_t leak_reference(const double* c, RayMethod method = RayMethod::exact) {
  if (method == RayMethod::moller_trumbore) return leak_crossings(ExactKernel{}, c, method);
  return with_reference_kernel(c, [&](const auto& k, const double* rc) { return leak_crossings(k, rc, RayMethod::exact); });
}

// Whether a leak case is well formed (a known mesh, a finite nonzero direction) and its ray
// is not tangent to the surface: what the exact-kernel invariants of the leak ops assume.
inline bool leak_case_valid(const double* c) {
  for (std::size_t i = 0; i < leak_case_size; ++i)
    if (!std::isfinite(c[i])) return false;
  try {
    leak_mesh_id(c);
  } catch (const Error&) {
    return false;
  }
  return c[5] != 0 || c[6] != 0 || c[7] != 0;
}

// A line is tangent to the surface (no count is right for it) when its count changes under
// a shift of 2^-14 of the mesh size along any axis or any of the eight corner diagonals:
// far more than the reference's rounding of the line, so for a stable case every line the
// kernels see has the same exact count. The diagonals catch a line along an edge: each
// axis shift of a segment on a box's vertical edge keeps it outside or in one face's plane
// (count 0), while the inward diagonal moves it inside (count 1). The shifted origins must
// be exact in double (with |o| = 2^61 a shift of 2^-14 rounds away, and a "shifted" line
// equal to the case's would prove nothing): otherwise the case is not known to be stable.
inline bool leak_case_stable(const double* c) {
  if (!leak_case_valid(c)) return false;
  try {
    const std::size_t n = leak_reference(c);
    const double shift = std::ldexp(1.0, static_cast<int>(c[1]) - 14);
    // The count with the origin moved by shift * (dx, dy, dz), each in {-1, 0, 1}.
    auto same_count_after = [&](const int (&dir)[3]) {
      double shifted[leak_case_size];
      std::copy(c, c + leak_case_size, shifted);
      for (int axis = 0; axis < 3; ++axis) {
        if (dir[axis] == 0) continue;
        double err;
        expansion::two_sum(c[2 + axis], dir[axis] * shift, shifted[2 + axis], err);
        if (err != 0 || !std::isfinite(shifted[2 + axis])) return false;
      }
      return leak_reference(shifted) == n;
    };
    for (int axis = 0; axis < 3; ++axis)
      for (int sign : {-1, 1}) {
        int dir[3] = {0, 0, 0};
        dir[axis] = sign;
        if (!same_count_after(dir)) return false;
      }
    for (int corner = 0; corner < 8; ++corner) {
      const int dir[3] = {corner & 1 ? 1 : -1, corner & 2 ? 1 : -1, corner & 4 ? 1 : -1};
      if (!same_count_after(dir)) return false;
    }
    return true;
  } catch (const Error&) {
    return false;
  }
}

// family 0: random face point, 1: a vertex, 2: an edge midpoint. Rays tangent to the
// surface (whose exact count depends on the tie-break or on an arbitrarily small shift of
// the line) are skipped: no count is right for them.
inline void generate_leak(Rng& rng, int family, double* c) {
  for (;;) {
    const int kind = static_cast<int>(rng.uniform_int(0, mesh_kinds - 1));
    const int s = static_cast<int>(rng.uniform_int(-26, 26));
    const meshes::Mesh& m = leak_mesh(kind, s);
    std::array<double, 3> centre{0, 0, 0};
    for (const auto& p : m.points)
      for (int i = 0; i < 3; ++i) centre[i] += p[i];
    for (double& v : centre) v = to_float_grid(v / static_cast<double>(m.points.size()));
    const auto& f = m.faces[static_cast<std::size_t>(rng.uniform_int(0, static_cast<std::int64_t>(m.faces.size()) - 1))];
    const std::size_t i = static_cast<std::size_t>(rng.uniform_int(0, static_cast<std::int64_t>(f.size()) - 1));
    const auto& a = m.points[f[i]];
    const auto& b = m.points[f[(i + 1) % f.size()]];
    const auto& cc = m.points[f[(i + 2) % f.size()]];
    std::array<double, 3> x;
    if (family == 1) x = a;
    else if (family == 2) x = {(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2};
    else {
      const double u = rng.uniform(0.05, 0.9), v = rng.uniform(0.05, 0.9) * (1 - u);
      for (int j = 0; j < 3; ++j) x[j] = to_float_grid(a[j] + u * (b[j] - a[j]) + v * (cc[j] - a[j]));
    }
    c[0] = kind, c[1] = s;
    if (!aim_through(rng, x, centre, c + 2)) continue;
    // A line tangent to the surface at the feature (possible on the torus) has no one right
    // count: the two tie-break rules may disagree, each consistent with its own shift.
    // Tangent lines are also recognised by a count that changes when the line is shifted by
    // 2^-14 of the mesh size (far more than any kernel's rounding of it) along any axis.
    if (leak_case_stable(c)) return;
  }
}

// --- Spawned rays ------------------------------------------------------------------------

inline constexpr std::size_t spawn_case_size = 19;

inline void generate_spawn(Rng& rng, int family, double* c) {
  // family 0 (random): unit scale near the origin; 1 (multiscale): coordinates 2^-27..2^27
  // (about 1e-8..1e8); 2 (far-from-origin): unit scale, 2^10 away from the origin.
  const int e = family == 1 ? static_cast<int>(rng.uniform_int(-27, 27)) : 0;
  const int off = family == 1 ? static_cast<int>(rng.uniform_int(0, 8)) : (family == 2 ? 10 : 0);
  const double s = std::ldexp(1.0, e), so = std::ldexp(1.0, e + off);
  double o[3];
  for (double& v : o) v = gen::uniform_coordinate(rng) * so;
  auto f = [](double x) { return to_float_grid(x); };
  for (;;) {
    for (int v = 0; v < 3; ++v)
      for (int i = 0; i < 3; ++i) c[3 * v + i] = f(o[i] + gen::uniform_coordinate(rng) * s);
    // Reject slivers: the normal must be well away from zero.
    const double ux = c[3] - c[0], uy = c[4] - c[1], uz = c[5] - c[2], vx = c[6] - c[0], vy = c[7] - c[1], vz = c[8] - c[2];
    const double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
    if (std::sqrt(nx * nx + ny * ny + nz * nz) > 0.05 * s * s) break;
  }
  const double u = rng.uniform(0.02, 0.96), v = rng.uniform(0.02, 0.96) * (1 - u);
  double target[3];
  for (int i = 0; i < 3; ++i) target[i] = c[i] + u * (c[3 + i] - c[i]) + v * (c[6 + i] - c[i]);
  for (int i = 0; i < 3; ++i) {
    c[9 + i] = f(target[i] + gen::uniform_coordinate(rng) * 4 * s);  // ray origin
    c[12 + i] = f(target[i] - c[9 + i]);                              // direction
  }
  do {
    for (int i = 0; i < 3; ++i) c[15 + i] = gen::uniform_coordinate(rng);  // spawn direction
  } while (c[15] == 0 && c[16] == 0 && c[17] == 0);
  c[18] = static_cast<double>(rng.uniform_int(0, 23));  // occluder gap: 2^j float ulps
}

struct SpawnOutcome {
  bool valid = false;         // the primary ray hit the triangle
  bool self_hit = false;      // the spawned ray hit the triangle again
  bool occluder_hit = false;  // the spawned ray hit the occluder
  mpq_class offset = 0;       // |bumped origin - hit point|, max norm, exact
  mpq_class scale = 0;        // the hit point's largest coordinate magnitude
  Point3<mpq_class> point{0, 0, 0};   // the primary hit point, exact
  Point3<mpq_class> origin{0, 0, 0};  // the spawned ray's (bumped) origin, exact
};

inline bool spawn_case_ok(const double* c) {
  for (std::size_t i = 0; i < spawn_case_size; ++i)
    if (!std::isfinite(c[i])) return false;
  return c[18] >= 0 && c[18] <= 60 && c[18] == std::floor(c[18]);
}

// The occluder: the triangle translated by g along its dominant normal axis, toward w.
inline std::array<double, 9> spawn_occluder(const double* c) {
  const double ux = c[3] - c[0], uy = c[4] - c[1], uz = c[5] - c[2], vx = c[6] - c[0], vy = c[7] - c[1], vz = c[8] - c[2];
  const double n[3] = {uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx};
  const int axis = (std::fabs(n[0]) >= std::fabs(n[1]) && std::fabs(n[0]) >= std::fabs(n[2])) ? 0 : (std::fabs(n[1]) >= std::fabs(n[2]) ? 1 : 2);
  const double wn = n[0] * c[15] + n[1] * c[16] + n[2] * c[17];
  const double side = (wn >= 0) == (n[axis] >= 0) ? 1.0 : -1.0;
  const double big = std::max({std::fabs(c[axis]), std::fabs(c[3 + axis]), std::fabs(c[6 + axis]), 0x1p-126});
  const double ulp = std::ldexp(1.0, std::ilogb(big) - 23);
  const double g = ulp * std::ldexp(1.0, static_cast<int>(c[18]));
  std::array<double, 9> occ;
  for (int i = 0; i < 9; ++i) occ[i] = c[i] + (i % 3 == axis ? side * g : 0.0);
  return occ;
}

// Runs one spawn case under k with the given policy (eps for absolute, relative, normal).
template <class K>
SpawnOutcome run_spawn(const K& k, const double* c, BumpPolicy policy, double eps, RayMethod method = RayMethod::watertight) {
  using FT = typename K::FT;
  SpawnOutcome out;
  auto pt = [&](const double* p) { return Point3<FT>{k.number(p[0]), k.number(p[1]), k.number(p[2])}; };
  const Triangle3<FT> tri{pt(c), pt(c + 3), pt(c + 6)};
  std::vector<SceneTriangle<FT>> one{{tri, 0}};
  const RayScene<K> scene(k, one, {method, Traversal::scan});
  const Point3<FT> o = pt(c + 9);
  const Ray3<FT> primary{o, Vector3<FT>{k.number(c[12]), k.number(c[13]), k.number(c[14])}, {}};
  const FirstHit<FT> h = scene.first_hit(primary);
  if (!h.hit) return out;
  out.valid = true;
  const Vector3<FT> w{k.number(c[15]), k.number(c[16]), k.number(c[17])};
  const Point3<FT> start = bump_origin(k, SurfacePoint<FT>{h.point, h.normal, h.error}, w, BumpOptions<FT>{policy, k.number(eps)});
  const Ray3<FT> spawned{start, w, {}};
  out.self_hit = ray_triangle(k, spawned, tri, {method}).hit;
  const auto occ = spawn_occluder(c);
  const Triangle3<FT> otri{pt(occ.data()), pt(occ.data() + 3), pt(occ.data() + 6)};
  out.occluder_hit = ray_triangle(k, spawned, otri, {method}).hit;
  const mpq_class dx = abs(k.to_rational(start.x) - k.to_rational(h.point.x)), dy = abs(k.to_rational(start.y) - k.to_rational(h.point.y)),
                  dz = abs(k.to_rational(start.z) - k.to_rational(h.point.z));
  out.offset = std::max({dx, dy, dz});
  out.point = {k.to_rational(h.point.x), k.to_rational(h.point.y), k.to_rational(h.point.z)};
  out.origin = {k.to_rational(start.x), k.to_rational(start.y), k.to_rational(start.z)};
  out.scale = std::max({abs(k.to_rational(h.point.x)), abs(k.to_rational(h.point.y)), abs(k.to_rational(h.point.z))});
  return out;
}

// The exact reference: the same policy in exact arithmetic (the exact hit point, the exact
// offset). Its occluder_hit says whether the policy itself skips the occluder; a kernel that
// misses an occluder the exact policy hits skipped it by rounding.
inline SpawnOutcome spawn_reference(const double* c, BumpPolicy policy = BumpPolicy::none, double eps = 0.0) {
  return run_spawn(ExactKernel{}, c, policy, eps, RayMethod::exact);
}

}  // namespace sightline::raycases
