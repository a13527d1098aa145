// What a kernel provides. Algorithms in geom/ take the kernel object first (then their
// inputs, then an options struct) and decide only through these predicates; a kernel that misses one fails to compile at
// the algorithm that needs it, naming the missing requirement.
#pragma once

#include <concepts>
#include <string>

#include <gmpxx.h>

#include <sightline/geom/plane.hpp>
#include <sightline/geom/point.hpp>
#include <sightline/predicates/sign.hpp>

namespace sightline {

// The number type of kernel K (an alias, so that requirements can name FT(expression)).
template <class K>
using FieldOf = typename K::FT;

template <class K>
concept Kernel = requires(const K& k, const typename K::FT& a, const Point2<typename K::FT>& p2,
                          const Point3<typename K::FT>& p3, const Vector2<typename K::FT>& v2,
                          const Vector3<typename K::FT>& v3, const Plane3<typename K::FT>& plane,
                          const PlaneThroughPoints<typename K::FT>& plane3, double x, const mpq_class& q,
                          bool* inexact, int axis) {
  typename K::FT;
  // Identity: the name used by eval and the CLI ("double", "mpfr:100"), and how far its
  // predicates can be trusted.
  { k.name() } -> std::convertible_to<std::string>;
  { K::predicate_tag } -> std::convertible_to<PrecisionTag>;
  { K::exact_constructions } -> std::convertible_to<bool>;
  // Input conversion: every kernel receives the same coordinates, rounds them to nearest
  // and says when that was inexact; non-finite or unrepresentable input throws an Error.
  { k.number(x, inexact) } -> std::same_as<typename K::FT>;
  { k.number(q, inexact) } -> std::same_as<typename K::FT>;
  { k.to_double(a) } -> std::same_as<double>;
  { k.to_rational(a) } -> std::same_as<mpq_class>;
  // Constants of FT's own precision (an mpfr:N zero needs its N): 0, 1, and the unit
  // roundoff u of the constructions (the largest power of two with fl(1 + u) == 1: 2^-24
  // for float, 2^-53 for double, 2^-N for mpfr:N; 0 when constructions are exact).
  { k.zero() } -> std::same_as<typename K::FT>;
  { k.one() } -> std::same_as<typename K::FT>;
  { k.unit_roundoff() } -> std::same_as<typename K::FT>;
  // Constructions: the field operations of FT, rounded to nearest in FT (float, double,
  // filtered, mpfr:N, cgal-epick) or exact (exact, cgal-epeck). geom/point.hpp composes
  // them into vector constructions; algorithms never decide on their results except
  // through the predicates below.
  { FieldOf<K>(a + a) } -> std::same_as<typename K::FT>;
  { FieldOf<K>(a - a) } -> std::same_as<typename K::FT>;
  { FieldOf<K>(a * a) } -> std::same_as<typename K::FT>;
  { FieldOf<K>(a / a) } -> std::same_as<typename K::FT>;
  { FieldOf<K>(-a) } -> std::same_as<typename K::FT>;
  // Decisions on constructed numbers: the sign of a, and of a - b, exact for the values
  // as stored (so as good as the construction that produced them, no better).
  { k.abs(a) } -> std::same_as<typename K::FT>;
  { k.max(a, a) } -> std::same_as<typename K::FT>;
  { k.sign(a) } -> std::same_as<Sign>;
  { k.compare(a, a) } -> std::same_as<Sign>;
  // The sign of ax by - ay bx on four constructed numbers as stored, Exact in every kernel
  // (the watertight ray test's edge functions on its rounded sheared coordinates).
  { k.det2_sign(a, a, a, a) } -> std::same_as<Sign>;
  // orient3d's sign, Exact in every kernel (the exact ray/triangle method's decisions).
  { k.orient3d_exact(p3, p3, p3, p3) } -> std::same_as<Sign>;
  // Predicates on input geometry.
  { k.orient2d(p2, p2, p2) } -> std::same_as<Sign>;
  { k.orient3d(p3, p3, p3, p3) } -> std::same_as<Sign>;
  { k.side_of_plane(plane, p3) } -> std::same_as<Sign>;
  { k.side_of_plane(plane3, p3) } -> std::same_as<Sign>;
  { k.dot_sign(v2, v2) } -> std::same_as<Sign>;
  { k.dot_sign(v3, v3) } -> std::same_as<Sign>;
  { k.compare_coordinate(p2, p2, axis) } -> std::same_as<Sign>;
  { k.compare_coordinate(p3, p3, axis) } -> std::same_as<Sign>;
  { k.compare_squared_distance(p2, p2, p2) } -> std::same_as<Sign>;
  { k.compare_squared_distance(p3, p3, p3) } -> std::same_as<Sign>;
};

}  // namespace sightline
