// Sectors, portals and potentially visible sets as differential-oracle ops (docs/portals.md):
// `sectors` (counts and the adjacency graph, judged against the exact kernel's), `pvs`
// (the conservative PVS of the source sector, judged against an independent brute-force
// sampling of exact segments, fuzz/portal_oracle.hpp) and `portal_render` (the walls portal
// rendering draws, judged against the exact first hits of the pixel-centre rays). Cases are
// room grids (fuzz/indoor_scenes.hpp) stored by their parameters.
#include <sightline/fuzz/ops/portal_ops.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <set>
#include <string>

#include <sightline/fuzz/engine/json_io.hpp>
#include <sightline/fuzz/engine/limits.hpp>
#include <sightline/fuzz/engine/scene_io.hpp>
#include <sightline/fuzz/engine/spec_op.hpp>
#include <sightline/fuzz/engine/with_kernel.hpp>
#include <sightline/fuzz/indoor_scenes.hpp>
#include <sightline/fuzz/ops/raster_ops.hpp>
#include <sightline/fuzz/portal_oracle.hpp>
#include <sightline/fuzz/tags.hpp>
#include <sightline/geom/portal/portal_render.hpp>
#include <sightline/geom/portal/pvs.hpp>
#include <sightline/geom/portal/sectors.hpp>

using nlohmann::json;

namespace sightline {
namespace {

// --- Case layout -------------------------------------------------------------------------
// [0] nx, [1] ny, [2..4] room w, d, h, [5..100] openings (u0, u1, z0, z1) of up to 24 inner
// walls in gen::inner_walls order, [101..103] the viewer, [104..127] 8 target points.
constexpr std::size_t kMaxWalls = 24, kOpenings = 5, kViewer = 101, kTargets = 104, kTargetCount = 8, kSize = 128;
constexpr std::size_t kSamples = 3;  // oracle samples per pair of openings

struct CaseView {
  gen::RoomGrid grid;
  std::array<double, 3> viewer;
  std::array<std::array<double, 3>, kTargetCount> targets;
};

std::optional<CaseView> decode(const double* c) {
  CaseView v;
  for (std::size_t i = 0; i < kSize; ++i)
    if (!std::isfinite(c[i])) return std::nullopt;
  if (c[0] < 1 || c[0] > 24 || c[1] < 1 || c[1] > 24 || c[0] != std::floor(c[0]) || c[1] != std::floor(c[1])) return std::nullopt;
  v.grid.nx = int(c[0]), v.grid.ny = int(c[1]);
  v.grid.w = c[2], v.grid.d = c[3], v.grid.h = c[4];
  if (!(v.grid.w > 0 && v.grid.d > 0 && v.grid.h > 0) || gen::inner_walls(v.grid).size() > kMaxWalls) return std::nullopt;
  const auto walls = gen::inner_walls(v.grid);
  for (std::size_t i = 0; i < walls.size(); ++i) {
    const double* o = c + kOpenings + 4 * i;
    gen::Opening op{o[0], o[1], o[2], o[3]};
    if (op.present() && (op.u0 < 0 || op.u1 > walls[i].length || op.z0 < 0 || op.z1 > v.grid.h)) return std::nullopt;
    v.grid.openings.push_back(op);
  }
  for (int a = 0; a < 3; ++a) v.viewer[a] = c[kViewer + a];
  for (std::size_t t = 0; t < kTargetCount; ++t)
    for (int a = 0; a < 3; ++a) v.targets[t][a] = c[kTargets + 3 * t + a];
  return v;
}

// A float point strictly inside a random room (away from its walls by 1/8 of the room).
void room_point(Rng& rng, const gen::RoomGrid& g, double* out) {
  const int i = int(rng.uniform_int(0, g.nx - 1)), j = int(rng.uniform_int(0, g.ny - 1));
  out[0] = float((i + rng.uniform(0.125, 0.875)) * g.w);
  out[1] = float((j + rng.uniform(0.125, 0.875)) * g.d);
  out[2] = float(rng.uniform(0.125, 0.875) * g.h);
}

void encode(Rng& rng, const gen::RoomGrid& g, double* c) {
  std::fill(c, c + kSize, 0.0);
  c[0] = g.nx, c[1] = g.ny, c[2] = g.w, c[3] = g.d, c[4] = g.h;
  for (std::size_t i = 0; i < g.openings.size() && i < kMaxWalls; ++i) {
    const auto& o = g.openings[i];
    c[kOpenings + 4 * i] = o.u0, c[kOpenings + 4 * i + 1] = o.u1, c[kOpenings + 4 * i + 2] = o.z0, c[kOpenings + 4 * i + 3] = o.z1;
  }
  room_point(rng, g, c + kViewer);
  for (std::size_t t = 0; t < kTargetCount; ++t) room_point(rng, g, c + kTargets + 3 * t);
}

// The scene and box of a request, exact (the kernels convert them).
struct Input {
  io::SceneInput scene;
  std::array<std::vector<mpq_class>, 2> bounds;
};

// The grid's walls and box, or those of the grid turned (gen::turned_point).
gen::ScenePoints grid_walls(const gen::RoomGrid& g, bool turned) { return turned ? gen::turned_grid_walls(g) : gen::room_grid_walls(g); }
std::array<std::array<double, 3>, 2> grid_box(const gen::RoomGrid& g, bool turned) {
  return turned ? gen::turned_grid_box(g) : std::array<std::array<double, 3>, 2>{std::array<double, 3>{0, 0, 0}, {g.nx * g.w, g.ny * g.d, g.h}};
}

Input input_of(const gen::RoomGrid& g, bool turned = false) {
  Input in;
  for (const auto& poly : grid_walls(g, turned)) {
    std::vector<std::vector<mpq_class>> p;
    for (const auto& v : poly) p.push_back({mpq_class(v[0]), mpq_class(v[1]), mpq_class(v[2])});
    in.scene.polygons.push_back(std::move(p));
  }
  const auto box = grid_box(g, turned);
  in.bounds = {std::vector<mpq_class>{0, 0, 0}, std::vector<mpq_class>{mpq_class(box[1][0]), mpq_class(box[1][1]), mpq_class(box[1][2])}};
  return in;
}

// "scene" (walls) and "bounds" ([min, max], default: the scene's box).
Input parse_input(io::Args& req) {
  Input in;
  in.scene = io::parse_scene(req, "scene", limits::portal_walls);
  if (const json* b = req.optional_input("bounds")) {
    const auto pts = io::parse_points(*b, 2, 3, "bounds");
    in.bounds = {pts[0], pts[1]};
  } else {
    if (in.scene.polygons.empty()) throw Error(ErrorCode::bad_argument, "bounds: an empty scene has no box; give \"bounds\"");
    in.bounds = {in.scene.polygons[0][0], in.scene.polygons[0][0]};
    for (const auto& poly : in.scene.polygons)
      for (const auto& p : poly)
        for (int a = 0; a < 3; ++a) in.bounds[0][a] = std::min(in.bounds[0][a], p[a]), in.bounds[1][a] = std::max(in.bounds[1][a], p[a]);
  }
  return in;
}

template <class K>
Sectors<K> build(const K& k, const Input& in) {
  io::Converter<K> conv{k};
  const Box3<typename K::FT> box{conv.point3(in.bounds[0]), conv.point3(in.bounds[1])};
  return Sectors<K>(k, io::to_kernel(conv, in.scene), box);
}

// --- sectors -------------------------------------------------------------------------------

struct SectorsAnswer {
  std::size_t sectors = 0, portals = 0;
  std::set<std::pair<std::size_t, std::size_t>> adjacency;
  std::vector<std::size_t> faces;      // per sector
  std::vector<double> portal_areas;    // per portal, in double (a size, not a decision)
};

template <class K>
SectorsAnswer run_sectors(const K& k, const Input& in) {
  const Sectors<K> s = build(k, in);
  SectorsAnswer a;
  a.sectors = s.sectors().size(), a.portals = s.portals().size();
  for (const auto& sec : s.sectors()) a.faces.push_back(sec.faces.size());
  for (const auto& p : s.portals()) {
    a.adjacency.insert({std::min(p.back, p.front), std::max(p.back, p.front)});
    double n[3] = {0, 0, 0};
    for (std::size_t i = 0; i < p.polygon.size(); ++i) {
      const auto& u = p.polygon[i];
      const auto& v = p.polygon[(i + 1) % p.polygon.size()];
      const double ux = k.to_double(u.x), uy = k.to_double(u.y), uz = k.to_double(u.z);
      const double vx = k.to_double(v.x), vy = k.to_double(v.y), vz = k.to_double(v.z);
      n[0] += uy * vz - uz * vy, n[1] += uz * vx - ux * vz, n[2] += ux * vy - uy * vx;
    }
    a.portal_areas.push_back(0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]));
  }
  return a;
}

