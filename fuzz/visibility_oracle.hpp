// The exact sample oracle for list-priority visibility (BSP orders, depth sorts, painter's
// sorts): for a grid of sample rays, the fragment painted last at each sample must be part
// of the polygon the exact ray meets first, and the fragments of each polygon must cover
// exactly its area. Everything here is exact (GMP rationals): a kernel's fragments are
// converted with k.to_rational, so rounded cut vertices are judged where they really are.
//
// Samples that are ambiguous by exact test are skipped: a ray through a polygon's or a
// painted fragment's boundary, or meeting two polygons at the same depth first.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <vector>

#include <gmpxx.h>

#include <sightline/geom/bsp/bsp_tree.hpp>
#include <sightline/geom/split.hpp>
#include <sightline/geom/depth_sort/view.hpp>
#include <sightline/geom/kernel/exact_kernel.hpp>
#include <sightline/geom/kernel/filtered_kernel.hpp>
#include <sightline/geom/scene.hpp>

namespace sightline::oracle {

using Q = mpq_class;
using QPoint = Point3<Q>;
using QPolygon = Polygon3<Q>;

struct Painted {
  std::size_t source;
  QPolygon polygon;
};

struct SampleReport {
  std::size_t samples = 0;     // rays cast
  std::size_t checked = 0;     // unambiguous rays
  std::size_t misordered = 0;  // painted last by a fragment of another polygon than the first hit
  std::size_t uncovered = 0;   // a polygon is hit but no fragment covers the sample (a crack)
  std::optional<std::size_t> first_bad;  // index of the first failing sample (row-major)
};

template <class K>
QPoint rational(const K& k, const Point3<typename K::FT>& p) {
  return {k.to_rational(p.x), k.to_rational(p.y), k.to_rational(p.z)};
}
template <class K>
QPolygon rational(const K& k, const Polygon3<typename K::FT>& poly) {
  QPolygon out;
  out.reserve(poly.size());
  for (const auto& p : poly) out.push_back(rational(k, p));
  return out;
}

namespace detail {
enum class Cover { outside, boundary, inside };

// Whether the line o→t passes through the closed convex polygon, strictly or on its boundary.
// Used with the exact kernel on rationals, and with the filtered kernel (exact predicates)
// as a fast path for rays and polygons whose coordinates are all doubles.
template <class K, class P>
Cover line_cover(const K& k, const P& o, const P& t, const std::vector<P>& poly) {
  bool pos = false, neg = false, zero = false;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Sign s = k.orient3d(o, t, poly[i], poly[(i + 1) % poly.size()]);
    pos = pos || s == Sign::positive;
    neg = neg || s == Sign::negative;
    zero = zero || s == Sign::zero;
  }
  if (pos && neg) return Cover::outside;
  return zero ? Cover::boundary : Cover::inside;
}

// A point's coordinates as doubles when each is exactly one.
inline std::optional<Point3<double>> exact_double(const QPoint& p) {
  const Point3<double> d{p.x.get_d(), p.y.get_d(), p.z.get_d()};
  if (Q(d.x) != p.x || Q(d.y) != p.y || Q(d.z) != p.z) return std::nullopt;
  return d;
}
inline std::optional<std::vector<Point3<double>>> exact_doubles(const QPolygon& poly) {
  std::vector<Point3<double>> out;
  for (const auto& p : poly) {
    const auto d = exact_double(p);
    if (!d) return std::nullopt;
    out.push_back(*d);
  }
  return out;
}

inline Q fraction(long a, long b) {
  Q q(a, b);
  q.canonicalize();
  return q;
}

// A screen box (in doubles) around a polygon's exact projection, widened far beyond the
// rounding of the conversion: a sample outside it is outside the polygon for certain, so
// the exact tests run only on samples near the polygon.
struct Box {
  double x0 = -INFINITY, x1 = INFINITY, y0 = -INFINITY, y1 = INFINITY;
  bool excludes(double x, double y) const { return x < x0 || x > x1 || y < y0 || y > y1; }
};
inline Box screen_box(const ExactKernel& k, const View<Q>& view, const QPolygon& poly, double slack) {
  Box b{INFINITY, -INFINITY, INFINITY, -INFINITY};
  try {
    for (const auto& p : poly) {
      const Point2<Q> s = screen_point(k, view, p);
      const double x = s.x.get_d(), y = s.y.get_d();
      b.x0 = std::min(b.x0, x), b.x1 = std::max(b.x1, x), b.y0 = std::min(b.y0, y), b.y1 = std::max(b.y1, y);
    }
  } catch (const Error&) {
    return Box{};  // a vertex not in front of the eye: no box, test exactly
  }
  const double m = slack + 1e-9 * std::max({std::fabs(b.x0), std::fabs(b.x1), std::fabs(b.y0), std::fabs(b.y1)});
  b.x0 -= m, b.x1 += m, b.y0 -= m, b.y1 += m;
  return b;
}

inline Q plane_value(const QPoint& a, const QPoint& b, const QPoint& c, const QPoint& x) {
  const Q ux = b.x - a.x, uy = b.y - a.y, uz = b.z - a.z, vx = c.x - a.x, vy = c.y - a.y, vz = c.z - a.z;
  const Q nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
  return Q(nx * (x.x - a.x) + ny * (x.y - a.y) + nz * (x.z - a.z));
}
}  // namespace detail

