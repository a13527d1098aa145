#include "portal_picture.hpp"

#include <sightline/fuzz/engine/with_kernel.hpp>
#include <sightline/fuzz/engine/limits.hpp>
#include <sightline/geom/portal/portal_render.hpp>

#include <algorithm>
#include <optional>

namespace sightline {

namespace {

template <class K>
PortalPicture picture(const K& k, const IndoorInput& in, const raster_camera::Frame& f, const mpq_class& near_, ClipRegion region) {
  using FT = typename K::FT;
  const Sectors<K> s = indoor_sectors(k, in);
  io::Converter<K> conv{k};
  auto p = [&](const std::array<double, 3>& a) { return Point3<FT>{k.number(a[0]), k.number(a[1]), k.number(a[2])}; };
  auto v = [&](const std::array<double, 3>& a) { return Vector3<FT>{k.number(a[0]), k.number(a[1]), k.number(a[2])}; };
  const PortalCamera<FT> cam{p(f.eye), v(f.right), v(f.up), v(f.forward), k.number(f.tan_x), k.number(f.tan_y), conv(near_)};
  PortalRenderOptions o;
  o.region = region, o.max_visits = limits::portal_visits;
  o.mirrors.assign(in.scene.walls.polygons.size(), false);
  for (std::size_t m : in.scene.mirrors) o.mirrors[m] = true;
  std::optional<SectorDetails<K>> details;
  if (!in.scene.details.polygons.empty()) details.emplace(k, s, io::to_kernel(conv, in.scene.details));
  const PortalRenderResult<FT> r = portal_render(k, s, cam, o, details ? &*details : nullptr);
  PortalPicture out;
  out.sectors = s.sectors().size(), out.portals = s.portals().size(), out.visits = r.visits.size(), out.depth = r.depth;
  for (const auto& d : r.drawn) {
    PortalPiece piece{d.sector, d.face, {}, d.detail, d.mirrors.size(), d.visit};
    for (const auto& q : d.polygon)
      piece.pixels.push_back({f.width * (1 + k.to_double(q.point.x) / f.tan_x) / 2, f.height * (1 - k.to_double(q.point.y) / f.tan_y) / 2});
    out.pieces.push_back(std::move(piece));
  }
  // Walls in visit order (a mirror's glass before the world reflected in it), then details,
  // deepest visit first: a detail may overlap what later visits draw through the portals
  // and mirrors of its sector, and lies nearer than all of it.
  std::stable_sort(out.pieces.begin(), out.pieces.end(), [](const PortalPiece& a, const PortalPiece& b) {
    if (a.detail != b.detail) return !a.detail;
    return a.detail && a.visit > b.visit;
  });
  return out;
}

}  // namespace

PortalPicture portal_picture(const IndoorInput& in, const raster_camera::Frame& frame, const mpq_class& near_, bool rectangle,
                             const KernelSpec& kernel) {
  const ClipRegion region = rectangle ? ClipRegion::rectangle : ClipRegion::polygon;
  return with_kernel(kernel, [&](const auto& k) { return picture(k, in, frame, near_, region); });
}

}  // namespace sightline