json request_of(const gen::RoomGrid& g, bool turned = false) {
  json polys = json::array();
  for (const auto& poly : grid_walls(g, turned)) {
    json p = json::array();
    for (const auto& v : poly) p.push_back(spec::hex_point(v.data(), 3));
    polys.push_back(std::move(p));
  }
  const auto box = grid_box(g, turned);
  return {{"scene", {{"polygons", polys}}}, {"bounds", {spec::hex_point(box[0].data(), 3), spec::hex_point(box[1].data(), 3)}}};
}

std::size_t answer_count(const json& answer, const char* key) {
  const json& v = spec::answer_member(answer, key);
  if (!v.is_number_unsigned()) throw Error(ErrorCode::bad_argument, std::string("answer: \"") + key + "\" must be a count");
  return v.get<std::size_t>();
}

json grid_example() {
  // Two rooms of 4 × 4 × 3 joined by a 1 × 1 window in the wall x = 4.
  const json wall_pieces = json::array({
      json::array({{4, 0, 0}, {4, 1.5, 0}, {4, 1.5, 3}, {4, 0, 3}}),
      json::array({{4, 2.5, 0}, {4, 4, 0}, {4, 4, 3}, {4, 2.5, 3}}),
      json::array({{4, 1.5, 0}, {4, 2.5, 0}, {4, 2.5, 1}, {4, 1.5, 1}}),
      json::array({{4, 1.5, 2}, {4, 2.5, 2}, {4, 2.5, 3}, {4, 1.5, 3}}),
  });
  return {{"scene", {{"polygons", wall_pieces}}}, {"bounds", {{0, 0, 0}, {8, 4, 3}}}};
}

