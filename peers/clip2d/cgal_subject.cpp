// CGAL's 2D regularized Boolean set operations with the Epick kernel (exact predicates,
// inexact double constructions) as a clip2d subject (docs/peers.md): CGAL::intersection of
// the subject and the boundary polygons into polygons with holes.
//
// CGAL's Booleans take simple polygons only; a subject that is not (Polygon_2::is_simple,
// exact under Epick's predicates) is refused with bad_argument, which the judge accepts
// exactly when the subject is not simple. Both polygons are turned counterclockwise as
// CGAL requires; the result's outer boundaries are oriented like the subject.
#include <algorithm>
#include <iterator>
#include <string>
#include <vector>

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_with_holes_2.h>
#include <CGAL/version.h>

#include "../peer_io.hpp"

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Polygon = CGAL::Polygon_2<K>;
using PolygonWithHoles = CGAL::Polygon_with_holes_2<K>;

Polygon polygon(const peers::Ring& ring) {
  Polygon p;
  for (const auto& q : ring) p.push_back(K::Point_2(q[0], q[1]));
  return p;
}

peers::json clip(const peers::json& request) {
  const auto r = peers::clip2d_request(request);
  Polygon subject = polygon(r.subject), window = polygon(r.boundary);
  if (!subject.is_simple()) throw peers::Refusal("bad_argument", "subject is not a simple polygon");
  if (!window.is_simple()) throw peers::Refusal("bad_argument", "boundary is not a simple polygon");
  const bool ccw = subject.is_counterclockwise_oriented();
  if (!ccw) subject.reverse_orientation();
  if (window.is_clockwise_oriented()) window.reverse_orientation();
  std::vector<PolygonWithHoles> out;
  CGAL::intersection(subject, window, std::back_inserter(out));
  std::vector<peers::Ring> rings;
  for (const auto& p : out) {
    peers::Ring ring;
    for (const auto& q : p.outer_boundary()) ring.push_back({CGAL::to_double(q.x()), CGAL::to_double(q.y())});
    if (!ccw) std::reverse(ring.begin(), ring.end());
    rings.push_back(std::move(ring));
  }
  return peers::clip2d_answer(rings);
}

}  // namespace

int main(int argc, char** argv) {
  if (peers::version_only(argc, argv, std::string("CGAL ") + CGAL_VERSION_STR + " (Epick)")) return 0;
  return peers::serve(clip);
}
