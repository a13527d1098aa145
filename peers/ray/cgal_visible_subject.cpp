// CGAL's segment-triangle tests with the Epick kernel as a `visible` subject (docs/peers.md):
// V(p, q) is false when CGAL::do_intersect(Segment_3(p, q), Triangle_3) holds for some
// triangle of the scene, unless that triangle meets the segment only at an end (the op's
// segment is open), which CGAL::intersection tells: its result is then a single point equal
// to p or q. Epick's predicates are exact; the intersection's point is a double construction.
// Only bump policy "none" is answered (the other policies move the ends before the test).
#include <string>
#include <vector>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>
#include <CGAL/version.h>

#include "../peer_io.hpp"

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using peers::json;
using peers::Refusal;

K::Point_3 cgal_point(const json& p, const char* what) {
  const auto q = peers::point<3>(p, what);
  return {q[0], q[1], q[2]};
}

json visible(const json& r) {
  const auto op = r.find("op");
  if (op == r.end() || *op != "visible") throw Refusal("unknown_op", "this peer answers visible only");
  for (const auto& [key, value] : r.items())
    if (key != "op" && key != "scene" && key != "p" && key != "q" && key != "bump") throw Refusal("bad_argument", "unknown key \"" + key + "\"");
  if (const auto b = r.find("bump"); b != r.end() && (!b->is_object() || b->value("policy", "none") != "none" || b->size() > 1))
    throw Refusal("bad_argument", "bump: this peer answers policy \"none\" only");
  if (!r.contains("p") || !r.contains("q")) throw Refusal("bad_argument", "p and q are required");
  const K::Point_3 p = cgal_point(r["p"], "p"), q = cgal_point(r["q"], "q");
  if (p == q) throw Refusal("degenerate", "p = q");
  const auto s = r.find("scene");
  if (s == r.end() || !s->is_object()) throw Refusal("bad_argument", "scene: expected an object");
  std::vector<K::Triangle_3> triangles;
  for (const auto& [key, polys] : s->items()) {
    if (key != "triangles" && key != "polygons") throw Refusal("bad_argument", "scene: unknown key \"" + key + "\"");
    for (const auto& poly : polys) {
      if (!poly.is_array() || poly.size() < 3) throw Refusal("wrong_arity", "scene: a polygon needs at least three points");
      const K::Point_3 a = cgal_point(poly[0], "scene");
      for (std::size_t i = 1; i + 1 < poly.size(); ++i) triangles.emplace_back(a, cgal_point(poly[i], "scene"), cgal_point(poly[i + 1], "scene"));
    }
  }
  const K::Segment_3 segment(p, q);
  for (const auto& t : triangles) {
    if (t.is_degenerate() || !CGAL::do_intersect(segment, t)) continue;
    const auto x = CGAL::intersection(segment, t);
    const K::Point_3* at = x ? boost::get<K::Point_3>(&*x) : nullptr;  // CGAL 5.5 returns a boost::variant
    if (at && (*at == p || *at == q)) continue;  // only an end of the segment touches it
    return {{"ok", true}, {"visible", false}};
  }
  return {{"ok", true}, {"visible", true}};
}

}  // namespace

int main(int argc, char** argv) {
  if (peers::version_only(argc, argv, std::string("CGAL ") + CGAL_VERSION_STR + " (Epick)")) return 0;
  return peers::serve(visible);
}