std::vector<std::string> grid_families() { return {"rooms", "corridor", "solid-walls"}; }

// Every portal op: a scene's cost; float does not fail on these families by arithmetic
// (axis-aligned room grids, cuts snapped to their planes; float refuses some of them).
spec::Metadata grid_metadata() {
  spec::Metadata m;
  m.section = "Sectors and portals";
  m.cost = Op::Cost::scene;
  m.float_fails_on_its_families = false;
  return m;
}

struct SectorsSpec {
  using Answer = SectorsAnswer;
  static constexpr std::size_t case_size = kSize;
  static constexpr auto tags = spec::tag_table(tags::wrong_adjacency, tags::rejected_input);

  std::string name() const { return "sectors"; }
  std::string summary() const { return "the sectors (BSP cells of the walls' planes in the bounds) and portals of an indoor scene: counts and the adjacency graph"; }
  spec::Metadata metadata() const { return grid_metadata(); }
  std::vector<std::string> families() const { return grid_families(); }
  void generate(std::size_t family, Rng& rng, double* c) const { encode(rng, gen::random_room_grid(rng, int(family), kMaxWalls), c); }
  json request(const double* c) const {
    const auto v = decode(c);
    return v ? request_of(v->grid) : json::object();
  }
  json example() const { return grid_example(); }
  json eval(io::Args& req, const KernelSpec& kernel) const {
    const Input in = parse_input(req);
    return with_kernel(kernel, [&](const auto& k) { return answer_json(run_sectors(k, in)); });
  }
  template <class K>
  Answer run(const K& k, const double* c) const {
    const auto v = decode(c);
    if (!v) throw Error(ErrorCode::bad_argument, "not a case of the portal ops' layout");
    return run_sectors(k, input_of(v->grid));
  }
  json answer_json(const Answer& a) const {
    json adj = json::array();
    for (const auto& [x, y] : a.adjacency) adj.push_back({x, y});
    return {{"sectors", a.sectors}, {"portals", a.portals}, {"adjacency", adj}, {"sector_faces", a.faces}, {"portal_areas", a.portal_areas}};
  }
  Answer parse_answer(const json& j) const {
    Answer a;
    a.sectors = answer_count(j, "sectors"), a.portals = answer_count(j, "portals");
    const json& adj = spec::answer_member(j, "adjacency");
    if (!adj.is_array()) throw Error(ErrorCode::bad_argument, "answer: \"adjacency\" must be an array of sector pairs");
    for (const auto& e : adj) {
      if (!e.is_array() || e.size() != 2 || !e[0].is_number_unsigned() || !e[1].is_number_unsigned())
        throw Error(ErrorCode::bad_argument, "answer: an \"adjacency\" entry must be a pair of sector indices");
      const std::size_t x = e[0].get<std::size_t>(), y = e[1].get<std::size_t>();
      a.adjacency.insert({std::min(x, y), std::max(x, y)});
    }
    return a;
  }
  // Sector indices depend only on the BSP's order of planes, the same decisions in every
  // kernel with exact predicates; a different count or graph is a lost or invented portal.
  std::uint32_t judge(const double*, const Answer& got, const Answer& exact) const {
    return got.sectors != exact.sectors || got.portals != exact.portals || got.adjacency != exact.adjacency ? tags.bit(tags::wrong_adjacency) : 0u;
  }
  std::uint32_t error_mask(const Error&) const { return tags.bit(tags::rejected_input); }
};

// --- pvs -----------------------------------------------------------------------------------

struct PvsAnswer {
  std::vector<std::size_t> sectors;  // in the set, ascending
  std::vector<bool> potentially_visible;
  // The reference only: per target, whether a sampled exact segment from the viewer's room
  // reaches its room (nullopt: the target's room is not judged, it lies on a wall plane).
  std::vector<std::optional<bool>> seen;
};

template <class K>
PvsAnswer run_pvs(const K& k, const Input& in, std::optional<std::size_t> sector, const std::optional<std::vector<mpq_class>>& point,
                  const std::vector<std::vector<mpq_class>>& targets, const PvsOptions& options = {}) {
  const Sectors<K> s = build(k, in);
  io::Converter<K> conv{k};
  std::vector<std::size_t> sources;
  if (sector) {
    if (*sector >= s.sectors().size())
      throw Error(ErrorCode::bad_argument, "sector: " + std::to_string(*sector) + " does not exist (" + std::to_string(s.sectors().size()) + " sectors)");
    sources = {*sector};
  } else {
    sources = s.sectors_containing(conv.point3(*point));
    if (sources.empty()) throw Error(ErrorCode::bad_argument, "point: outside the bounds");
  }
  std::vector<bool> in_set(s.sectors().size(), false);
  for (std::size_t src : sources) {  // a point on a shared face: every sector it touches
    const PvsResult r = potentially_visible_sectors(k, s, src, options);
    for (std::size_t i = 0; i < in_set.size(); ++i) in_set[i] = in_set[i] || r.visible[i];
  }
  PvsAnswer a;
  for (std::size_t i = 0; i < in_set.size(); ++i)
    if (in_set[i]) a.sectors.push_back(i);
  for (std::size_t t = 0; t < targets.size(); ++t) {
    const auto at = s.sectors_containing(conv.point3(targets[t]));
    if (at.empty()) throw Error(ErrorCode::bad_argument, "targets[" + std::to_string(t) + "]: outside the bounds");
    bool any = false;
    for (std::size_t x : at) any = any || in_set[x];
    a.potentially_visible.push_back(any);
  }
  return a;
}

