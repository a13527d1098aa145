// The constrained Delaunay triangulation of a simple polygon (fuzz/engine/faces.hpp), with
// CGAL's exact predicates on the double coordinates: no construction decides anything, and
// constraints that would need a new vertex are refused (No_constraint_intersection_tag).
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <cstdlib>
#include <deque>

#include <sightline/fuzz/engine/faces.hpp>

namespace sightline::io {

namespace {
using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::size_t, Epick>;
using Fbi = CGAL::Triangulation_face_base_with_info_2<int, Epick>;  // nesting level, -1 unknown
using Fb = CGAL::Constrained_triangulation_face_base_2<Epick, Fbi>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<Epick, Tds, CGAL::No_constraint_intersection_tag>;
}  // namespace

std::vector<std::array<std::size_t, 3>> triangulate_simple_polygon(const std::vector<std::array<double, 2>>& boundary) {
  const std::size_t n = boundary.size();
  if (n < 3) throw Error(ErrorCode::degenerate, "polygon: fewer than three vertices");
  CDT cdt;
  std::vector<CDT::Vertex_handle> vh(n);
  for (std::size_t i = 0; i < n; ++i) {
    vh[i] = cdt.insert(Epick::Point_2(boundary[i][0], boundary[i][1]));
    if (cdt.number_of_vertices() != i + 1)
      throw Error(ErrorCode::bad_argument, "polygon: vertex " + std::to_string(i) + " repeats vertex " + std::to_string(vh[i]->info()));
    vh[i]->info() = i;
  }
  try {
    for (std::size_t i = 0; i < n; ++i) cdt.insert_constraint(vh[i], vh[(i + 1) % n]);
  } catch (const CDT::Intersection_of_constraints_exception&) {
    throw Error(ErrorCode::bad_argument, "polygon: its boundary crosses or touches itself");
  }
  if (cdt.number_of_vertices() != n) throw Error(ErrorCode::bad_argument, "polygon: its boundary crosses or touches itself");
  // Nesting levels by flood fill across constrained edges (CGAL's mark_domains): a simple
  // polygon's inside is level 1.
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info() = -1;
  std::deque<CDT::Face_handle> border{cdt.infinite_face()};
  cdt.infinite_face()->info() = 0;
  std::deque<CDT::Face_handle> queue;
  while (!border.empty()) {
    const CDT::Face_handle start = border.front();
    border.pop_front();
    const int level = start->info();
    queue.push_back(start);
    while (!queue.empty()) {
      const CDT::Face_handle f = queue.front();
      queue.pop_front();
      for (int e = 0; e < 3; ++e) {
        const CDT::Face_handle g = f->neighbor(e);
        if (g->info() != -1) continue;
        if (cdt.is_constrained(CDT::Edge(f, e))) {
          g->info() = level + 1;
          border.push_back(g);
        } else {
          g->info() = level;
          queue.push_back(g);
        }
      }
    }
  }
  std::vector<std::array<std::size_t, 3>> out;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (f->info() != 1) {
      if (f->info() > 1) throw Error(ErrorCode::bad_argument, "polygon: its boundary crosses or touches itself");
      continue;
    }
    out.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
  }
  if (out.size() != n - 2) throw Error(ErrorCode::bad_argument, "polygon: its boundary crosses or touches itself");
  return out;
}

int dominant_normal_axis(const std::array<double, 3>& a, const std::array<double, 3>& b, const std::array<double, 3>& c) {
  mpq_class u[3], v[3];
  for (int i = 0; i < 3; ++i) u[i] = mpq_class(b[i]) - mpq_class(a[i]), v[i] = mpq_class(c[i]) - mpq_class(a[i]);
  const mpq_class n[3] = {abs(mpq_class(u[1] * v[2] - u[2] * v[1])), abs(mpq_class(u[2] * v[0] - u[0] * v[2])),
                          abs(mpq_class(u[0] * v[1] - u[1] * v[0]))};
  int axis = 2;
  if (n[0] > n[axis]) axis = 0;
  if (n[1] > n[axis]) axis = 1;
  return axis;
}

}  // namespace sightline::io
