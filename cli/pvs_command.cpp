// sightline pvs: the sectors and portals of an indoor scene in the chosen kernel, the
// conservative PVS of a source (every kept portal sequence recorded by the visitor of
// geom/portal/pvs.hpp), and the top view. The picture is drawn in double from the kernel's
// polygons projected onto the floor plane (a drawing, not a decision); its hulls and
// clips decide with the filtered kernel's exact predicates, so they do not fold over.
#include "pvs_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include <sightline/fuzz/engine/kernel_spec.hpp>
#include <sightline/fuzz/engine/with_kernel.hpp>
#include <sightline/geom/clip/sutherland_hodgman.hpp>
#include <sightline/geom/kernel/filtered_kernel.hpp>
#include <sightline/geom/portal/pvs.hpp>
#include <sightline/predicates/error.hpp>

#include "indoor_input.hpp"

namespace sightline {
namespace {

using P2 = Point2<double>;
using Ring = std::vector<P2>;

// The convex hull, counter-clockwise, without collinear vertices (Andrew's monotone chain);
// one or two points when the points are collinear.
Ring hull(Ring pts) {
  const FilteredKernel k;
  std::sort(pts.begin(), pts.end(), [](const P2& a, const P2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  pts.erase(std::unique(pts.begin(), pts.end(), [](const P2& a, const P2& b) { return a.x == b.x && a.y == b.y; }), pts.end());
  if (pts.size() < 3) return pts;
  Ring h(2 * pts.size());
  std::size_t n = 0;
  for (const P2& p : pts) {  // the lower chain
    while (n >= 2 && k.orient2d(h[n - 2], h[n - 1], p) != Sign::positive) --n;
    h[n++] = p;
  }
  const std::size_t lower = n + 1;
  for (std::size_t i = pts.size() - 1; i-- > 0;) {  // the upper chain, back to the first point
    while (n >= lower && k.orient2d(h[n - 2], h[n - 1], pts[i]) != Sign::positive) --n;
    h[n++] = pts[i];
  }
  --n;  // the first point again
  h.resize(n);
  return h;
}

// `subject` clipped to the convex `boundary` (three or more vertices, counter-clockwise).
Ring clip(const Ring& subject, const Ring& boundary) {
  if (boundary.size() < 3 || subject.size() < 3) return subject;
  const FilteredKernel k;
  ClipPolygon2Of<FilteredKernel> poly;
  for (const P2& p : subject) poly.push_back({p, {}});
  Ring out;
  for (const auto& v : clip2d(k, poly, boundary)) out.push_back(v.point);
  return out;
}

struct Frustum {
  std::vector<std::size_t> portals, sectors;
  Ring source, target;  // the clipped first and last portals, projected
};

// What the command prints and draws, in double, from any kernel.
struct PvsView {
  std::size_t walls = 0;
  std::vector<Ring> sectors, wall_rings, portal_rings;
  std::vector<std::array<double, 6>> sector_boxes;  // x0, x1, y0, y1, z0, z1
  std::vector<std::pair<std::size_t, std::size_t>> portal_sides;
  std::vector<std::size_t> sources;
  std::vector<bool> in_pvs;
  std::vector<Frustum> frusta;
  std::size_t sequences = 0, kept = 0, depth = 0, refuted = 0;  // refuted: by the stabbing-line test
  std::vector<std::vector<std::size_t>> every;  // per sector, its set (no source given)
};

template <class K>
Ring flat(const K& k, const Polygon3<typename K::FT>& poly) {
  Ring r;
  for (const auto& p : poly) r.push_back({k.to_double(p.x), k.to_double(p.y)});
  return r;
}

template <class K>
PvsView compute(const K& k, const IndoorInput& in, const PvsCommandOptions& o) {
  const Sectors<K> s = indoor_sectors(k, in);
  PvsOptions options;
  options.stabbing_lines = o.stabbing_lines;
  PvsView v;
  v.walls = s.walls().polygons.size();
  for (const auto& sec : s.sectors()) {
    Ring pts;
    std::array<double, 6> box{INFINITY, -INFINITY, INFINITY, -INFINITY, INFINITY, -INFINITY};
    for (const auto& f : sec.faces)
      for (const auto& p : f.polygon) {
        const double c[3] = {k.to_double(p.x), k.to_double(p.y), k.to_double(p.z)};
        for (int a = 0; a < 3; ++a) box[2 * a] = std::min(box[2 * a], c[a]), box[2 * a + 1] = std::max(box[2 * a + 1], c[a]);
        pts.push_back({c[0], c[1]});
      }
    v.sectors.push_back(hull(std::move(pts)));
    v.sector_boxes.push_back(box);
  }
  for (const auto& w : s.walls().polygons) v.wall_rings.push_back(flat(k, w));
  for (const auto& p : s.portals()) v.portal_rings.push_back(flat(k, p.polygon)), v.portal_sides.push_back({p.back, p.front});
  if (o.sector) {
    if (*o.sector < 0 || std::size_t(*o.sector) >= s.sectors().size())
      throw Error(ErrorCode::bad_argument, "--sector " + std::to_string(*o.sector) + ": no such sector (" + std::to_string(s.sectors().size()) +
                                               " sectors, numbered from 0)");
    v.sources = {std::size_t(*o.sector)};
  } else if (o.from) {
    const auto& f = *o.from;
    v.sources = s.sectors_containing({k.number(f[0]), k.number(f[1]), k.number(f[2])});
    if (v.sources.empty()) throw Error(ErrorCode::bad_argument, "--from: the point is outside every sector (outside the bounds)");
  }
  if (v.sources.empty()) {
    for (std::size_t src = 0; src < s.sectors().size(); ++src) {
      const PvsResult r = potentially_visible_sectors(k, s, src, options);
      v.sequences += r.sequences, v.depth = std::max(v.depth, r.depth), v.refuted += r.stabbing_rejected;
      v.every.emplace_back();
      for (std::size_t i = 0; i < r.visible.size(); ++i)
        if (r.visible[i]) v.every.back().push_back(i);
    }
    return v;
  }
  v.in_pvs.assign(s.sectors().size(), false);
  for (std::size_t src : v.sources) {
    const PvsResult r = potentially_visible_sectors(k, s, src, options, [&](const KeptSequence<typename K::FT>& q) {
      ++v.kept;
      if (q.portals.size() >= 2) v.frusta.push_back({q.portals, q.sectors, flat(k, q.source), flat(k, q.target)});
    });
    v.sequences += r.sequences, v.depth = std::max(v.depth, r.depth), v.refuted += r.stabbing_rejected;
    for (std::size_t i = 0; i < r.visible.size(); ++i) v.in_pvs[i] = v.in_pvs[i] || r.visible[i];
  }
  return v;
}

std::string list(const std::vector<std::size_t>& xs) {
  std::string s;
  for (std::size_t x : xs) s += (s.empty() ? "" : " ") + std::to_string(x);
  return s;
}

std::string number(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", x);
  return b;
}

// The frustum of a kept sequence on the top view: the lines through the clipped source and
// target, between them (their hull) and beyond the target (the hull of the target and far
// points on the lines from the source's vertices through the target's), the latter clipped
// to the sector the sequence ends in.
std::vector<Ring> frustum_rings(const Frustum& f, const Ring& last_sector, double reach) {
  Ring both = f.source, beyond = f.target;
  both.insert(both.end(), f.target.begin(), f.target.end());
  for (const P2& a : f.source)
    for (const P2& b : f.target) {
      const double dx = b.x - a.x, dy = b.y - a.y, len = std::hypot(dx, dy);
      if (len > 0) beyond.push_back({b.x + dx * reach / len, b.y + dy * reach / len});
    }
  return {hull(both), clip(hull(beyond), last_sector)};
}

std::string svg(const PvsView& v, const IndoorInput& in, const PvsCommandOptions& o) {
  const double x0 = in.bounds[0][0].get_d(), x1 = in.bounds[1][0].get_d(), y0 = in.bounds[0][1].get_d(), y1 = in.bounds[1][1].get_d();
  const double margin = 16, scale = std::min((o.width - 2 * margin) / (x1 - x0), (o.height - 2 * margin) / (y1 - y0));
  auto path = [&](const std::vector<Ring>& rings) {
    std::string d;
    char b[64];
    for (const Ring& r : rings) {
      if (r.empty()) continue;
      for (std::size_t i = 0; i < r.size(); ++i) {
        std::snprintf(b, sizeof b, "%s%.2f %.2f", i == 0 ? (d.empty() ? "M" : " M") : " L", margin + (r[i].x - x0) * scale, o.height - margin - (r[i].y - y0) * scale);
        d += b;
      }
      d += " Z";
    }
    return d;
  };
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << o.width << "\" height=\"" << o.height
      << "\" viewBox=\"0 0 " << o.width << " " << o.height << "\">\n";
  out << "<!-- sightline pvs " << o.scene << ": top view (x right, y up) of " << v.sectors.size() << " sectors; sources " << list(v.sources)
      << "; each kept portal sequence of two or more portals as its frustum -->\n";
  out << "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n<g id=\"sectors\" stroke=\"none\">\n";
  std::set<std::size_t> sources(v.sources.begin(), v.sources.end());
  for (std::size_t i = 0; i < v.sectors.size(); ++i) {
    const char* state = sources.count(i) ? "source" : v.in_pvs[i] ? "in" : "out";
    const char* fill = sources.count(i) ? "#9ec5e8" : v.in_pvs[i] ? "#d8ecd0" : "#d9d9d9";
    out << "<path class=\"sector\" data-sector=\"" << i << "\" data-pvs=\"" << state << "\" fill=\"" << fill << "\" d=\"" << path({v.sectors[i]}) << "\"/>\n";
  }
  const double reach = 2 * std::hypot(x1 - x0, y1 - y0);
  out << "</g>\n<g id=\"frusta\" fill=\"#e8a317\" fill-opacity=\"0.16\" stroke=\"#b07a0c\" stroke-width=\"0.5\">\n";
  for (const Frustum& f : v.frusta)
    out << "<path class=\"frustum\" data-portals=\"" << list(f.portals) << "\" data-sectors=\"" << list(f.sectors) << "\" d=\""
        << path(frustum_rings(f, v.sectors[f.sectors.back()], reach)) << "\"/>\n";
  out << "</g>\n<g id=\"walls\" fill=\"#1a1a1a\" stroke=\"#1a1a1a\" stroke-width=\"2\" stroke-linejoin=\"round\">\n";
  std::set<std::size_t> mirrors(in.scene.mirrors.begin(), in.scene.mirrors.end());
  for (std::size_t i = 0; i < v.wall_rings.size(); ++i)
    out << "<path class=\"wall\" data-wall=\"" << i << "\"" << (mirrors.count(i) ? " data-mirror=\"1\" stroke=\"#5b7fd6\"" : "") << " d=\""
        << path({v.wall_rings[i]}) << "\"/>\n";
  out << "</g>\n<g id=\"portals\" fill=\"none\" stroke=\"#2e9e44\" stroke-width=\"3\" stroke-linecap=\"round\">\n";
  for (std::size_t i = 0; i < v.portal_rings.size(); ++i)
    out << "<path class=\"portal\" data-portal=\"" << i << "\" data-sectors=\"" << v.portal_sides[i].first << " " << v.portal_sides[i].second
        << "\" d=\"" << path({v.portal_rings[i]}) << "\"/>\n";
  out << "</g>\n";
  if (o.from) {
    char b[160];
    std::snprintf(b, sizeof b, "<circle class=\"viewer\" cx=\"%.2f\" cy=\"%.2f\" r=\"4\" fill=\"#c0392b\"/>\n", margin + ((*o.from)[0] - x0) * scale,
                  o.height - margin - ((*o.from)[1] - y0) * scale);
    out << b;
  }
  out << "</svg>\n";
  return out.str();
}

}  // namespace

std::string refuted(const PvsView& v, const PvsCommandOptions& o) {
  return o.stabbing_lines ? "; " + std::to_string(v.refuted) + " sequences kept by the clips refuted by the stabbing-line test" : std::string();
}

int run_pvs_command(const PvsCommandOptions& o, std::ostream& text) {
  if (o.from && o.sector) throw Error(ErrorCode::bad_argument, "give --from or --sector, not both");
  if (!o.out.empty()) {
    if (!o.from && !o.sector) throw Error(ErrorCode::bad_argument, "-o draws the frusta from one source: give --from X,Y,Z or --sector N");
    std::string ext = std::filesystem::path(o.out).extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext != ".svg") throw Error(ErrorCode::bad_argument, "-o \"" + o.out + "\": the top view is an SVG file (.svg)");
  }
  const KernelSpec spec = parse_kernel(o.kernel);
  const IndoorInput in = read_indoor_input(o.scene);
  const PvsView v = with_kernel(spec, [&](const auto& k) { return compute(k, in, o); });
  const std::size_t n = v.sectors.size();
  text << "sightline pvs: " << o.scene << ": " << v.walls << " walls";
  if (!in.scene.mirrors.empty()) text << " (" << in.scene.mirrors.size() << " mirrors, taken as walls)";
  if (!in.scene.details.polygons.empty()) text << ", " << in.scene.details.polygons.size() << " detail faces (not part of the sectors)";
  text << ", " << n << " sectors, " << v.portal_rings.size() << " portals; kernel " << spec.name() << "\n";
  if (v.sources.empty()) {
    std::size_t pairs = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const auto& b = v.sector_boxes[i];
      text << "sector " << i << " [" << number(b[0]) << ", " << number(b[1]) << "] x [" << number(b[2]) << ", " << number(b[3]) << "] x [" << number(b[4])
           << ", " << number(b[5]) << "]: " << v.every[i].size() << " of " << n << ": " << list(v.every[i]) << "\n";
      pairs += v.every[i].size();
    }
    text << "every sector: " << pairs << " of " << n * n << " (source, sector) pairs potentially visible; " << v.sequences
         << " portal sequences tried, the longest kept " << v.depth << " portals" << refuted(v, o) << "\n";
    return 0;
  }
  std::vector<std::size_t> set;
  for (std::size_t i = 0; i < n; ++i)
    if (v.in_pvs[i]) set.push_back(i);
  if (o.from) text << "from " << number((*o.from)[0]) << "," << number((*o.from)[1]) << "," << number((*o.from)[2]) << ": ";
  text << "source sector" << (v.sources.size() > 1 ? "s " : " ") << list(v.sources) << "\n";
  text << "pvs: " << list(set) << "\n";
  text << set.size() << " of " << n << " sectors potentially visible; " << v.sequences << " portal sequences tried, " << v.kept
       << " kept, the longest " << v.depth << " portals" << refuted(v, o) << "\n";
  if (!o.out.empty()) {
    std::ofstream f(o.out, std::ios::binary);
    f << svg(v, in, o);
    if (!f) throw Error(ErrorCode::io_error, "cannot write \"" + o.out + "\"");
    text << "top view -> " << o.out << ": " << n << " sectors, " << v.wall_rings.size() << " walls, " << v.portal_rings.size() << " portals, "
         << v.frusta.size() << " frusta\n";
  }
  return 0;
}

}  // namespace sightline