std::vector<mpq_class> exact3(const std::array<double, 3>& p) { return {mpq_class(p[0]), mpq_class(p[1]), mpq_class(p[2])}; }

std::vector<std::optional<bool>> sampled_truth(const CaseView& v) {
  const auto vis = oracle::sampled_room_visibility(v.grid, kSamples, 1);
  const auto from = oracle::room_of(v.grid, {v.viewer[0], v.viewer[1], v.viewer[2]});
  std::vector<std::optional<bool>> out;
  for (const auto& t : v.targets) {
    const auto to = oracle::room_of(v.grid, {t[0], t[1], t[2]});
    out.push_back(from && to ? std::optional<bool>(vis.seen[*from][*to]) : std::nullopt);
  }
  return out;
}

struct PvsSpec {
  using Answer = PvsAnswer;
  static constexpr std::size_t case_size = kSize;
  static constexpr auto tags = spec::tag_table(tags::missed_visible, tags::rejected_input);

  std::string name() const { return "pvs"; }
  std::string summary() const {
    return "the conservative potentially visible set of a sector (portal-sequence separating planes), and whether each target's sector is in it";
  }
  spec::Metadata metadata() const { return grid_metadata(); }
  std::vector<std::string> families() const { return grid_families(); }
  void generate(std::size_t family, Rng& rng, double* c) const { encode(rng, gen::random_room_grid(rng, int(family), kMaxWalls), c); }
  json request(const double* c) const {
    const auto v = decode(c);
    if (!v) return json::object();
    json r = request_of(v->grid);
    r["point"] = spec::hex_point(v->viewer.data(), 3);
    json t = json::array();
    for (const auto& p : v->targets) t.push_back(spec::hex_point(p.data(), 3));
    r["targets"] = t;
    return r;
  }
  json example() const {
    json r = grid_example();
    r["point"] = {1, 2, 1.5};
    r["targets"] = {{6, 2, 1.5}};
    return r;
  }
  json eval(io::Args& req, const KernelSpec& kernel) const {
    const Input in = parse_input(req);
    const bool has_sector = req.has("sector"), has_point = req.has("point");
    if (has_sector == has_point) throw Error(ErrorCode::bad_argument, "give exactly one of \"sector\" (an index) or \"point\" (a viewer)");
    std::optional<std::size_t> sector;
    std::optional<std::vector<mpq_class>> point;
    if (has_sector) sector = std::size_t(req.integer("sector", 0, 0, 1ll << 40));
    else point = io::parse_coordinates(req.input("point"), 3, "point");
    const json& t = req.input("targets");
    if (!t.is_array()) throw Error(ErrorCode::bad_argument, "targets: expected an array of points");
    if (t.size() > limits::scene_vertices) throw Error(ErrorCode::limit_exceeded, "targets: too many points");
    std::vector<std::vector<mpq_class>> targets;
    for (std::size_t i = 0; i < t.size(); ++i) targets.push_back(io::parse_coordinates(t[i], 3, "targets[" + std::to_string(i) + "]"));
    PvsOptions options;
    options.stabbing_lines = req.choice("method", "clips", {"clips", "stabbing-lines"}) == "stabbing-lines";
    return with_kernel(kernel, [&](const auto& k) { return answer_json(run_pvs(k, in, sector, point, targets, options)); });
  }
  template <class K>
  Answer run(const K& k, const double* c) const {
    const auto v = decode(c);
    if (!v) throw Error(ErrorCode::bad_argument, "not a case of the portal ops' layout");
    std::vector<std::vector<mpq_class>> targets;
    for (const auto& t : v->targets) targets.push_back(exact3(t));
    return run_pvs(k, input_of(v->grid), std::nullopt, exact3(v->viewer), targets);
  }
  // The exact kernel's answer with the sampled truth it is judged by (never by itself).
  Answer reference(const double* c) const {
    Answer a = run(ExactKernel{}, c);
    a.seen = sampled_truth(*decode(c));
    return a;
  }
  json answer_json(const Answer& a) const { return {{"sectors", a.sectors}, {"potentially_visible", a.potentially_visible}}; }
  Answer parse_answer(const json& j) const {
    Answer a;
    const json& s = spec::answer_member(j, "sectors");
    const json& pv = spec::answer_member(j, "potentially_visible");
    if (!s.is_array() || !pv.is_array()) throw Error(ErrorCode::bad_argument, "answer: \"sectors\" and \"potentially_visible\" must be arrays");
    for (const auto& x : s) {
      if (!x.is_number_unsigned()) throw Error(ErrorCode::bad_argument, "answer: \"sectors\" holds sector indices");
      a.sectors.push_back(x.get<std::size_t>());
    }
    for (const auto& x : pv) {
      if (!x.is_boolean()) throw Error(ErrorCode::bad_argument, "answer: \"potentially_visible\" holds true or false per target");
      a.potentially_visible.push_back(x.get<bool>());
    }
    return a;
  }
  // missed-visible: a target whose room a sampled exact segment from the viewer's room
  // reaches, answered not potentially visible.
  std::uint32_t judge(const double* c, const Answer& got, const Answer& exact) const {
    std::vector<std::optional<bool>> seen = exact.seen;
    if (seen.empty()) {
      const auto v = decode(c);
      if (!v) return 0;
      seen = sampled_truth(*v);
    }
    for (std::size_t t = 0; t < seen.size(); ++t)
      if (seen[t].value_or(false) && (t >= got.potentially_visible.size() || !got.potentially_visible[t])) return tags.bit(tags::missed_visible);
    return 0;
  }
  std::uint32_t error_mask(const Error&) const { return tags.bit(tags::rejected_input); }
};