// Casts grid × grid sample rays over the screen box of `scene` seen from `view` and
// checks the painted order (back to front) against the exact first hits.
inline SampleReport check_samples(const Scene<Q>& scene, const std::vector<Painted>& painted, const View<Q>& view, int grid) {
  const ExactKernel k;
  SampleReport r;
  if (scene.polygons.empty() || grid <= 0) return r;
  const auto planes = source_planes(k, scene);
  // The screen box of the scene.
  bool first = true;
  Q x0, x1, y0, y1;
  for (const auto& poly : scene.polygons)
    for (const auto& p : poly) {
      const Point2<Q> s = screen_point(k, view, p);
      if (first) x0 = x1 = s.x, y0 = y1 = s.y, first = false;
      x0 = s.x < x0 ? s.x : x0, x1 = s.x > x1 ? s.x : x1;  // exact rationals: comparisons are exact
      y0 = s.y < y0 ? s.y : y0, y1 = s.y > y1 ? s.y : y1;
    }
  const Q rr = dot(view.right, view.right), uu = dot(view.up, view.up), aa = dot(view.axis, view.axis);
  const Vector3<Q> a_unit = Q(1 / aa) * view.axis;
  // The mean depth of the scene's vertices (positive: screen_point above threw otherwise).
  // A perspective sample ray is aimed through its point at that depth, so the point lies
  // among the scene's coordinates and rounding it to doubles moves the sample by a hair
  // relative to the scene (at depth 1 it would be lost in the rounding of a far eye).
  Q mean_depth = 0;
  std::size_t vertices = 0;
  if (!view.at_infinity)
    for (const auto& poly : scene.polygons)
      for (const auto& p : poly) mean_depth += view_depth(view, p), ++vertices;
  if (vertices > 0) mean_depth /= Q(static_cast<unsigned long>(vertices));
  const double slack = 1e-9 * std::max(std::fabs(Q(x1 - x0).get_d()), std::fabs(Q(y1 - y0).get_d()));
  std::vector<detail::Box> source_boxes, painted_boxes;
  for (const auto& poly : scene.polygons) source_boxes.push_back(detail::screen_box(k, view, poly, slack));
  for (const auto& f : painted) painted_boxes.push_back(detail::screen_box(k, view, f.polygon, slack));
  std::vector<std::optional<std::vector<Point3<double>>>> source_d, painted_d;
  for (const auto& poly : scene.polygons) source_d.push_back(detail::exact_doubles(poly));
  for (const auto& f : painted) painted_d.push_back(detail::exact_doubles(f.polygon));
  const FilteredKernel fk;
  // Plain values and flags (not optionals) keep GCC's maybe-uninitialized analysis quiet.
  const auto eye_opt = view.at_infinity ? std::nullopt : detail::exact_double(view.eye);
  const bool have_eye_d = eye_opt.has_value();
  const Point3<double> eye_d = have_eye_d ? *eye_opt : Point3<double>{0, 0, 0};
  for (int j = 0; j < grid; ++j)
    for (int i = 0; i < grid; ++i) {
      ++r.samples;
      // Cell centres, nudged by an odd fraction so that symmetric scenes rarely put a
      // sample exactly on an edge.
      const Q fx = detail::fraction(2 * i + 1, 2 * grid) + detail::fraction(1, 7919 * grid);
      const Q fy = detail::fraction(2 * j + 1, 2 * grid) + detail::fraction(1, 7933 * grid);
      Q sx = x0 + (x1 - x0) * fx, sy = y0 + (y1 - y0) * fy;
      const Vector3<Q> offset = Q(sx / rr) * view.right + Q(sy / uu) * view.up;
      QPoint o, t;
      if (view.at_infinity) {
        o = QPoint{0, 0, 0} + offset;
        t = o + view.axis;
      } else {
        o = view.eye;
        t = view.eye + mean_depth * (a_unit + offset);  // at depth mean_depth, on screen at (sx, sy)
        // Any point on the sample's ray will do: one with double coordinates lets the
        // filtered predicates decide. The rounded point defines the ray actually cast, so
        // the sample becomes its exact screen position; it is used only when it stays in
        // front of the eye and within 1/1024 of a grid cell of the intended sample
        // (else the exact point is cast: a far eye or huge exponent spreads could
        // otherwise turn the ray, or pile every sample onto one).
        const QPoint tr{Q(t.x.get_d()), Q(t.y.get_d()), Q(t.z.get_d())};
        const Vector3<Q> w = tr - view.eye;
        const Q z = dot(w, view.axis);
        if (sgn(z) > 0) {
          const Q rx = dot(w, view.right) / z, ry = dot(w, view.up) / z;
          const Q ex = abs(Q(rx - sx)) * (1024 * grid), ey = abs(Q(ry - sy)) * (1024 * grid);
          if (ex <= x1 - x0 && ey <= y1 - y0) t = tr, sx = rx, sy = ry;
        }
      }
      // The box tests below use the screen position of the ray actually cast.
      const double dx = sx.get_d(), dy = sy.get_d();
      const auto t_opt = have_eye_d ? detail::exact_double(t) : std::nullopt;
      const bool have_t_d = t_opt.has_value();
      const Point3<double> t_d = have_t_d ? *t_opt : Point3<double>{0, 0, 0};
      auto cover = [&](const QPolygon& poly, const std::optional<std::vector<Point3<double>>>& poly_d) {
        if (have_eye_d && have_t_d && poly_d) return detail::line_cover(fk, eye_d, t_d, *poly_d);
        return detail::line_cover(k, o, t, poly);
      };
      // The exact first hit.
      std::optional<std::size_t> hit;
      Q best_t;
      bool ambiguous = false, hit_on_boundary = false;
      for (std::size_t s = 0; s < scene.polygons.size(); ++s) {
        if (source_boxes[s].excludes(dx, dy)) continue;
        const detail::Cover c = cover(scene.polygons[s], source_d[s]);
        if (c == detail::Cover::outside) continue;
        const auto& h = planes[s].through;
        const Q fo = detail::plane_value(h.p, h.q, h.r, o), ft = detail::plane_value(h.p, h.q, h.r, t);
        if (fo == ft) continue;  // parallel to the plane: edge-on, no area
        const Q tt = fo / (fo - ft);
        if (!view.at_infinity && sgn(tt) <= 0) continue;
        if (!hit || tt < best_t) {
          hit = s, best_t = tt, hit_on_boundary = c == detail::Cover::boundary, ambiguous = false;
        } else if (tt == best_t) {
          ambiguous = true;
        }
      }
      if (ambiguous || hit_on_boundary) continue;
      // The fragment painted last.
      std::optional<std::size_t> last;
      for (std::size_t f = 0; f < painted.size() && !ambiguous; ++f) {
        if (painted_boxes[f].excludes(dx, dy)) continue;
        const detail::Cover c = cover(painted[f].polygon, painted_d[f]);
        if (c == detail::Cover::boundary) ambiguous = true;
        else if (c == detail::Cover::inside) last = f;
      }
      if (ambiguous) continue;
      ++r.checked;
      const std::size_t index = static_cast<std::size_t>(j) * grid + i;
      if (hit && !last) {
        ++r.uncovered;
        if (!r.first_bad) r.first_bad = index;
      } else if (last && (!hit || painted[*last].source != *hit)) {
        ++r.misordered;
        if (!r.first_bad) r.first_bad = index;
      }
    }
  return r;
}

