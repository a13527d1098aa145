// Canonical cuts: where an edge crosses a line or plane, computed from its endpoints in a
// canonical order, so every polygon that shares the edge gets a bitwise identical cut
// point in every kernel (no cracks by construction). Mesa orders the endpoints outside →
// inside; we order them lexicographically (by exact coordinate comparisons), which does
// not depend on which side a caller calls "inside" and so also serves BSP splits, where
// both fragments keep the cut.
//
// The cut of edge (a, b) against a function f that is affine along the edge (the plane
// value n·x + d, or the edge function of a clip line) is a + t (b − a) with
// t = f(a) / (f(a) − f(b)) — the corrected Sutherland–Hodgman parameter of docs/design.md's
// errata, t = ((P − C)·n) / ((D − C)·n) with f(X) = (X − C)·n — taken from the canonical
// first endpoint. Rounded in inexact kernels (then the cut may lie a hair off the plane;
// the differential ops measure how often), exact in exact kernels.
#pragma once

#include <array>
#include <cstddef>

#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/plane.hpp>
#include <sightline/geom/point.hpp>
#include <sightline/predicates/error.hpp>
#include <sightline/predicates/sign.hpp>

namespace sightline {

namespace detail {
template <class FT> std::array<const FT*, 2> coords(const Point2<FT>& p) { return {&p.x, &p.y}; }
template <class FT> std::array<const FT*, 3> coords(const Point3<FT>& p) { return {&p.x, &p.y, &p.z}; }
template <class FT> std::array<const FT*, 4> coords(const Point4<FT>& p) { return {&p.x, &p.y, &p.z, &p.w}; }
}  // namespace detail

// Lexicographic comparison of two points by exact comparisons of their stored coordinates.
template <Kernel K, class P>
Sign compare_lexicographic(const K& k, const P& a, const P& b) {
  const auto ca = detail::coords(a), cb = detail::coords(b);
  for (std::size_t i = 0; i < ca.size(); ++i)
    if (const Sign s = k.compare(*ca[i], *cb[i]); s != Sign::zero) return s;
  return Sign::zero;
}

namespace detail {

// The value n·p + d of plane h at p, a construction (rounded in inexact kernels), always
// evaluated in the same order so equal inputs give equal bits.
template <class FT>
FT plane_value(const Plane3<FT>& h, const Point3<FT>& p) {
  return FT(h.normal.x * p.x + h.normal.y * p.y + h.normal.z * p.z + h.offset);
}

// a + t (b − a), coordinate by coordinate (also for attribute values).
template <class FT>
FT lerp(const FT& a, const FT& b, const FT& t) {
  return FT(a + t * (b - a));
}
template <class FT>
Point2<FT> lerp(const Point2<FT>& a, const Point2<FT>& b, const FT& t) {
  return {lerp(a.x, b.x, t), lerp(a.y, b.y, t)};
}
template <class FT>
Point3<FT> lerp(const Point3<FT>& a, const Point3<FT>& b, const FT& t) {
  return {lerp(a.x, b.x, t), lerp(a.y, b.y, t), lerp(a.z, b.z, t)};
}
template <class FT>
Point4<FT> lerp(const Point4<FT>& a, const Point4<FT>& b, const FT& t) {
  return {lerp(a.x, b.x, t), lerp(a.y, b.y, t), lerp(a.z, b.z, t), lerp(a.w, b.w, t)};
}

}  // namespace detail

// Where the cut lies on edge (a, b): interpolate from `from` toward the other endpoint
// by t. `from_a` says whether the canonical first endpoint is a.
template <class FT>
struct CanonicalCut {
  bool from_a;
  FT t;
  // The cut of any per-vertex quantity (the point itself, or an attribute) on this edge.
  template <class V>
  V apply(const V& at_a, const V& at_b) const {
    return from_a ? detail::lerp(at_a, at_b, t) : detail::lerp(at_b, at_a, t);
  }
};

// The canonical cut of edge (a, b), given f(a) = fa and f(b) = fb of strictly opposite
// signs as decided by the caller's predicates (which, for an inexact kernel, may disagree
// with the signs of the rounded fa, fb: then t is clamped to [0, 1], so the cut stays on
// the edge). Throws Error(degenerate) if fa − fb is zero (no crossing to cut).
template <Kernel K, class P>
CanonicalCut<typename K::FT> canonical_cut(const K& k, const P& a, const P& b, const typename K::FT& fa,
                                           const typename K::FT& fb) {
  using FT = typename K::FT;
  const bool from_a = compare_lexicographic(k, a, b) != Sign::positive;
  const FT& f0 = from_a ? fa : fb;
  const FT& f1 = from_a ? fb : fa;
  const FT den = FT(f0 - f1);
  if (k.sign(den) == Sign::zero) throw Error(ErrorCode::degenerate, "canonical_cut: the edge does not cross the plane");
  FT t = FT(f0 / den);
  if (k.sign(t) == Sign::negative) t = k.zero();
  else if (k.compare(t, k.one()) == Sign::positive) t = k.one();
  return {from_a, t};
}

}  // namespace sightline