// --- portal_render -------------------------------------------------------------------------
// The case: the grid and the viewer as above; the target at [kTargets .. +2] (the first
// target's slot), the vertical field of view at [kTargets + 3], the clip region at
// [kTargets + 4] (0 polygon, 1 rectangle), the mirrors at [kTargets + 5] (a mask over the
// inner walls: every piece of a marked wall is a mirror) and the most reflections on one path
// at [kTargets + 6], detail objects at [kTargets + 7 ..]: a box (centre, half extents; none
// when an extent is not positive) and a triangle (three points; none when all are zero),
// and at [kTargets + 22] 1 for a turned grid (gen::turned_point; the viewer and the target
// are then grid coordinates, turned with the walls).
// Up is +z, the picture kPictureW × kPictureH, near kNear.
constexpr int kPictureW = 16, kPictureH = 12;
constexpr double kNear = 1.0 / 128;

ClipRegion clip_region_named(const std::string& name) {
  if (name == "polygon") return ClipRegion::polygon;
  if (name == "rectangle") return ClipRegion::rectangle;
  throw Error(ErrorCode::bad_argument, "clip: \"" + name + "\" is not a clip region (\"polygon\" or \"rectangle\")");
}

constexpr std::size_t kMirrorMask = kTargets + 5, kMaxReflections = kTargets + 6, kBox = kTargets + 7, kTriangle = kTargets + 13, kTurned = kTargets + 22;
constexpr double kMaskLimit = 16777216;  // 2^24: every mask is an exact float

struct RenderInput {
  Input in;
  raster_camera::Frame frame;
  mpq_class near_;
  ClipRegion clip = ClipRegion::polygon;
  std::vector<bool> mirrors;  // per wall
  std::size_t max_reflections = 4;
  io::SceneInput details;
};

// The case's detail objects: the box's six faces, then the triangle.
std::vector<std::vector<std::array<double, 3>>> case_details(const double* c) {
  std::vector<std::vector<std::array<double, 3>>> out;
  const double* b = c + kBox;
  if (b[3] > 0 && b[4] > 0 && b[5] > 0)
    out = gen::box_faces({b[0], b[1], b[2]}, {b[3], b[4], b[5]});
  const double* t = c + kTriangle;
  bool any = false;
  for (int i = 0; i < 9; ++i) any = any || t[i] != 0;
  if (any) out.push_back({{t[0], t[1], t[2]}, {t[3], t[4], t[5]}, {t[6], t[7], t[8]}});
  return out;
}

struct RenderAnswer {
  std::vector<DrawnEntry> drawn;  // (sector, face, mirrors), ascending, unique
  std::size_t depth = 0, visits = 0, reflections = 0;
  // The reference only: what each pixel-centre ray shows (the exact reflecting oracle).
  std::vector<std::vector<oracle::RayOutcome>> pixels;
};

template <class K>
PortalCamera<typename K::FT> portal_camera(const K& k, const raster_camera::Frame& f, const mpq_class& near_) {
  io::Converter<K> conv{k};
  auto p = [&](const std::array<double, 3>& a) { return Point3<typename K::FT>{k.number(a[0]), k.number(a[1]), k.number(a[2])}; };
  auto v = [&](const std::array<double, 3>& a) { return Vector3<typename K::FT>{k.number(a[0]), k.number(a[1]), k.number(a[2])}; };
  return {p(f.eye), v(f.right), v(f.up), v(f.forward), k.number(f.tan_x), k.number(f.tan_y), conv(near_)};
}

template <class K>
RenderAnswer run_render(const K& k, const RenderInput& r) {
  const Sectors<K> s = build(k, r.in);
  PortalRenderOptions o;
  o.region = r.clip, o.max_visits = limits::portal_visits;
  o.mirrors = r.mirrors, o.max_reflections = r.max_reflections;
  io::Converter<K> conv{k};
  const SectorDetails<K> details(k, s, io::to_kernel(conv, r.details));
  const auto result = portal_render(k, s, portal_camera(k, r.frame, r.near_), o, &details);
  return {result.drawn_entries(), result.depth, result.visits.size(), result.reflections, {}};
}

oracle::ExactCamera exact_camera(const raster_camera::Frame& f, const mpq_class& near_) {
  auto p = [](const std::array<double, 3>& a) { return Point3<mpq_class>{a[0], a[1], a[2]}; };
  auto v = [](const std::array<double, 3>& a) { return Vector3<mpq_class>{a[0], a[1], a[2]}; };
  return {p(f.eye), v(f.right), v(f.up), v(f.forward), f.tan_x, f.tan_y, near_};
}

