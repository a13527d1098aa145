// Boost.Geometry's intersection as a clip2d subject (docs/peers.md): the subject polygon
// intersected with the boundary polygon, in double, into a multi_polygon.
//
// Boost.Geometry's overlay is defined on valid polygons; a subject that is not
// (bg::is_valid, after bg::correct has fixed its orientation) is refused with bad_argument,
// which the judge accepts exactly when the subject is not simple. The result rings are
// oriented like the subject (the sign of bg::area) and joined as clip2d answers them.
#include <algorithm>
#include <string>

#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#include <boost/geometry/geometries/multi_polygon.hpp>
#include <boost/version.hpp>

#include "../peer_io.hpp"

namespace {

namespace bg = boost::geometry;
using Point = bg::model::d2::point_xy<double>;
using Polygon = bg::model::polygon<Point, false, false>;  // counterclockwise, open rings
using MultiPolygon = bg::model::multi_polygon<Polygon>;

Polygon polygon(const peers::Ring& ring) {
  Polygon p;
  for (const auto& q : ring) p.outer().push_back(Point(q[0], q[1]));
  return p;
}

peers::json clip(const peers::json& request) {
  const auto r = peers::clip2d_request(request);
  Polygon subject = polygon(r.subject), window = polygon(r.boundary);
  const bool ccw = bg::area(subject) > 0;  // positive for a counterclockwise ring of this type
  bg::correct(subject);
  bg::correct(window);
  std::string why;
  if (!bg::is_valid(subject, why)) throw peers::Refusal("bad_argument", "subject is not a valid polygon: " + why);
  MultiPolygon out;
  bg::intersection(subject, window, out);
  std::vector<peers::Ring> rings;
  for (const auto& p : out) {
    peers::Ring ring;
    for (const auto& q : p.outer()) ring.push_back({q.x(), q.y()});
    if (!ccw) std::reverse(ring.begin(), ring.end());  // result rings are counterclockwise
    rings.push_back(std::move(ring));
  }
  return peers::clip2d_answer(rings);
}

}  // namespace

int main(int argc, char** argv) {
  std::string version = BOOST_LIB_VERSION;
  std::replace(version.begin(), version.end(), '_', '.');
  if (peers::version_only(argc, argv, "Boost.Geometry " + version)) return 0;
  return peers::serve(clip);
}
