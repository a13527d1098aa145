// Seeded generators of adversarial configurations for the predicates.
//
// Every coordinate is float-representable, so that every kernel sees exactly the same
// geometry and differences between kernels come from arithmetic alone.
//
// Families:
//   random          uniform 24-bit coordinates in [-1, 1)
//   degenerate      exactly collinear (2D) or coplanar (3D) points. Half are small-integer
//                   grid points on a line or plane (exact in double, hard for float); half are
//                   multi-scale points (few significant bits, scales 2^-30..2^30) on a dyadic
//                   line y = a x or plane z = a x + b y through the origin: their differences
//                   need up to 65 bits, so even double rounds them and the sign is often wrong.
//   near_degenerate a degenerate configuration with one coordinate moved by 1 to 4 float ulps
// For the algorithms: coplanar triangle pairs, triangles sharing an edge, rays through a
// vertex or an edge point of a triangle (exactly, on float coordinates).
// and all but `random` scaled by a power of two 2^s, s in [-60, 60] (exact: it moves exponents only).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <string_view>

#include <sightline/fuzz/float_grid.hpp>
#include <sightline/fuzz/rng.hpp>
#include <sightline/geom/point.hpp>
#include <sightline/predicates/expansion.hpp>

namespace sightline::gen {

enum class Family { random, degenerate, near_degenerate };

constexpr std::string_view to_string(Family f) {
  switch (f) {
    case Family::random: return "random";
    case Family::degenerate: return "degenerate";
    case Family::near_degenerate: return "near-degenerate";
  }
  return "?";
}

using sightline::is_float;

// A uniform float in [-1, 1) with a full 24-bit mantissa grid.
inline double uniform_coordinate(Rng& rng) {
  return static_cast<double>(rng.uniform_int(-(1 << 24), (1 << 24) - 1)) * 0x1p-24;
}

// n uniform coordinates.
inline void uniform_coordinates(Rng& rng, double* out, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out[i] = uniform_coordinate(rng);
}

// x moved by k float ulps (k may be negative); stays float-representable.
inline double float_ulps(double x, int k) {
  float f = static_cast<float>(x);
  const float dir = k > 0 ? INFINITY : -INFINITY;
  for (int i = 0; i < (k > 0 ? k : -k); ++i) f = std::nextafter(f, dir);
  return f;
}

// Moves one of n consecutive coordinates by 1 to 4 float ulps, up or down.
inline void nudge(Rng& rng, double* c, std::size_t n) {
  const auto i = static_cast<std::size_t>(rng.uniform_int(0, static_cast<std::int64_t>(n) - 1));
  const int k = static_cast<int>(rng.uniform_int(1, 4));
  c[i] = float_ulps(c[i], rng.coin() ? k : -k);
}

// Moves one coordinate of one of the points by 1 to 4 float ulps.
template <class P, std::size_t N>
void nudge(Rng& rng, std::array<P, N>& pts) {
  P& p = pts[static_cast<std::size_t>(rng.uniform_int(0, N - 1))];
  const int ulps = static_cast<int>(rng.uniform_int(1, 4));  // one draw per statement: operand order is unspecified
  const int k = rng.coin() ? ulps : -ulps;
  constexpr int dim = requires { p.z; } ? 3 : 2;  // Point2 or Point3
  switch (rng.uniform_int(0, dim - 1)) {
    case 0: p.x = float_ulps(p.x, k); break;
    case 1: p.y = float_ulps(p.y, k); break;
    default:
      if constexpr (dim == 3) p.z = float_ulps(p.z, k);
  }
}

// A random scale 2^s with s uniform in [lo, hi].
inline double random_scale(Rng& rng, int lo = -60, int hi = 60) {
  return std::ldexp(1.0, static_cast<int>(rng.uniform_int(lo, hi)));
}

namespace detail {

// A small odd integer times 2^k: few significant bits, any scale.
inline double multiscale_value(Rng& rng, int spread) {
  const double m = static_cast<double>(2 * rng.uniform_int(0, 15) + 1);
  const int k = static_cast<int>(rng.uniform_int(-spread, spread));
  return (rng.coin() ? -1.0 : 1.0) * std::ldexp(m, k);
}

inline double dyadic_slope(Rng& rng) {
  return static_cast<double>(rng.uniform_int(-31, 31)) * 0x1p-4;  // a/16 with |a| < 32
}

// Points (x_i, a x_i + c) on a dyadic line; each coordinate checked float-representable.
template <std::size_t N>
std::array<Point2<double>, N> on_line(Rng& rng) {
  for (;;) {
    std::array<Point2<double>, N> pts;
    bool ok = true;
    if (rng.coin()) {  // small-integer grid line p + t d
      const double px = static_cast<double>(rng.uniform_int(-(1 << 12), 1 << 12));
      const double py = static_cast<double>(rng.uniform_int(-(1 << 12), 1 << 12));
      const double dx = static_cast<double>(rng.uniform_int(-(1 << 10), 1 << 10));
      const double dy = static_cast<double>(rng.uniform_int(-(1 << 10), 1 << 10));
      for (auto& p : pts) {
        const double t = static_cast<double>(rng.uniform_int(-(1 << 10), 1 << 10));
        p = {px + t * dx, py + t * dy};
      }
    } else {  // multi-scale points on the line y = a x through the origin
      const double a = dyadic_slope(rng);
      for (auto& p : pts) {
        p.x = multiscale_value(rng, 30);
        p.y = a * p.x;  // exact: 10 significant bits
      }
    }
    for (const auto& p : pts) ok = ok && is_float(p.x) && is_float(p.y);
    if (ok) return pts;
  }
}

template <std::size_t N>
std::array<Point3<double>, N> on_plane(Rng& rng) {
  for (;;) {
    std::array<Point3<double>, N> pts;
    const double a = dyadic_slope(rng), b = dyadic_slope(rng);
    const bool grid = rng.coin();
    const double c = grid ? static_cast<double>(rng.uniform_int(-(1 << 10), 1 << 10)) : 0.0;
    bool ok = true;
    for (auto& p : pts) {
      if (grid) {
        p.x = static_cast<double>(rng.uniform_int(-(1 << 12), 1 << 12));
        p.y = static_cast<double>(rng.uniform_int(-(1 << 12), 1 << 12));
      } else {  // x and y share one scale per point; the scales differ by up to 2^60
        const double scale = std::ldexp(1.0, static_cast<int>(rng.uniform_int(-30, 30)));
        p.x = static_cast<double>(rng.uniform_int(-31, 31)) * scale;
        p.y = static_cast<double>(rng.uniform_int(-31, 31)) * scale;
      }
      p.z = a * p.x + b * p.y + c;
      ok = ok && is_float(p.x) && is_float(p.y) && is_float(p.z);
    }
    // The plane z = a x + b y + c is exactly representable only if every z is a float.
    if (ok) return pts;
  }
}

template <class P>
void scale_all(P* pts, std::size_t n, double s) {
  for (std::size_t i = 0; i < n; ++i) {
    pts[i].x *= s;
    pts[i].y *= s;
    if constexpr (requires { pts[i].z; }) pts[i].z *= s;
  }
}

}  // namespace detail

// Three points in the plane from the given family, scaled by a random power of two
// (except for `random`, which stays in [-1, 1)).
inline std::array<Point2<double>, 3> points2(Rng& rng, Family family, bool scaled = true) {
  std::array<Point2<double>, 3> pts;
  if (family == Family::random) {
    for (auto& p : pts) p = {uniform_coordinate(rng), uniform_coordinate(rng)};
  } else {
    pts = detail::on_line<3>(rng);
    if (scaled) detail::scale_all(pts.data(), pts.size(), random_scale(rng));
    // After scaling, so that the moved value stays a float.
    if (family == Family::near_degenerate) nudge(rng, pts);
  }
  return pts;
}

inline std::array<Point3<double>, 4> points3(Rng& rng, Family family, bool scaled = true) {
  std::array<Point3<double>, 4> pts;
  if (family == Family::random) {
    for (auto& p : pts) p = {uniform_coordinate(rng), uniform_coordinate(rng), uniform_coordinate(rng)};
  } else {
    pts = detail::on_plane<4>(rng);
    if (scaled) detail::scale_all(pts.data(), pts.size(), random_scale(rng));
    if (family == Family::near_degenerate) nudge(rng, pts);
  }
  return pts;
}

// --- Configurations for the algorithms ---------------------------------------------------------

struct TrianglePair {
  std::array<Point3<double>, 3> a, b;
};

// Two triangles in one plane: exactly coplanar for `degenerate`, one coordinate moved by 1-4
// float ulps for `near_degenerate`, uniform for `random`.
inline TrianglePair coplanar_triangles(Rng& rng, Family family) {
  std::array<Point3<double>, 6> pts;
  if (family == Family::random) {
    for (auto& p : pts) p = {uniform_coordinate(rng), uniform_coordinate(rng), uniform_coordinate(rng)};
  } else {
    pts = detail::on_plane<6>(rng);
    detail::scale_all(pts.data(), pts.size(), random_scale(rng));
    if (family == Family::near_degenerate) nudge(rng, pts);
  }
  return {{pts[0], pts[1], pts[2]}, {pts[3], pts[4], pts[5]}};
}

// Two triangles sharing the edge pq, traversed in opposite directions as in a closed mesh:
// a = (p, q, r), b = (q, p, s). For `degenerate` the four points are also coplanar (a flat
// fold), for `near_degenerate` s is then moved by 1-4 ulps off the plane.
inline TrianglePair triangles_sharing_edge(Rng& rng, Family family) {
  const TrianglePair t = coplanar_triangles(rng, family);
  return {{t.a[0], t.a[1], t.a[2]}, {t.a[1], t.a[0], t.b[0]}};
}

struct RayCase {
  Point3<double> origin;
  Vector3<double> direction;
  std::array<Point3<double>, 3> triangle;
  Point3<double> target;  // the vertex or edge point the exact ray passes through
};

namespace detail {

// A ray from origin = x - 2^m d through x, with every coordinate a float (retried until so).
inline bool aim_at(Rng& rng, const Point3<double>& x, RayCase& out) {
  for (int attempt = 0; attempt < 64; ++attempt) {
    const Vector3<double> d{static_cast<double>(rng.uniform_int(-255, 255)), static_cast<double>(rng.uniform_int(-255, 255)),
                            static_cast<double>(rng.uniform_int(-255, 255))};
    if (d.x == 0 && d.y == 0 && d.z == 0) continue;
    const double t = std::ldexp(1.0, static_cast<int>(rng.uniform_int(-12, 4)));
    // t d is exact (few bits, a power-of-two scale); x - t d must be exact too (a zero
    // TwoDiff error) and a float.
    Point3<double> o;
    double ex, ey, ez;
    expansion::two_diff(x.x, t * d.x, o.x, ex);
    expansion::two_diff(x.y, t * d.y, o.y, ey);
    expansion::two_diff(x.z, t * d.z, o.z, ez);
    if (ex == 0 && ey == 0 && ez == 0 && is_float(o.x) && is_float(o.y) && is_float(o.z)) {
      out.origin = o;
      out.direction = d;
      out.target = x;
      return true;
    }
  }
  return false;
}

inline Point3<double> grid_point(Rng& rng) {
  return {static_cast<double>(rng.uniform_int(-4096, 4096)), static_cast<double>(rng.uniform_int(-4096, 4096)),
          static_cast<double>(rng.uniform_int(-4096, 4096))};
}

}  // namespace detail

// A ray that passes exactly through a vertex of the triangle (`through_edge` false) or
// through the midpoint of one of its edges (true). Vertices on an integer grid (edge
// endpoints of equal parity, so the midpoint is on the grid too), then everything scaled by
// 2^s, s in [-40, 40]. `near_degenerate` moves the origin by 1-4 ulps.
inline RayCase ray_through_feature(Rng& rng, bool through_edge, Family family = Family::degenerate) {
  for (;;) {
    RayCase r;
    for (auto& v : r.triangle) v = detail::grid_point(rng);
    const auto i = static_cast<std::size_t>(rng.uniform_int(0, 2)), j = (i + 1) % 3;
    Point3<double> x = r.triangle[i];
    if (through_edge) {
      auto& b = r.triangle[j];
      // Same parity per axis, so that (a + b) / 2 is an integer.
      b = {b.x + (std::fmod(b.x - x.x, 2.0) != 0 ? 1 : 0), b.y + (std::fmod(b.y - x.y, 2.0) != 0 ? 1 : 0),
           b.z + (std::fmod(b.z - x.z, 2.0) != 0 ? 1 : 0)};
      x = {(x.x + b.x) / 2, (x.y + b.y) / 2, (x.z + b.z) / 2};
    }
    if (!detail::aim_at(rng, x, r)) continue;
    const double s = std::ldexp(1.0, static_cast<int>(rng.uniform_int(-40, 40)));
    auto scale = [s](Point3<double>& p) { p = {p.x * s, p.y * s, p.z * s}; };
    for (auto& v : r.triangle) scale(v);
    scale(r.origin);
    scale(r.target);
    if (family == Family::near_degenerate) {
      std::array<Point3<double>, 1> o{r.origin};
      nudge(rng, o);
      r.origin = o[0];
    }
    return r;
  }
}

// Convenience names for the common cases (what a user calls from a property test).
inline std::array<Point2<double>, 3> nearly_collinear_2d(Rng& rng) { return points2(rng, Family::near_degenerate); }
inline std::array<Point2<double>, 3> collinear_2d(Rng& rng) { return points2(rng, Family::degenerate); }
inline std::array<Point3<double>, 4> nearly_coplanar_3d(Rng& rng) { return points3(rng, Family::near_degenerate); }
inline std::array<Point3<double>, 4> coplanar_3d(Rng& rng) { return points3(rng, Family::degenerate); }

}  // namespace sightline::gen