std::optional<RenderInput> render_input(const double* c) {
  const auto v = decode(c);
  if (!v) return std::nullopt;
  const double* t = c + kTargets;
  if (t[4] != 0 && t[4] != 1) return std::nullopt;
  const double mask = c[kMirrorMask], reflections = c[kMaxReflections];
  if (!(mask >= 0 && mask < kMaskLimit && mask == std::floor(mask) && reflections >= 0 && reflections <= 16 && reflections == std::floor(reflections)))
    return std::nullopt;
  if (c[kTurned] != 0 && c[kTurned] != 1) return std::nullopt;
  const bool turned = c[kTurned] == 1;
  RenderInput r;
  r.in = input_of(v->grid, turned);
  std::vector<bool> mirror_walls;
  for (std::size_t i = 0; i < gen::inner_walls(v->grid).size(); ++i) mirror_walls.push_back((std::uint32_t(mask) >> i) & 1u);
  r.mirrors = gen::room_grid_mirror_marks(v->grid, mirror_walls);
  r.max_reflections = std::size_t(reflections);
  for (const auto& poly : case_details(c)) {
    std::vector<std::vector<mpq_class>> p;
    for (const auto& v : poly) p.push_back({mpq_class(v[0]), mpq_class(v[1]), mpq_class(v[2])});
    r.details.polygons.push_back(std::move(p));
  }
  try {
    const std::array<double, 3> eye = turned ? gen::turned_point(v->grid, v->viewer) : v->viewer;
    const std::array<double, 3> target = turned ? gen::turned_point(v->grid, {t[0], t[1], t[2]}) : std::array<double, 3>{t[0], t[1], t[2]};
    r.frame = raster_camera::frame(eye, target, {0, 0, 1}, t[3], kPictureW, kPictureH);
  } catch (const Error&) {
    return std::nullopt;
  }
  r.near_ = kNear;
  r.clip = t[4] == 0 ? ClipRegion::polygon : ClipRegion::rectangle;
  return r;
}

// Whether the exact kernel must draw everything the oracle sees on case c: the eye strictly
// inside the box, and farther from every wall plane than anything in view can be while
// nearer than the near plane (near · |(tan_x, tan_y, 1)|, doubled for rounding): then no
// portal in view is cut by the near plane. A fuzzer's case may put the eye against a
// window, where portal rendering loses what is seen through the part nearer than `near`
// (docs/portals.md).
bool eye_clear_of_walls(const double* c) {
  const auto v = decode(c);
  const auto r = render_input(c);
  if (!v || !r) return false;
  // The checks are in grid coordinates; a turned grid's distances are 5/8 of them.
  const double reach = 2 * kNear * std::sqrt(1 + r->frame.tan_x * r->frame.tan_x + r->frame.tan_y * r->frame.tan_y) * (c[kTurned] == 1 ? 8.0 / 5 : 1);
  const double hi[3] = {v->grid.nx * v->grid.w, v->grid.ny * v->grid.d, v->grid.h};
  for (int a = 0; a < 3; ++a)
    if (!(v->viewer[a] > reach && v->viewer[a] < hi[a] - reach)) return false;
  for (const auto& iw : gen::inner_walls(v->grid))
    if (std::fabs(v->viewer[iw.normal_axis] - iw.c) <= reach) return false;
  return true;
}

std::vector<std::vector<oracle::RayOutcome>> pixel_truth(const RenderInput& r) {
  // Walls, then details (faces from walls.size() on; they are never mirrors).
  std::vector<Polygon3<mpq_class>> walls;
  for (const auto* scene : {&r.in.scene, &r.details})
    for (const auto& poly : scene->polygons) {
      Polygon3<mpq_class> w;
      for (const auto& p : poly) w.push_back({p[0], p[1], p[2]});
      walls.push_back(std::move(w));
    }
  const oracle::ExactCamera cam = exact_camera(r.frame, r.near_);
  return oracle::pixel_outcomes(oracle::MirrorRays(walls, r.mirrors, cam, r.max_reflections), cam, r.frame.width, r.frame.height);
}

// "mirrors": wall indices (each at most once) → a mark per wall.
std::vector<bool> parse_mirrors(io::Args& req, std::size_t walls) {
  std::vector<bool> out(walls, false);
  const json* m = req.optional_input("mirrors");
  if (!m) return out;
  if (!m->is_array()) throw Error(ErrorCode::bad_argument, "mirrors: expected an array of wall indices");
  for (std::size_t i = 0; i < m->size(); ++i) {
    const json& x = (*m)[i];
    const std::string name = "mirrors[" + std::to_string(i) + "]";
    if (!x.is_number_unsigned()) throw Error(ErrorCode::bad_argument, name + ": expected a wall index (an integer >= 0)");
    const std::size_t w = x.get<std::size_t>();
    if (w >= walls) throw Error(ErrorCode::bad_argument, name + ": wall " + std::to_string(w) + " does not exist (" + std::to_string(walls) + " walls)");
    if (out[w]) throw Error(ErrorCode::bad_argument, name + ": wall " + std::to_string(w) + " is listed twice");
    out[w] = true;
  }
  return out;
}

std::vector<std::string> render_families() {
  auto f = grid_families();
  f.push_back("mirrors");
  f.push_back("details");
  f.push_back("turned");
  return f;
}

