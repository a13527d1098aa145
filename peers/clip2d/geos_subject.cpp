// GEOS (the C API, reentrant _r functions) as a clip2d subject (docs/peers.md): the subject
// polygon intersected with the boundary polygon by GEOSIntersection_r, in double.
//
// GEOS's overlay is defined on valid polygons; a subject that is not (a self-intersecting
// ring, by GEOSisValid_r) is refused with bad_argument, which the judge accepts exactly when
// the subject is not simple. The result's polygons (lines and points have no area) are
// oriented like the subject (GEOSCoordSeq_isCCW_r) and joined as clip2d answers them.
#include <algorithm>
#include <memory>
#include <string>

#include <geos_c.h>

#include "../peer_io.hpp"

namespace {

GEOSContextHandle_t ctx = nullptr;

struct GeomDeleter {
  void operator()(GEOSGeometry* g) const { GEOSGeom_destroy_r(ctx, g); }
};
using Geom = std::unique_ptr<GEOSGeometry, GeomDeleter>;

Geom polygon(const peers::Ring& ring) {
  GEOSCoordSequence* seq = GEOSCoordSeq_create_r(ctx, static_cast<unsigned>(ring.size() + 1), 2);
  for (unsigned i = 0; i <= ring.size(); ++i) {
    const auto& p = ring[i % ring.size()];
    GEOSCoordSeq_setXY_r(ctx, seq, i, p[0], p[1]);
  }
  GEOSGeometry* shell = GEOSGeom_createLinearRing_r(ctx, seq);
  if (!shell) throw peers::Refusal("bad_argument", "GEOS refuses the ring");
  return Geom(GEOSGeom_createPolygon_r(ctx, shell, nullptr, 0));
}

bool counterclockwise(const GEOSGeometry* ring) {
  char ccw = 0;
  GEOSCoordSeq_isCCW_r(ctx, GEOSGeom_getCoordSeq_r(ctx, ring), &ccw);
  return ccw == 1;
}

// The exterior ring of one result polygon, open, oriented counterclockwise when `ccw`.
peers::Ring ring_of(const GEOSGeometry* poly, bool ccw) {
  const GEOSGeometry* shell = GEOSGetExteriorRing_r(ctx, poly);
  const GEOSCoordSequence* seq = GEOSGeom_getCoordSeq_r(ctx, shell);
  unsigned n = 0;
  GEOSCoordSeq_getSize_r(ctx, seq, &n);
  peers::Ring r;
  for (unsigned i = 0; i + 1 < n; ++i) {  // the last point repeats the first
    double x = 0, y = 0;
    GEOSCoordSeq_getXY_r(ctx, seq, i, &x, &y);
    r.push_back({x, y});
  }
  if (counterclockwise(shell) != ccw) std::reverse(r.begin(), r.end());
  return r;
}

void collect(const GEOSGeometry* g, bool ccw, std::vector<peers::Ring>& rings) {
  const int type = GEOSGeomTypeId_r(ctx, g);
  if (type == GEOS_POLYGON) {
    if (!GEOSisEmpty_r(ctx, g)) rings.push_back(ring_of(g, ccw));
  } else if (type == GEOS_MULTIPOLYGON || type == GEOS_GEOMETRYCOLLECTION) {
    for (int i = 0, n = GEOSGetNumGeometries_r(ctx, g); i < n; ++i) collect(GEOSGetGeometryN_r(ctx, g, i), ccw, rings);
  }
}

peers::json clip(const peers::json& request) {
  const auto r = peers::clip2d_request(request);
  const Geom subject = polygon(r.subject), window = polygon(r.boundary);
  if (GEOSisValid_r(ctx, subject.get()) != 1) {
    char* reason = GEOSisValidReason_r(ctx, subject.get());
    const std::string why = reason ? reason : "invalid";
    GEOSFree_r(ctx, reason);
    throw peers::Refusal("bad_argument", "subject is not a valid polygon: " + why);
  }
  const bool ccw = counterclockwise(GEOSGetExteriorRing_r(ctx, subject.get()));
  const Geom out(GEOSIntersection_r(ctx, subject.get(), window.get()));
  if (!out) throw peers::Refusal("internal", "GEOSIntersection_r failed");
  std::vector<peers::Ring> rings;
  collect(out.get(), ccw, rings);
  return peers::clip2d_answer(rings);
}

}  // namespace

int main(int argc, char** argv) {
  if (peers::version_only(argc, argv, std::string("GEOS ") + GEOSversion())) return 0;
  ctx = GEOS_init_r();
  GEOSContext_setErrorMessageHandler_r(ctx, [](const char* message, void*) { std::fprintf(stderr, "geos: %s\n", message); }, nullptr);
  const int rc = peers::serve(clip);
  GEOS_finish_r(ctx);
  return rc;
}
