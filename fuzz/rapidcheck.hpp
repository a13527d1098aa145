// sightline's generators as RapidCheck generators, for property tests of your own code:
//
//   rc::check("my orientation agrees with sightline's exact one", [] {
//     const auto t = *sightline::gen::nearly_collinear_2d();
//     RC_ASSERT(my_orient(t) == sightline::FilteredKernel{}.orient2d(t[0], t[1], t[2]));
//   });
// Each value is drawn from a seeded sightline::Rng, so it is reproducible; RapidCheck's
// shrinking does not apply to these configurations (shrink with `sightline fuzz` instead).
#pragma once

#include <rapidcheck.h>

#include <array>
#include <cstdint>

#include <sightline/fuzz/generators.hpp>

namespace sightline::gen {

namespace detail {
template <class F>
auto from_rng(F f) {
  return rc::gen::noShrink(rc::gen::map(rc::gen::arbitrary<std::uint64_t>(), [f](std::uint64_t seed) {
    Rng rng(seed);
    return f(rng);
  }));
}
}  // namespace detail

inline rc::Gen<std::array<Point2<double>, 3>> points2(Family family) {
  return detail::from_rng([family](Rng& r) { return points2(r, family); });
}
inline rc::Gen<std::array<Point3<double>, 4>> points3(Family family) {
  return detail::from_rng([family](Rng& r) { return points3(r, family); });
}
inline rc::Gen<TrianglePair> coplanar_triangles(Family family) {
  return detail::from_rng([family](Rng& r) { return coplanar_triangles(r, family); });
}
inline rc::Gen<TrianglePair> triangles_sharing_edge(Family family) {
  return detail::from_rng([family](Rng& r) { return triangles_sharing_edge(r, family); });
}
inline rc::Gen<RayCase> ray_through_vertex(Family family = Family::degenerate) {
  return detail::from_rng([family](Rng& r) { return ray_through_feature(r, false, family); });
}
inline rc::Gen<RayCase> ray_through_edge(Family family = Family::degenerate) {
  return detail::from_rng([family](Rng& r) { return ray_through_feature(r, true, family); });
}
inline rc::Gen<std::array<Point2<double>, 3>> nearly_collinear_2d() { return points2(Family::near_degenerate); }
inline rc::Gen<std::array<Point2<double>, 3>> collinear_2d() { return points2(Family::degenerate); }
inline rc::Gen<std::array<Point3<double>, 4>> nearly_coplanar_3d() { return points3(Family::near_degenerate); }
inline rc::Gen<std::array<Point3<double>, 4>> coplanar_3d() { return points3(Family::degenerate); }

}  // namespace sightline::gen