struct PortalRenderSpec {
  using Answer = RenderAnswer;
  static constexpr std::size_t case_size = kSize;
  static constexpr auto tags = spec::tag_table(tags::missed_visible, tags::rejected_input);

  std::string name() const { return "portal_render"; }
  std::string summary() const {
    return "portal rendering (Luebke-Georges): the walls drawn from the viewer's sector through front-facing portals, each clipped to the region of the portals on its path (exact polygons or screen rectangles); mirrors reflect the eye into the mirror's sector";
  }
  spec::Metadata metadata() const { return grid_metadata(); }
  std::vector<std::string> families() const { return render_families(); }
  void generate(std::size_t family, Rng& rng, double* c) const {
    const bool mirrors = family == 3, details = family == 4, turned = family == 5;
    gen::MirrorGrid m;
    if (mirrors) m = gen::random_mirror_grid(rng);
    else m.grid = gen::random_room_grid(rng, family >= 3 ? 0 : int(family), kMaxWalls);
    if (turned) gen::quantize_grid(m.grid);
    encode(rng, m.grid, c);
    // A horizontal view direction tilted a little, a field of view of 40 to 100 degrees;
    // with mirrors, the eye in row 0 (the mirrors' row) looking along it, either way.
    double a = rng.uniform(0, 2 * std::numbers::pi);
    if (mirrors) {
      const int room = m.grid.nx == 3 ? 1 : int(rng.uniform_int(0, m.grid.nx - 2));
      c[kViewer] = float((room + rng.uniform(0.125, 0.875)) * m.grid.w), c[kViewer + 1] = float(rng.uniform(0.125, 0.875) * m.grid.d);
      a = (rng.coin() ? 0 : std::numbers::pi) + rng.uniform(-0.6, 0.6);
    }
    const double tilt = rng.uniform(-0.3, 0.3);
    const double fov = rng.uniform(40, 100);
    double* t = c + kTargets;
    t[0] = float(c[kViewer] + std::cos(a)), t[1] = float(c[kViewer + 1] + std::sin(a)), t[2] = float(c[kViewer + 2] + tilt);
    t[3] = float(fov);
    t[4] = double(rng.uniform_int(0, 1));
    std::fill(t + 5, c + kSize, 0.0);
    if (turned) {
      // Grid coordinates in 1/64 steps: their turned images are floats, as the walls'.
      for (int i = 0; i < 3; ++i) c[kViewer + i] = std::round(c[kViewer + i] * 64) / 64, t[i] = std::round(t[i] * 64) / 64;
      c[kTurned] = 1;
    }
    if (mirrors) {
      std::uint32_t mask = 0;
      for (std::size_t i = 0; i < m.mirror.size(); ++i) mask |= std::uint32_t(m.mirror[i]) << i;
      c[kMirrorMask] = double(mask);
      c[kMaxReflections] = double(rng.uniform_int(1, 5));
    }
    if (details) {
      // A box inside a random room (a crate, its half extents 5 % to 12 % of the room's, so
      // it stays clear of the walls), and a triangle through three random room points (it
      // may cross walls and windows).
      double p[3];
      room_point(rng, m.grid, p);
      const double half[3] = {m.grid.w, m.grid.d, m.grid.h};
      for (int a = 0; a < 3; ++a) c[kBox + a] = p[a], c[kBox + 3 + a] = to_float_grid(rng.uniform(0.05, 0.12) * half[a]);
      for (int v = 0; v < 3; ++v) room_point(rng, m.grid, c + kTriangle + 3 * v);
    }
  }
  json request(const double* c) const {
    const auto v = decode(c);
    if (!v) return json::object();
    const double* t = c + kTargets;
    const double up[3] = {0, 0, 1};
    const bool turned = c[kTurned] == 1;
    json r = request_of(v->grid, turned);
    const std::array<double, 3> eye = turned ? gen::turned_point(v->grid, v->viewer) : v->viewer;
    const std::array<double, 3> target = turned ? gen::turned_point(v->grid, {t[0], t[1], t[2]}) : std::array<double, 3>{t[0], t[1], t[2]};
    r["eye"] = spec::hex_point(eye.data(), 3);
    r["target"] = spec::hex_point(target.data(), 3);
    r["up"] = spec::hex_point(up, 3);
    r["fov"] = hexfloat(t[3]);
    r["size"] = {kPictureW, kPictureH};
    r["near"] = hexfloat(kNear);
    r["clip"] = t[4] == 1 ? "rectangle" : "polygon";
    if (const auto in = render_input(c); in && !in->details.polygons.empty()) {
      json polys = json::array();
      for (const auto& poly : case_details(c)) {
        json q = json::array();
        for (const auto& v : poly) q.push_back(spec::hex_point(v.data(), 3));
        polys.push_back(std::move(q));
      }
      r["details"] = {{"polygons", polys}};
    }
    if (const auto in = render_input(c); in && c[kMirrorMask] != 0) {
      json mirrors = json::array();
      for (std::size_t w = 0; w < in->mirrors.size(); ++w)
        if (in->mirrors[w]) mirrors.push_back(w);
      r["mirrors"] = mirrors;
      r["max_reflections"] = in->max_reflections;
    }
    return r;
  }
  json example() const {
    json r = grid_example();
    r["eye"] = {1, 2, 1.5};
    r["target"] = {8, 2, 1.5};
    r["up"] = {0, 0, 1};
    r["fov"] = 60;
    r["size"] = {64, 48};
    r["clip"] = "polygon";
    return r;
  }
  json eval(io::Args& req, const KernelSpec& kernel) const {
    RenderInput r;
    r.in = parse_input(req);
    r.frame = raster_camera::read_frame(req);
    r.near_ = io::parse_number(req.param("near", "1/100"), "near");
    if (sgn(r.near_) <= 0) throw Error(ErrorCode::bad_argument, "near: the near distance must be positive");
    const json& clip = req.param("clip", "polygon");
    if (!clip.is_string()) throw Error(ErrorCode::bad_argument, "clip: expected \"polygon\" or \"rectangle\"");
    r.clip = clip_region_named(clip.get<std::string>());
    r.mirrors = parse_mirrors(req, r.in.scene.polygons.size());
    r.max_reflections = std::size_t(req.integer("max_reflections", 4, 0, 16));
    if (req.has("details")) r.details = io::parse_scene(req, "details", limits::portal_walls);
    return with_kernel(kernel, [&](const auto& k) { return answer_json(run_render(k, r)); });
  }
  template <class K>
  Answer run(const K& k, const double* c) const {
    const auto r = render_input(c);
    if (!r) throw Error(ErrorCode::bad_argument, "not a case of the portal_render layout");
    return run_render(k, *r);
  }
  // The exact kernel's answer with the pixel rays' first hits it is judged by.
  Answer reference(const double* c) const {
    Answer a = run(ExactKernel{}, c);
    a.pixels = pixel_truth(*render_input(c));
    return a;
  }
  json answer_json(const Answer& a) const {
    json d = json::array();
    for (const auto& e : a.drawn) d.push_back({{"sector", e.sector}, {e.detail ? "detail" : "face", e.face}, {"mirrors", e.mirrors}});
    return {{"drawn", d}, {"depth", a.depth}, {"visits", a.visits}, {"reflections", a.reflections}};
  }
  Answer parse_answer(const json& j) const {
    Answer a;
    const json& d = spec::answer_member(j, "drawn");
    if (!d.is_array()) throw Error(ErrorCode::bad_argument, "answer: \"drawn\" must be an array of {\"sector\", \"face\"}");
    for (const auto& e : d) {
      const char* key = e.is_object() && e.contains("detail") ? "detail" : "face";
      if (!e.is_object() || !e.contains("sector") || !e.contains(key) || !e["sector"].is_number_unsigned() || !e[key].is_number_unsigned())
        throw Error(ErrorCode::bad_argument, "answer: a \"drawn\" entry must be {\"sector\": index, \"face\": wall index} or {\"sector\", \"detail\": index}");
      DrawnEntry x{e["sector"].get<std::size_t>(), e[key].get<std::size_t>(), {}, key[0] == 'd'};
      if (e.contains("mirrors")) {
        if (!e["mirrors"].is_array()) throw Error(ErrorCode::bad_argument, "answer: a \"drawn\" entry's \"mirrors\" must be an array of wall indices");
        for (const auto& w : e["mirrors"]) {
          if (!w.is_number_unsigned()) throw Error(ErrorCode::bad_argument, "answer: a \"drawn\" entry's \"mirrors\" holds wall indices");
          x.mirrors.push_back(w.get<std::size_t>());
        }
      }
      a.drawn.push_back(std::move(x));
    }
    a.depth = answer_count(j, "depth");
    return a;
  }
  // missed-visible: a pixel-centre ray shows a wall or a detail (met first after the mirrors
  // it passed; several when tied on a shared edge) and none of them is drawn with that
  // mirror path.
  // Drawn walls that no pixel ray meets are over-inclusion,
  // measured as a rate by the tests (docs/portals.md), not tagged.
  std::uint32_t judge(const double* c, const Answer& got, const Answer& exact) const {
    const auto r = render_input(c);
    if (!r) return 0;
    const std::vector<std::vector<oracle::RayOutcome>> pixels = exact.pixels.empty() ? pixel_truth(*r) : exact.pixels;
    const std::size_t walls = r->in.scene.polygons.size();  // the oracle numbers details after the walls
    std::set<std::pair<std::vector<std::size_t>, std::size_t>> faces;
    for (const auto& e : got.drawn) faces.insert({e.mirrors, e.detail ? walls + e.face : e.face});
    for (const auto& p : pixels) {
      bool shown = p.empty();
      for (const auto& o : p) shown = shown || faces.count({o.mirrors, o.face});
      if (!shown) return tags.bit(tags::missed_visible);
    }
    return 0;
  }
  std::uint32_t exact_guarantee(const double* c) const { return eye_clear_of_walls(c) ? ~0u : 0u; }
  std::uint32_t error_mask(const Error&) const { return tags.bit(tags::rejected_input); }
};

}  // namespace

void add_portal_ops(std::vector<OpPtr>& ops) {
  ops.push_back(make_spec_op<SectorsSpec>());
  ops.push_back(make_spec_op<PvsSpec>());
  ops.push_back(make_spec_op<PortalRenderSpec>());
}

}  // namespace sightline
