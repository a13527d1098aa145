// Clipper 1 (Angus Johnson's polyclipping 6.4) as a clip2d subject (docs/peers.md).
//
// Clipper works on integers, and its users scale their coordinates: this peer scales each
// request by one power of two, 2^k with the largest |coordinate| in [2^51, 2^52) (so the
// grid step is the ulp of the largest coordinate, scaling and unscaling are exact, and
// Clipper's 128-bit range holds every product), rounds to the nearest integer, clips, and
// divides the result by 2^k.
//
// Clipper accepts self-intersecting paths and fills them by a fill rule; the peers are
// judged on simple subjects (docs/peers.md), so this one refuses a subject that is not
// simple by Clipper's own integer test: its strictly simple union, collinear vertices kept,
// is one ring with as many vertices as the subject and the same area. The result rings are
// oriented like the subject (Clipper's Orientation) and joined as clip2d answers them.
#include <algorithm>
#include <cmath>
#include <string>

#include <clipper.hpp>

#include "../peer_io.hpp"

namespace {

using namespace ClipperLib;

Path to_path(const peers::Ring& ring, int k) {
  Path p;
  for (const auto& q : ring) p.push_back(IntPoint(static_cast<cInt>(std::llround(std::ldexp(q[0], k))), static_cast<cInt>(std::llround(std::ldexp(q[1], k)))));
  return p;
}

peers::json clip(const peers::json& request) {
  const auto r = peers::clip2d_request(request);
  int e = -1074;  // the largest binary exponent among the coordinates
  for (const auto* ring : {&r.subject, &r.boundary})
    for (const auto& q : *ring)
      for (const double v : q)
        if (v != 0) e = std::max(e, std::ilogb(v));
  const int k = 51 - e;  // the largest |coordinate| * 2^k is in [2^51, 2^52)
  Path subject = to_path(r.subject, k);
  const Path window = to_path(r.boundary, k);
  subject.erase(std::unique(subject.begin(), subject.end()), subject.end());
  while (subject.size() > 1 && subject.front() == subject.back()) subject.pop_back();
  {
    Clipper self(ioStrictlySimple | ioPreserveCollinear);
    self.AddPath(subject, ptSubject, true);
    Paths simple;
    self.Execute(ctUnion, simple, pftNonZero, pftNonZero);
    if (simple.size() != 1 || simple[0].size() != subject.size() || std::fabs(Area(simple[0])) != std::fabs(Area(subject)))
      throw peers::Refusal("bad_argument", "subject is not a simple polygon (its strictly simple union differs)");
  }
  const bool ccw = Orientation(subject);
  Clipper c;
  c.AddPath(subject, ptSubject, true);
  c.AddPath(window, ptClip, true);
  Paths out;
  if (!c.Execute(ctIntersection, out, pftNonZero, pftNonZero)) throw peers::Refusal("internal", "Clipper::Execute failed");
  std::vector<peers::Ring> rings;
  for (auto& path : out) {
    if (Orientation(path) != ccw) ReversePath(path);
    peers::Ring ring;
    for (const auto& q : path) ring.push_back({std::ldexp(static_cast<double>(q.X), -k), std::ldexp(static_cast<double>(q.Y), -k)});
    rings.push_back(std::move(ring));
  }
  return peers::clip2d_answer(rings);
}

}  // namespace

int main(int argc, char** argv) {
  if (peers::version_only(argc, argv, std::string("Clipper ") + CLIPPER_VERSION)) return 0;
  return peers::serve(clip);
}
