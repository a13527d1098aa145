// Defocus and motion blur as a coverage reference (CG:PP 36.9.2–3): the coverage of a pixel
// by a triangle seen through a thin lens during a shutter interval is the integral over
// lens points L and times t of the pixel's exact coverage by the triangle as the lens
// point L sees it at time t. This header evaluates that integral by quadrature over given
// lens and shutter samples, each term exact (pixel_coverage.hpp), so the only
// approximation is the quadrature's, which the caller controls; approximate schemes
// (stochastic rasterization: one ray per sample with a random lens point and time) are
// measured against it.
//
// Camera model, in camera coordinates: the lens lies in the plane z = 0, the plane in
// focus is z = d, and picture coordinates are the in-focus plane's (pixel (x, y) is the
// square [x, x + 1] × [y, y + 1] of the plane z = d; callers scale the scene). The thin
// lens sends every ray through the in-focus point F = (x, y, d), so the ray from lens point
// L towards F meets the triangle exactly when F lies in the central projection of the
// triangle from L onto z = d: Q = L + (P − L) · d / P.z for each vertex P (the exact ray
// oracle's answer for every F at once; tests/geom/coverage/blur_coverage_test.cpp checks it
// against exact ray–triangle tests). A point on the plane in focus projects to itself from
// every lens point: in focus, no blur. The triangle moves linearly, P(t) = P0 + t (P1 − P0).
//
// Precision. The projections are rational constructions (one division per vertex), so the
// result is the exact quadrature under `exact` and `cgal-epeck`; in the rounded kernels
// each term is pixel_coverage's answer on rounded projected vertices. The decision that a
// vertex is in front of the lens (P.z > 0) is the kernel's exact sign of the constructed
// P(t).z.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <sightline/geom/coverage/pixel_coverage.hpp>
#include <sightline/geom/coverage/sample_coverage.hpp>
#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/point.hpp>
#include <sightline/predicates/error.hpp>
#include <sightline/predicates/sign.hpp>

namespace sightline {

template <class FT>
struct MovingTriangle {
  std::array<Point3<FT>, 3> at_open;   // the vertices when the shutter opens (t = 0)
  std::array<Point3<FT>, 3> at_close;  // and when it closes (t = 1)
};

// The triangle at time t as lens point (lx, ly, 0) projects it onto the plane in focus z = d.
template <Kernel K>
std::vector<Point2<typename K::FT>> project_from_lens(const K& k, const MovingTriangle<typename K::FT>& tri, const Point2<typename K::FT>& lens,
                                                      const typename K::FT& t, const typename K::FT& d) {
  using FT = typename K::FT;
  std::vector<Point2<FT>> out;
  for (int i = 0; i < 3; ++i) {
    const Point3<FT>& a = tri.at_open[i];
    const Point3<FT>& b = tri.at_close[i];
    const Point3<FT> p{FT(a.x + FT(t * FT(b.x - a.x))), FT(a.y + FT(t * FT(b.y - a.y))), FT(a.z + FT(t * FT(b.z - a.z)))};
    if (k.sign(p.z) != Sign::positive)
      throw Error(ErrorCode::degenerate, "blur coverage: a vertex is not in front of the lens (z <= 0) during the shutter interval");
    const FT s = FT(d / p.z);
    out.push_back({FT(lens.x + FT(FT(p.x - lens.x) * s)), FT(lens.y + FT(FT(p.y - lens.y) * s))});
  }
  return out;
}

// The mean over every (lens sample, time sample) pair of the exact coverage of the pixel
// with lower-left corner `pixel` (at least one sample of each).
template <Kernel K>
typename K::FT blur_coverage(const K& k, const MovingTriangle<typename K::FT>& tri, const Point2<typename K::FT>& pixel, const typename K::FT& d,
                             const std::vector<Point2<typename K::FT>>& lens_samples, const std::vector<typename K::FT>& time_samples) {
  using FT = typename K::FT;
  if (lens_samples.empty() || time_samples.empty())
    throw Error(ErrorCode::wrong_arity, "blur coverage: at least one lens sample and one time sample are needed");
  if (k.sign(d) != Sign::positive) throw Error(ErrorCode::bad_argument, "blur coverage: the plane in focus must be in front of the lens (d > 0)");
  FT sum = k.zero(), count = k.zero();
  for (const auto& lens : lens_samples)
    for (const auto& t : time_samples) {
      sum = FT(sum + pixel_coverage(k, project_from_lens(k, tri, lens, t, d), pixel).coverage);
      count = FT(count + k.one());
    }
  return FT(sum / count);
}

// The midpoints of an m × m grid of cells over the square aperture [−r, r]² (lens
// samples), and of m equal sub-intervals of the shutter [0, 1] (time samples): the midpoint
// rule, exact positions in every kernel for moderate m.
template <Kernel K>
std::vector<Point2<typename K::FT>> lens_grid(const K& k, const typename K::FT& r, int m) {
  using FT = typename K::FT;
  if (m < 1 || m > 1024) throw Error(ErrorCode::bad_argument, "lens grid: 1 to 1024 samples per side, got " + std::to_string(m));
  const FT mm = detail::small_integer(k, m);
  std::vector<FT> c;
  for (int i = 0; i < m; ++i) c.push_back(FT(r * FT(FT(detail::small_integer(k, 2 * i + 1) - mm) / mm)));
  std::vector<Point2<FT>> out;
  for (const FT& y : c)
    for (const FT& x : c) out.push_back({x, y});
  return out;
}

template <Kernel K>
std::vector<typename K::FT> shutter_midpoints(const K& k, int m) {
  using FT = typename K::FT;
  if (m < 1 || m > 1 << 20) throw Error(ErrorCode::bad_argument, "shutter samples: 1 to 2^20, got " + std::to_string(m));
  const FT two_m = detail::small_integer(k, 2 * m);
  std::vector<FT> out;
  for (int i = 0; i < m; ++i) out.push_back(FT(detail::small_integer(k, 2 * i + 1) / two_m));
  return out;
}

}  // namespace sightline
