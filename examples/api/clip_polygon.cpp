// docs/api.md, "Clip a polygon exactly": Sutherland–Hodgman against a convex boundary under
// the exact kernel, the same body under double, and what double's rounded cut points do.
#include <sightline/geom/clip/sutherland_hodgman.hpp>
#include <sightline/geom/kernel/kernels.hpp>

#include <cstdio>
#include <vector>

int main() {
  using namespace sightline;
  // A subject triangle and a boundary triangle whose edges cut it at points that are not
  // doubles (the boundary's edges have slopes like 0.7/0.3).
  const std::vector<Point2<double>> subject = {{0.1, 0.1}, {0.9, 0.2}, {0.3, 0.8}};
  const std::vector<Point2<double>> boundary = {{0.0, 0.3}, {0.7, 0.0}, {0.6, 0.7}};

  // Exact: cut points are rationals, every output vertex lies in the closed boundary.
  const ExactKernel exact;
  std::vector<Point2<mpq_class>> subject_q, boundary_q;
  for (const auto& p : subject) subject_q.push_back({mpq_class(p.x), mpq_class(p.y)});
  for (const auto& p : boundary) boundary_q.push_back({mpq_class(p.x), mpq_class(p.y)});
  const auto clipped = clip2d(exact, make_clip_polygon(exact, subject_q), boundary_q);

  // Double: the same body, rounded cut points, judged by the exact predicate.
  const DoubleKernel dbl;
  const auto clipped_d = clip2d(dbl, make_clip_polygon(dbl, subject), boundary);

  auto outside = [&](const Point2<mpq_class>& p) {  // strictly outside the ccw boundary?
    for (std::size_t e = 0; e < boundary_q.size(); ++e)
      if (exact.orient2d(boundary_q[e], boundary_q[(e + 1) % boundary_q.size()], p) == Sign::negative) return true;
    return false;
  };
  int exact_outside = 0, double_outside = 0;
  for (const auto& v : clipped) exact_outside += outside(v.point);
  for (const auto& v : clipped_d) double_outside += outside({mpq_class(v.point.x), mpq_class(v.point.y)});
  std::printf("exact: %zu vertices, %d outside the boundary; double: %zu vertices, %d outside (by exact test)\n",
              clipped.size(), exact_outside, clipped_d.size(), double_outside);
  return clipped.size() >= 3 && exact_outside == 0 ? 0 : 1;
}
