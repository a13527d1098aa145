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
// A vertex of a kernel with implicit points: its exact point.
template <ImplicitPoints K>
QPoint rational(const K& k, const PointOf3<K>& p) {
  return k.to_rational(p);
}
template <class K, class P>
QPolygon rational(const K& k, const std::vector<P>& poly) {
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

namespace detail {

// The screen box of the scene and what it takes to aim sample rays through it.
struct SampleFrame {
  Q x0, x1, y0, y1;   // the scene's exact screen box
  Q rr, uu;           // |right|^2, |up|^2
  Vector3<Q> a_unit;  // axis / |axis|^2
  Q mean_depth = 0;   // of the scene's vertices (perspective views)
  double slack = 0;   // widening of the polygons' double screen boxes
};

inline SampleFrame sample_frame(const ExactKernel& k, const Scene<Q>& scene, const View<Q>& view) {
  SampleFrame fr;
  bool first = true;
  for (const auto& poly : scene.polygons)
    for (const auto& p : poly) {
      const Point2<Q> s = screen_point(k, view, p);
      if (first) fr.x0 = fr.x1 = s.x, fr.y0 = fr.y1 = s.y, first = false;
      fr.x0 = s.x < fr.x0 ? s.x : fr.x0, fr.x1 = s.x > fr.x1 ? s.x : fr.x1;  // exact rationals: comparisons are exact
      fr.y0 = s.y < fr.y0 ? s.y : fr.y0, fr.y1 = s.y > fr.y1 ? s.y : fr.y1;
    }
  fr.rr = dot(view.right, view.right), fr.uu = dot(view.up, view.up);
  const Q aa = dot(view.axis, view.axis);
  fr.a_unit = Q(1 / aa) * view.axis;
  // The mean depth of the scene's vertices (positive: screen_point above threw otherwise).
  // A perspective sample ray is aimed through its point at that depth, so the point lies
  // among the scene's coordinates and rounding it to doubles moves the sample by a hair
  // relative to the scene (at depth 1 it would be lost in the rounding of a far eye).
  std::size_t vertices = 0;
  if (!view.at_infinity)
    for (const auto& poly : scene.polygons)
      for (const auto& p : poly) fr.mean_depth += view_depth(view, p), ++vertices;
  if (vertices > 0) fr.mean_depth /= Q(static_cast<unsigned long>(vertices));
  fr.slack = 1e-9 * std::max(std::fabs(Q(fr.x1 - fr.x0).get_d()), std::fabs(Q(fr.y1 - fr.y0).get_d()));
  return fr;
}

// Polygons ready for sample tests: exact, their screen boxes, and their double coordinates
// when every one is exactly a double (for the filtered fast path).
struct Targets {
  std::vector<const QPolygon*> polygons;
  std::vector<Box> boxes;
  std::vector<std::optional<std::vector<Point3<double>>>> doubles;
};

inline void add_target(Targets& t, const ExactKernel& k, const View<Q>& view, const QPolygon& poly, double slack) {
  t.polygons.push_back(&poly);
  t.boxes.push_back(screen_box(k, view, poly, slack));
  t.doubles.push_back(exact_doubles(poly));
}

// One sample ray o→t and the screen position (sx, sy) it passes through.
struct SampleRay {
  QPoint o, t;
  Q sx, sy;
};

inline SampleRay sample_ray(const SampleFrame& fr, const View<Q>& view, int grid, int i, int j) {
  // Cell centres, nudged by an odd fraction so that symmetric scenes rarely put a sample
  // exactly on an edge.
  const Q fx = fraction(2 * i + 1, 2 * grid) + fraction(1, 7919 * grid);
  const Q fy = fraction(2 * j + 1, 2 * grid) + fraction(1, 7933 * grid);
  SampleRay ray;
  ray.sx = fr.x0 + (fr.x1 - fr.x0) * fx, ray.sy = fr.y0 + (fr.y1 - fr.y0) * fy;
  const Vector3<Q> offset = Q(ray.sx / fr.rr) * view.right + Q(ray.sy / fr.uu) * view.up;
  if (view.at_infinity) {
    ray.o = QPoint{0, 0, 0} + offset;
    ray.t = ray.o + view.axis;
    return ray;
  }
  ray.o = view.eye;
  ray.t = view.eye + fr.mean_depth * (fr.a_unit + offset);  // at depth mean_depth, on screen at (sx, sy)
  // Any point on the sample's ray will do: one with double coordinates lets the filtered
  // predicates decide. The rounded point defines the ray actually cast, so the sample
  // becomes its exact screen position; it is used only when it stays in front of the eye
  // and within 1/1024 of a grid cell of the intended sample (else the exact point is cast:
  // a far eye or huge exponent spreads could otherwise turn the ray, or pile every sample
  // onto one).
  const QPoint tr{Q(ray.t.x.get_d()), Q(ray.t.y.get_d()), Q(ray.t.z.get_d())};
  const Vector3<Q> w = tr - view.eye;
  const Q z = dot(w, view.axis);
  if (sgn(z) > 0) {
    const Q rx = dot(w, view.right) / z, ry = dot(w, view.up) / z;
    const Q ex = abs(Q(rx - ray.sx)) * (1024 * grid), ey = abs(Q(ry - ray.sy)) * (1024 * grid);
    if (ex <= fr.x1 - fr.x0 && ey <= fr.y1 - fr.y0) ray.t = tr, ray.sx = rx, ray.sy = ry;
  }
  return ray;
}

// Exact cover tests of one sample ray, through the filtered kernel when the eye, the ray's
// second point and the polygon are all exact doubles.
class RayCover {
 public:
  RayCover(const View<Q>& view, const SampleRay& ray) : ray_(ray), dx_(ray.sx.get_d()), dy_(ray.sy.get_d()) {
    // Plain values and flags (not optionals) keep GCC's maybe-uninitialized analysis quiet.
    const auto eye_opt = view.at_infinity ? std::nullopt : exact_double(view.eye);
    const auto t_opt = eye_opt ? exact_double(ray.t) : std::nullopt;
    have_d_ = eye_opt.has_value() && t_opt.has_value();
    if (have_d_) eye_d_ = *eye_opt, t_d_ = *t_opt;
  }
  // Outside for certain when the ray's screen position is outside the polygon's box.
  Cover operator()(const Targets& targets, std::size_t i) const {
    if (targets.boxes[i].excludes(dx_, dy_)) return Cover::outside;
    if (have_d_ && targets.doubles[i]) return line_cover(fk_, eye_d_, t_d_, *targets.doubles[i]);
    return line_cover(k_, ray_.o, ray_.t, *targets.polygons[i]);
  }

 private:
  const SampleRay& ray_;
  double dx_, dy_;
  bool have_d_ = false;
  Point3<double> eye_d_{0, 0, 0}, t_d_{0, 0, 0};
  ExactKernel k_;
  FilteredKernel fk_;
};

// The source polygon the ray meets first; nullopt when it meets none; `usable` false when
// the first hit is on a polygon's boundary or two polygons are first at the same depth.
struct FirstHit {
  std::optional<std::size_t> polygon;
  bool usable = true;
};

inline FirstHit exact_first_hit(const Targets& sources, const std::vector<SourcePlane<Q>>& planes, const View<Q>& view,
                                const SampleRay& ray, const RayCover& cover) {
  FirstHit hit;
  Q best_t;
  bool ambiguous = false, on_boundary = false;
  for (std::size_t s = 0; s < sources.polygons.size(); ++s) {
    const Cover c = cover(sources, s);
    if (c == Cover::outside) continue;
    const auto& h = planes[s].through;
    const Q fo = plane_value(h.p, h.q, h.r, ray.o), ft = plane_value(h.p, h.q, h.r, ray.t);
    if (fo == ft) continue;  // parallel to the plane: edge-on, no area
    const Q tt = fo / (fo - ft);
    if (!view.at_infinity && sgn(tt) <= 0) continue;
    if (!hit.polygon || tt < best_t) {
      hit.polygon = s, best_t = tt, on_boundary = c == Cover::boundary, ambiguous = false;
    } else if (tt == best_t) {
      ambiguous = true;
    }
  }
  hit.usable = !ambiguous && !on_boundary;
  return hit;
}

// The fragment painted last at the sample; `usable` false when the ray passes through a
// painted fragment's boundary.
struct LastPainted {
  std::optional<std::size_t> fragment;
  bool usable = true;
};

inline LastPainted last_painted(const Targets& fragments, const RayCover& cover) {
  LastPainted last;
  for (std::size_t f = 0; f < fragments.polygons.size(); ++f) {
    const Cover c = cover(fragments, f);
    if (c == Cover::boundary) return {std::nullopt, false};
    if (c == Cover::inside) last.fragment = f;
  }
  return last;
}

}  // namespace detail

// Casts grid × grid sample rays over the screen box of `scene` seen from `view` and
// checks the painted order (back to front) against the exact first hits.
inline SampleReport check_samples(const Scene<Q>& scene, const std::vector<Painted>& painted, const View<Q>& view, int grid) {
  const ExactKernel k;
  SampleReport r;
  if (scene.polygons.empty() || grid <= 0) return r;
  const auto planes = source_planes(k, scene);
  const detail::SampleFrame frame = detail::sample_frame(k, scene, view);
  detail::Targets sources, fragments;
  for (const auto& poly : scene.polygons) detail::add_target(sources, k, view, poly, frame.slack);
  for (const auto& f : painted) detail::add_target(fragments, k, view, f.polygon, frame.slack);
  for (int j = 0; j < grid; ++j)
    for (int i = 0; i < grid; ++i) {
      ++r.samples;
      const detail::SampleRay ray = detail::sample_ray(frame, view, grid, i, j);
      const detail::RayCover cover(view, ray);
      const detail::FirstHit hit = detail::exact_first_hit(sources, planes, view, ray, cover);
      if (!hit.usable) continue;
      const detail::LastPainted last = detail::last_painted(fragments, cover);
      if (!last.usable) continue;
      ++r.checked;
      const std::size_t index = static_cast<std::size_t>(j) * grid + i;
      const bool uncovered = hit.polygon && !last.fragment;
      const bool misordered = last.fragment && (!hit.polygon || painted[*last.fragment].source != *hit.polygon);
      r.uncovered += uncovered ? 1 : 0;
      r.misordered += misordered ? 1 : 0;
      if ((uncovered || misordered) && !r.first_bad) r.first_bad = index;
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