// Twice the signed area of poly projected along `axis`.
inline Q twice_area(const QPolygon& poly, int axis) {
  Q a = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Point2<Q> p = drop_axis(poly[i], axis), q = drop_axis(poly[(i + 1) % poly.size()], axis);
    a += p.x * q.y - q.x * p.y;
  }
  return a;
}

// The polygons whose fragments do not cover exactly their area (projected along the
// polygon's own axis: gaps, overlaps, or rounded cut points off the polygon's edges).
inline std::vector<std::size_t> coverage_failures(const Scene<Q>& scene, const std::vector<Painted>& painted) {
  const ExactKernel k;
  const auto planes = source_planes(k, scene);
  std::vector<Q> sum(scene.polygons.size(), Q(0));
  for (const auto& f : painted)
    if (f.source < sum.size()) sum[f.source] += twice_area(f.polygon, planes[f.source].axis);
  std::vector<std::size_t> bad;
  for (std::size_t s = 0; s < scene.polygons.size(); ++s)
    if (sum[s] != twice_area(scene.polygons[s], planes[s].axis)) bad.push_back(s);
  return bad;
}

// Fragments of a BSP tree with a vertex strictly on the wrong side of an ancestor's plane,
// by exact test of the stored (possibly rounded) vertices.
template <class K>
std::size_t wrong_side_fragments(const K& kernel, const BspTree<K>& tree) {
  const ExactKernel k;
  std::vector<PlaneThroughPoints<Q>> planes;
  for (const auto& p : tree.planes()) planes.push_back({rational(kernel, p.through.p), rational(kernel, p.through.q), rational(kernel, p.through.r)});
  std::size_t bad = 0;
  for (std::size_t f = 0; f < tree.fragments().size(); ++f) {
    const QPolygon poly = rational(kernel, tree.fragments()[f].polygon);
    bool wrong = false;
    for (std::size_t n = tree.fragment_nodes()[f]; !wrong && tree.nodes()[n].parent != BspTree<K>::none; n = tree.nodes()[n].parent) {
      const auto& node = tree.nodes()[n];
      const auto& h = planes[tree.nodes()[node.parent].plane];
      for (const auto& v : poly) {
        const Sign s = k.side_of_plane(h, v);
        if (s != Sign::zero && s != node.side_in_parent) wrong = true;
      }
    }
    bad += wrong ? 1 : 0;
  }
  return bad;
}

}  // namespace sightline::oracle
