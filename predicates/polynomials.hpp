// The predicate polynomials, written once over a generic number type T.
//
// Every kernel evaluates the same expression tree: float, double and MPFR round each
// operation (naive, Inexact), GMP rationals and stack expansions evaluate it exactly.
// Each intermediate goes through `m()`, which materialises GMP expression templates
// (gmpxx stores sub-expressions by reference, so an unmaterialised `auto` would dangle)
// and is the identity for every other type.
#pragma once

#include <type_traits>
#include <utility>

#include <gmpxx.h>

namespace sightline::poly {

template <class X>
struct is_gmp_expr : std::false_type {};
template <class T, class U>
struct is_gmp_expr<__gmp_expr<T, U>> : std::true_type {};

// Materialise: a GMP expression becomes a value of its own type (mpq_class for rationals,
// mpz_class for integers), anything else passes through unchanged.
template <class X>
struct gmp_value;
template <class T, class U>
struct gmp_value<__gmp_expr<T, U>> {
  using type = __gmp_expr<T, T>;  // mpz_class for integer expressions, mpq_class for rational ones
};

template <class X>
auto m(X&& x) {
  if constexpr (is_gmp_expr<std::remove_cvref_t<X>>::value)
    return typename gmp_value<std::remove_cvref_t<X>>::type(std::forward<X>(x));
  else return std::remove_cvref_t<X>(std::forward<X>(x));
}

// det[q - p, r - p]: positive when p, q, r turn counter-clockwise.
template <class T>
auto orient2d(const T& px, const T& py, const T& qx, const T& qy, const T& rx, const T& ry) {
  auto ux = m(qx - px), uy = m(qy - py);
  auto vx = m(rx - px), vy = m(ry - py);
  return m(m(ux * vy) - m(uy * vx));
}

// det[u, v, w] = u . (v x w), expanded along u with the pairing of Shewchuk's orient3d
// (the outer factors multiply 2x2 minors; the three terms are summed left to right).
template <class T>
auto det3(const T& ux, const T& uy, const T& uz, const T& vx, const T& vy, const T& vz, const T& wx,
          const T& wy, const T& wz) {
  auto mx = m(m(vy * wz) - m(vz * wy));
  auto my = m(m(vz * wx) - m(vx * wz));
  auto mz = m(m(vx * wy) - m(vy * wx));
  return m(m(m(ux * mx) + m(uy * my)) + m(uz * mz));
}

// det[q - p, r - p, s - p]: positive when s lies on the side of plane (p, q, r) from which
// p, q, r appear counter-clockwise (CGAL's orientation).
template <class T>
auto orient3d(const T& px, const T& py, const T& pz, const T& qx, const T& qy, const T& qz, const T& rx,
              const T& ry, const T& rz, const T& sx, const T& sy, const T& sz) {
  auto ux = m(qx - px), uy = m(qy - py), uz = m(qz - pz);
  auto vx = m(rx - px), vy = m(ry - py), vz = m(rz - pz);
  auto wx = m(sx - px), wy = m(sy - py), wz = m(sz - pz);
  return det3(ux, uy, uz, vx, vy, vz, wx, wy, wz);
}

// a . b in 2D and 3D, summed left to right.
template <class T>
auto dot2(const T& ax, const T& ay, const T& bx, const T& by) {
  return m(m(ax * bx) + m(ay * by));
}
template <class T>
auto dot3(const T& ax, const T& ay, const T& az, const T& bx, const T& by, const T& bz) {
  return m(m(m(ax * bx) + m(ay * by)) + m(az * bz));
}

// n . s + d: the plane n . x + d = 0 evaluated at s.
template <class T>
auto plane_value(const T& nx, const T& ny, const T& nz, const T& d, const T& sx, const T& sy, const T& sz) {
  return m(dot3(nx, ny, nz, sx, sy, sz) + d);
}

// |p - q|^2 - |p - r|^2 in 2D and 3D.
template <class T>
auto sqdist_difference2(const T& px, const T& py, const T& qx, const T& qy, const T& rx, const T& ry) {
  auto ax = m(px - qx), ay = m(py - qy);
  auto bx = m(px - rx), by = m(py - ry);
  return m(dot2(ax, ay, ax, ay) - dot2(bx, by, bx, by));
}
template <class T>
auto sqdist_difference3(const T& px, const T& py, const T& pz, const T& qx, const T& qy, const T& qz,
                        const T& rx, const T& ry, const T& rz) {
  auto ax = m(px - qx), ay = m(py - qy), az = m(pz - qz);
  auto bx = m(px - rx), by = m(py - ry), bz = m(pz - rz);
  return m(dot3(ax, ay, az, ax, ay, az) - dot3(bx, by, bz, bx, by, bz));
}

// ax by - ay bx: the 2x2 determinant of (a, b), positive when b lies counter-clockwise of a.
template <class T>
auto det2(const T& ax, const T& ay, const T& bx, const T& by) {
  return m(m(ax * by) - m(ay * bx));
}

}  // namespace sightline::poly
