// Ray casting and bumping as differential-oracle ops, each a spec (fuzz/engine/spec_op.hpp).
// Every op answers eval requests with any kernel and method; the judges compare with an
// exact answer (not filtered's: hit points, t and bumped origins are constructions, which
// filtered rounds): the exact kernel's for ray_triangle, and for the others a reference the
// spec computes itself (a brute-force scan of the mesh by the exact method, crossings
// counted with exact predicates, the spawn policy in exact arithmetic).
#include <sightline/fuzz/ops/ray_ops.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <string>

#include <sightline/fuzz/engine/json_io.hpp>
#include <sightline/fuzz/engine/limits.hpp>
#include <sightline/fuzz/engine/scene_io.hpp>
#include <sightline/fuzz/engine/spec_op.hpp>
#include <sightline/fuzz/generators.hpp>
#include <sightline/fuzz/hexfloat.hpp>
#include <sightline/fuzz/ray_cases.hpp>
#include <sightline/fuzz/tags.hpp>
#include <sightline/geom/bsp/bsp_tree.hpp>
#include <sightline/geom/convex_polygon.hpp>
#include <sightline/geom/ray/scene_queries.hpp>

using nlohmann::json;

namespace sightline {
namespace {

using spec::hex_point;
using spec::hex_points;

const char* const kSection = "Rays and visibility";

template <class K>
json point_json(const K& k, const Point3<typename K::FT>& p) {
  return json::array({io::coordinate(k.to_rational(p.x)), io::coordinate(k.to_rational(p.y)), io::coordinate(k.to_rational(p.z))});
}
json point_json(const Point3<mpq_class>& p) { return json::array({io::coordinate(p.x), io::coordinate(p.y), io::coordinate(p.z)}); }
template <class K>
Point3<mpq_class> rational_point(const K& k, const Point3<typename K::FT>& p) {
  return {k.to_rational(p.x), k.to_rational(p.y), k.to_rational(p.z)};
}

// How an answer holds a kernel's constructions (t, hit points): eval writes them and has no
// answer when one is not finite (non_finite_result); the campaigns' judges decide on the
// hit and the primitive, so there a construction that overflowed is only left out.
enum class Constructions { strict, when_finite };
// T: the kernel's FT, or its HitFTOf (rationals under implicit).
template <class K, class T>
std::optional<mpq_class> rational(const K& k, const T& x, Constructions how) {
  if (how == Constructions::strict) return k.to_rational(x);
  return spec::attempt([&] { return k.to_rational(x); });
}
template <class K, class T>
std::optional<Point3<mpq_class>> rational_point(const K& k, const Point3<T>& p, Constructions how) {
  auto q = [&] { return Point3<mpq_class>{k.to_rational(p.x), k.to_rational(p.y), k.to_rational(p.z)}; };
  if (how == Constructions::strict) return q();
  return spec::attempt(q);
}

// Members of answers (parse_answer): Error(bad_argument) when absent or of the wrong type.
bool answer_bool(const json& answer, std::string_view key) {
  const json& v = spec::answer_member(answer, key);
  if (!v.is_boolean()) throw Error(ErrorCode::bad_argument, "answer: \"" + std::string(key) + "\" must be true or false");
  return v.get<bool>();
}
std::size_t answer_count(const json& answer, std::string_view key) {
  const json& v = spec::answer_member(answer, key);
  if (!v.is_number_unsigned()) throw Error(ErrorCode::bad_argument, "answer: \"" + std::string(key) + "\" must be a count");
  return v.get<std::size_t>();
}
Point3<mpq_class> answer_point(const json& answer, std::string_view key) {
  const auto c = io::parse_coordinates(spec::answer_member(answer, key), 3, "answer." + std::string(key));
  return {c[0], c[1], c[2]};
}

spec::Metadata ray_metadata(bool exact_in_every_kernel) {
  spec::Metadata m;
  m.section = kSection;
  m.exact_in_every_kernel = exact_in_every_kernel;
  return m;
}

RayMethod method_of(io::Args& req) {
  return parse_ray_method(req.choice("method", "watertight", {"moller-trumbore", "watertight", "exact"}));
}

Backfaces backfaces_of(io::Args& req) {
  return req.choice("backfaces", "count", {"count", "ignore"}) == "ignore" ? Backfaces::ignore : Backfaces::count;
}

// Every polygon of a scene must be convex and planar (the fan triangulation needs it),
// decided exactly on the input by the scenes' validator (geom/convex_polygon.hpp).
void check_scene(const io::SceneInput& in) {
  const ExactKernel e;
  for (std::size_t i = 0; i < in.polygons.size(); ++i) {
    Polygon3<mpq_class> poly;
    for (const auto& v : in.polygons[i]) poly.push_back({v[0], v[1], v[2]});
    check_convex_planar(e, poly, "scene polygon " + std::to_string(i));
  }
}

// The request's scene (at most limits::scene_polygons polygons), checked exactly.
io::SceneInput scene_input(io::Args& req) {
  io::SceneInput in = io::parse_scene(req, "scene", limits::scene_polygons);
  check_scene(in);
  return in;
}

template <class K>
RayScene<K> scene_of(const io::SceneInput& in, RayMethod method, io::Converter<K>& conv) {
  return RayScene<K>(conv.k, io::to_kernel(conv, in), {method, Traversal::bvh});
}

// The ray's coordinates, parsed (before any kernel runs).
struct RayInput {
  std::vector<mpq_class> origin, direction;
};
RayInput ray_input(io::Args& req) {
  return {io::parse_coordinates(req.input("origin"), 3, "origin"), io::parse_coordinates(req.input("direction"), 3, "direction")};
}
template <class K>
Ray3<typename K::FT> ray_of(const RayInput& r, io::Converter<K>& conv) {
  return {conv.point3(r.origin), conv.vector3(r.direction), {}};
}

// --- ray_triangle --------------------------------------------------------------------------

// Case: origin (3), direction (3), triangle (9), method (0, 1, 2).
RayMethod ray_triangle_method(const double* c) {
  return c[15] == 0 ? RayMethod::moller_trumbore : (c[15] == 1 ? RayMethod::watertight : RayMethod::exact);
}

struct RayTriangleSpec {
  struct Answer {
    bool hit = false;
    std::optional<mpq_class> t;  // of a hit, when finite
  };
  static constexpr std::size_t case_size = 16;
  static constexpr auto tags = spec::tag_table(tags::wrong_first_hit);

  std::string name() const { return "ray_triangle"; }
  std::string summary() const { return "does the ray (t > 0) hit the triangle, and at which t (moller-trumbore, watertight or exact)"; }
  spec::Metadata metadata() const { return ray_metadata(false); }
  std::vector<std::string> families() const { return {"random", "through-vertex", "through-edge"}; }
  void generate(std::size_t family, Rng& rng, double* c) const {
    if (family == 0) {
      gen::uniform_coordinates(rng, c, 15);
    } else {
      const gen::RayCase r = gen::ray_through_feature(rng, family == 2);
      c[0] = r.origin.x, c[1] = r.origin.y, c[2] = r.origin.z, c[3] = r.direction.x, c[4] = r.direction.y, c[5] = r.direction.z;
      for (int v = 0; v < 3; ++v) c[6 + 3 * v] = r.triangle[v].x, c[7 + 3 * v] = r.triangle[v].y, c[8 + 3 * v] = r.triangle[v].z;
    }
    c[15] = static_cast<double>(rng.uniform_int(0, 2));
  }
  json request(const double* c) const {
    return {{"method", std::string(to_string(ray_triangle_method(c)))},
            {"origin", hex_point(c, 3)},
            {"direction", hex_point(c + 3, 3)},
            {"triangle", hex_points(c + 6, 3, 3)}};
  }
  json example() const {
    return {{"method", "watertight"}, {"origin", {0.25, 0.25, 1}}, {"direction", {0, 0, -1}}, {"triangle", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}}};
  }
  json eval(io::Args& req, const KernelSpec& kernel) const {
    const RayInput ri = ray_input(req);
    const auto pts = io::parse_points(req.input("triangle"), 3, 3, "triangle");
    const RayMethod method = method_of(req);
    return spec::evaluate(kernel, [&](const auto& k, auto& conv) {
      using FT = typename std::decay_t<decltype(k)>::FT;
      const auto ray = ray_of(ri, conv);
      const Triangle3<FT> tri{conv.point3(pts[0]), conv.point3(pts[1]), conv.point3(pts[2])};
      return answer_json(answer_of(k, ray_triangle(k, ray, tri, {method}), Constructions::strict));
    });
  }
  template <Kernel K>
  Answer run(const K& k, const double* c) const {
    using FT = typename K::FT;
    auto pt = [&](const double* p) { return Point3<FT>{k.number(p[0]), k.number(p[1]), k.number(p[2])}; };
    const Ray3<FT> ray{pt(c), Vector3<FT>{k.number(c[3]), k.number(c[4]), k.number(c[5])}, {}};
    return answer_of(k, ray_triangle(k, ray, Triangle3<FT>{pt(c + 6), pt(c + 9), pt(c + 12)}, {ray_triangle_method(c)}),
                     Constructions::when_finite);
  }
  template <class K, class Hit>
  static Answer answer_of(const K& k, const Hit& h, Constructions how) {
    Answer a;
    a.hit = h.hit;
    if (h.hit) a.t = rational(k, h.t, how);
    return a;
  }
  json answer_json(const Answer& a) const {
    json j = {{"hit", a.hit}, {"t", nullptr}};
    if (a.t) j["t"] = io::coordinate(*a.t);
    return j;
  }
  Answer parse_answer(const json& j) const {
    Answer a;
    a.hit = answer_bool(j, "hit");
    if (a.hit && j.contains("t") && !j["t"].is_null()) a.t = io::parse_number(j["t"], "answer.t");
    return a;
  }
  // Hit against miss (the t of a hit is a construction, measured by first_hit).
  std::uint32_t judge(const double*, const Answer& got, const Answer& exact) const {
    return got.hit != exact.hit ? tags.bit(tags::wrong_first_hit) : 0;
  }
  // No answer: the ray got nowhere.
  std::uint32_t error_mask(const Error&) const { return tags.bit(tags::wrong_first_hit); }
  // libFuzzer: the exact kernel against the independent Cramer's-rule reference.
  std::optional<std::string> invariant_violation(const double* c) const { return ray_triangle_reference_violation(c); }
};

// --- closed-mesh leak cases (first_hit, visible, depth_complexity, quantitative_invisibility, leak_*) ---

// The leak-case scene as an eval request scene (the mesh's polygons, hex floats).
json leak_scene_json(const double* c) {
  const auto [kind, s] = raycases::leak_mesh_id(c);
  const auto& m = raycases::leak_mesh(kind, s);
  json polys = json::array();
  for (const auto& f : m.faces) {
    json poly = json::array();
    for (std::size_t i : f) poly.push_back(hex_point(m.points[i].data(), 3));
    polys.push_back(poly);
  }
  return {{"polygons", polys}};
}

// The far end of the segment through the mesh: origin + 2^k direction, far past the mesh.
Point3<double> leak_far_end(const double* c) {
  const int s = raycases::leak_mesh_id(c).second;
  const double d = std::max({std::fabs(c[5]), std::fabs(c[6]), std::fabs(c[7])});
  // A zero or non-finite direction (libFuzzer's bytes) has no far end: ilogb(0) is INT_MIN.
  if (!(d > 0) || !std::isfinite(d)) throw Error(ErrorCode::bad_argument, "not a leak case (a finite nonzero direction)");
  const double reach = std::ldexp(1.0, s + 5) + 2 * std::max({std::fabs(c[2]), std::fabs(c[3]), std::fabs(c[4])});
  // For a tiny d the quotient overflows, and ilogb(inf) + 1 would overflow an int.
  const double ratio = reach / d;
  const int e = std::isfinite(ratio) ? std::ilogb(ratio) : std::ilogb(reach) - std::ilogb(d);
  const double t = std::ldexp(1.0, e + 1);
  return {c[2] + t * c[5], c[3] + t * c[6], c[4] + t * c[7]};
}
json leak_far_end_json(const double* c) {
  const auto q = leak_far_end(c);
  const double qq[3] = {q.x, q.y, q.z};
  return hex_point(qq, 3);
}

// Whether the segment (o, leak_far_end) stays on the case's line to within 2^(s-22) over
// the mesh: between o and q it is at most |fl(q) - q| <= 2^-53 |q| away, so the stability
// of the case's line (raycases::leak_case_stable) carries over to the segment's.
bool leak_far_end_close(const double* c) {
  const auto q = leak_far_end(c);
  const double m = std::max({std::fabs(q.x), std::fabs(q.y), std::fabs(q.z)});
  return std::isfinite(m) && m * 0x1p-52 <= std::ldexp(1.0, raycases::leak_mesh_id(c).second - 22);
}

// A replayed case that is no leak case (an unknown mesh, a zero direction) has no
// reference answer: nothing is judged on it.
void require_leak_case(const double* c) {
  if (!raycases::leak_case_valid(c)) throw Error(ErrorCode::bad_argument, "not a leak case (a known mesh, a finite nonzero direction)");
}

template <class K>
Ray3<typename K::FT> leak_ray(const K& k, const double* c) {
  return {{k.number(c[2]), k.number(c[3]), k.number(c[4])}, {k.number(c[5]), k.number(c[6]), k.number(c[7])}, {}};
}
template <class K>
Point3<typename K::FT> leak_point(const K& k, const Point3<double>& p) {
  return {k.number(p.x), k.number(p.y), k.number(p.z)};
}

// What the ops on leak cases share: the layout (raycases::leak_case_size doubles), the
// families and the generator, and the case's mesh as an eval scene.
struct LeakCaseSpec {
  static constexpr std::size_t case_size = raycases::leak_case_size;
  std::vector<std::string> families() const { return {"random", "through-vertex", "through-edge"}; }
  void generate(std::size_t family, Rng& rng, double* c) const { raycases::generate_leak(rng, static_cast<int>(family), c); }
  static json mesh_request(const double* c) { return {{"scene", leak_scene_json(c)}, {"origin", hex_point(c + 2, 3)}, {"direction", hex_point(c + 5, 3)}}; }
};

// The ops that count crossings: fewer than the reference's count is a leak, more a double hit.
struct CountSpec : LeakCaseSpec {
  using Answer = std::size_t;
  static constexpr auto tags = spec::tag_table(tags::edge_leak, tags::double_hit);
  json answer_json(std::size_t count) const { return {{"count", count}}; }
  std::size_t parse_answer(const json& j) const { return answer_count(j, "count"); }
  std::uint32_t judge(const double*, std::size_t got, std::size_t exact) const {
    return got < exact ? tags.bit(tags::edge_leak) : (got > exact ? tags.bit(tags::double_hit) : 0u);
  }
  std::uint32_t error_mask(const Error&) const { return tags.bit(tags::edge_leak); }  // no answer: the ray got nowhere
  // Exact kernels count right on stable cases (raycases::leak_case_stable); on the others
  // no count is right for every line the kernels may see.
  static std::uint32_t stable_guarantee(bool stable) { return stable ? tags.bit(tags::edge_leak) | tags.bit(tags::double_hit) : 0u; }
};

// depth_complexity's answer; the leak_<method> ops fix the method (then "method" is not one
// of their keys, and the params echo the fixed one).
json depth_complexity_answer(io::Args& req, const KernelSpec& kernel, std::optional<RayMethod> fixed) {
  const io::SceneInput in = scene_input(req);
  const RayInput ri = ray_input(req);
  const Backfaces backfaces = backfaces_of(req);
  RayMethod method;
  if (fixed) {
    method = *fixed;
    req.echo("method", std::string(to_string(method)));
  } else {
    method = method_of(req);
  }
  return spec::evaluate(kernel, [&](const auto&, auto& conv) {
    const auto scene = scene_of(in, method, conv);
    return json{{"count", scene.depth_complexity(ray_of(ri, conv), backfaces)}};
  });
}

// leak_<method>: crossings of a closed mesh by a ray through a shared vertex or edge.
struct LeakSpec : CountSpec {
  RayMethod method = RayMethod::watertight;

  LeakSpec() = default;
  explicit LeakSpec(RayMethod m) : method(m) {}
  std::string name() const {
    std::string n = "leak_" + std::string(to_string(method));
    std::replace(n.begin(), n.end(), '-', '_');
    return n;
  }
  std::string summary() const {
    return "crossings of a closed mesh (1e-8..1e8) by rays exactly through shared edges and vertices, " + std::string(to_string(method)) +
           " test; fewer is a leak, more a double hit";
  }
  // watertight and exact decide with exact predicates in every kernel (det2_sign,
  // orient3d_exact); Möller–Trumbore does not.
  spec::Metadata metadata() const { return ray_metadata(method != RayMethod::moller_trumbore); }
  json request(const double* c) const { return mesh_request(c); }
  json example() const {
    // A ray through a corner of the box mesh (kind 3, scale 2^0), shared by three quads.
    std::array<double, raycases::leak_case_size> c{};
    c[0] = 3, c[1] = 0;
    const double x[3] = {-1, -0.5, -0.75};
    c[5] = 2, c[6] = 1, c[7] = 1;
    for (int i = 0; i < 3; ++i) c[2 + i] = x[i] - 2 * c[5 + i];
    return mesh_request(c.data());
  }
  json eval(io::Args& req, const KernelSpec& kernel) const { return depth_complexity_answer(req, kernel, method); }
  template <Kernel K>
  std::size_t run(const K& k, const double* c) const { return raycases::leak_crossings(k, c, method); }
  std::size_t reference(const double* c) const {
    require_leak_case(c);
    return raycases::leak_reference(c, method);
  }
  std::uint32_t exact_guarantee(const double* c) const { return stable_guarantee(raycases::leak_case_stable(c)); }
};

// --- first_hit -------------------------------------------------------------------------------

// Where the plane of the case mesh's polygon `primitive` meets the case's exact line
// o + t d; nullopt for no such polygon or a line parallel to its plane.
std::optional<mpq_class> polygon_plane_t(const double* c, std::size_t primitive) {
  const auto [kind, s] = raycases::leak_mesh_id(c);
  const auto& m = raycases::leak_mesh(kind, s);
  if (primitive >= m.faces.size()) return std::nullopt;
  const auto& f = m.faces[primitive];
  const ExactKernel e;
  const auto q = [&](std::size_t i) { return Point3<mpq_class>{m.points[f[i]][0], m.points[f[i]][1], m.points[f[i]][2]}; };
  const Point3<mpq_class> o{c[2], c[3], c[4]};
  const Vector3<mpq_class> d{c[5], c[6], c[7]};
  // The polygon is planar (a scene's polygons are checked): the first fan triangle with a
  // normal spans its plane.
  for (std::size_t i = 1; i + 1 < f.size(); ++i) {
    const auto a = q(0);
    const auto n = cross(q(i) - a, q(i + 1) - a);
    if (e.sign(n.x) == Sign::zero && e.sign(n.y) == Sign::zero && e.sign(n.z) == Sign::zero) continue;
    const mpq_class dn = dot(d, n);
    if (e.sign(dn) == Sign::zero) return std::nullopt;
    return mpq_class(dot(a - o, n) / dn);
  }
  return std::nullopt;
}

struct FirstHitSpec : LeakCaseSpec {
  struct Answer {
    bool hit = false;  // the rest when hit
    std::size_t primitive = 0;
    std::optional<mpq_class> t;  // the constructions, when finite
    std::optional<Point3<mpq_class>> point;
    std::optional<Point3<mpq_class>> error;  // inexact kernels' error bound on the point
  };
  static constexpr auto tags = spec::tag_table(tags::wrong_first_hit);

  std::string name() const { return "first_hit"; }
  // run() and eval compile under the implicit kernel: its ray hits are exact
  // (geom/kernel/implicit_ray.hpp), t and the point rationals; the watertight method only.
  static constexpr bool implicit_points = true;
  bool supports_kernel(const KernelSpec&) const { return true; }
  std::string summary() const { return "the nearest hit of a ray in a scene: primitive, t, point (and its error bound in inexact kernels)"; }
  // Not exact in every kernel (rounded depths can swap two surfaces closer than their error
  // bound), but its families, rays through shared features of closed meshes, have no such
  // pair: watertight decides them exactly, and 0 of 30,000 fail in float (docs/rays.md).
  spec::Metadata metadata() const {
    spec::Metadata m = ray_metadata(false);
    m.float_fails_on_its_families = false;
    return m;
  }
  json request(const double* c) const { return mesh_request(c); }
  json example() const {
    return {{"scene", {{"triangles", {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 0, 1}, {1, 0, 1}, {0, 1, 1}}}}}},
            {"origin", {0.25, 0.25, 2}},
            {"direction", {0, 0, -1}}};
  }
  json eval(io::Args& req, const KernelSpec& kernel) const {
    const io::SceneInput in = scene_input(req);
    const RayInput ri = ray_input(req);
    const RayMethod method = method_of(req);
    if (kernel.family == KernelFamily::implicit && method != RayMethod::watertight)
      throw Error(ErrorCode::bad_argument, "first_hit: the implicit kernel takes method watertight only (the others decide on rounded constructions there)");
    return spec::evaluate_or_implicit(kernel, [&](const auto& k, auto& conv) {
      return answer_json(answer_of(k, scene_of(in, method, conv).first_hit(ray_of(ri, conv)), Constructions::strict));
    });
  }
  template <class K, class T>
  static Answer answer_of(const K& k, const FirstHit<T>& h, Constructions how) {
    Answer a;
    a.hit = h.hit;
    if (!h.hit) return a;
    a.primitive = h.primitive;
    a.t = rational(k, h.t, how);
    a.point = rational_point(k, h.point, how);
    if constexpr (!K::exact_constructions) a.error = rational_point(k, Point3<T>{h.error.x, h.error.y, h.error.z}, how);
    return a;
  }
  // The kernel's answer comes from its BVH (so the op also checks the BVH's box filter: a
  // box skipped wrongly is a wrong first hit).
  template <Kernel K>
  Answer run(const K& k, const double* c) const {
    return answer_of(k, raycases::leak_scene(k, c, RayMethod::watertight).first_hit(leak_ray(k, c)), Constructions::when_finite);
  }
  // The reference: a brute-force scan of every triangle by the exact method, with t and the
  // point on the case's own line (the reference kernel may run a stabler copy of it).
  Answer reference(const double* c) const {
    require_leak_case(c);
    Answer a;
    raycases::with_reference_kernel(c, [&](const auto& rk, const double* rc) {
      const auto r = raycases::leak_scene(rk, rc, RayMethod::exact, Traversal::scan).first_hit(leak_ray(rk, rc));
      a.hit = r.hit;
      a.primitive = r.primitive;
      return 0;
    });
    if (!a.hit) return Answer{};
    const auto t = polygon_plane_t(c, a.primitive);
    if (!t) throw Error(ErrorCode::degenerate, "first_hit: the reference hit a polygon in the line's own plane");
    a.t = *t;
    a.point = Point3<mpq_class>{mpq_class(c[2] + *t * c[5]), mpq_class(c[3] + *t * c[6]), mpq_class(c[4] + *t * c[7])};
    return a;
  }
  json answer_json(const Answer& a) const {
    json j = {{"hit", a.hit}, {"primitive", nullptr}, {"t", nullptr}, {"point", nullptr}};
    if (!a.hit) return j;
    j["primitive"] = a.primitive;
    if (a.t) j["t"] = io::coordinate(*a.t);
    if (a.point) j["point"] = point_json(*a.point);
    if (a.error) j["error"] = point_json(*a.error);
    return j;
  }
  Answer parse_answer(const json& j) const {
    Answer a;
    a.hit = answer_bool(j, "hit");
    if (!a.hit) return a;
    a.primitive = answer_count(j, "primitive");
    if (const json& t = spec::answer_member(j, "t"); !t.is_null()) a.t = io::parse_number(t, "answer.t");
    if (const json& p = spec::answer_member(j, "point"); !p.is_null()) a.point = answer_point(j, "point");
    return a;
  }
  // Wrong when hit and miss differ, or when the chosen polygon's plane meets the exact line
  // at another t than the exact first hit (polygons around a shared vertex or edge meet it
  // at the same t, so any of them is right there).
  std::uint32_t judge(const double* c, const Answer& got, const Answer& exact) const {
    if (got.hit != exact.hit) return tags.bit(tags::wrong_first_hit);
    if (!got.hit) return 0;
    const auto t = polygon_plane_t(c, got.primitive);
    return t && t == exact.t ? 0u : tags.bit(tags::wrong_first_hit);
  }
  std::uint32_t error_mask(const Error&) const { return tags.bit(tags::wrong_first_hit); }
  // The exact kernels' watertight tie-breaks are not judged against the scan's (no
  // guarantee: measured only).
  std::uint32_t exact_guarantee(const double*) const { return 0; }
  // libFuzzer: the implicit kernel answers what the exact kernel answers (the same hit,
  // primitive, t and point, as rationals, in the eval answer; the same error, if any).
  std::optional<std::string> invariant_violation(const double* c) const {
    if (!raycases::leak_case_valid(c)) return std::nullopt;  // a case no generator made: nothing to check
    const auto key = [&](const Answer& a) { return answer_json(a).dump(); };
    const auto ex = spec::attempt([&] { return key(run(ExactKernel{}, c)); });
    const auto im = spec::attempt([&] { return key(run(ImplicitKernel{}, c)); });
    if (ex != im) return std::string("differs from the implicit kernel's answer");
    return std::nullopt;
  }
};

// --- visible ---------------------------------------------------------------------------------

BumpPolicy policy_of(io::Args& a) {
  const json& p = a.param("policy");
  if (!p.is_string()) throw Error(ErrorCode::bad_argument, a.name("policy") + ": expected none, absolute, relative, normal, error-bound or ulp");
  return parse_bump_policy(p.get<std::string>());
}

// The epsilon of a bump policy: required by the policies that use one, 0 otherwise.
mpq_class epsilon_of(io::Args& a, BumpPolicy p) {
  if (!a.has("epsilon")) {
    if (uses_epsilon(p)) throw Error(ErrorCode::bad_argument, a.name("epsilon") + ": the " + std::string(to_string(p)) + " policy needs an epsilon");
    a.consume("epsilon");
    return 0;
  }
  const mpq_class e = io::parse_number(a.param("epsilon"), a.name("epsilon"));
  if (sgn(e) < 0) throw Error(ErrorCode::bad_argument, a.name("epsilon") + ": must not be negative");
  return e;
}

std::optional<std::vector<mpq_class>> optional_vector(io::Args& a, std::string_view key) {
  const json* v = a.optional_input(key);
  if (!v) return std::nullopt;
  return io::parse_coordinates(*v, 3, a.name(key));
}

struct VisibleSpec : LeakCaseSpec {
  using Answer = bool;
  static constexpr auto tags = spec::tag_table(tags::edge_leak);

  std::string name() const { return "visible"; }
  // run() and eval compile under the implicit kernel: without bumps every decision of V is
  // orient3d_exact or a coordinate comparison on input points (the scene's vertices, p and
  // q), so it answers what exact answers (invariant_violation). A bumped end is a
  // constructed point: eval refuses bump policies other than none under implicit.
  static constexpr bool implicit_points = true;
  bool supports_kernel(const KernelSpec&) const { return true; }
  std::string summary() const { return "V(p, q): no scene point on the open segment between the bumped ends; tested on segments through closed meshes"; }
  spec::Metadata metadata() const { return ray_metadata(true); }  // watertight in every kernel
  json request(const double* c) const {
    return {{"scene", leak_scene_json(c)}, {"p", hex_point(c + 2, 3)}, {"q", leak_far_end_json(c)}, {"bump", {{"policy", "none"}}}};
  }
  json example() const {
    return {{"scene", {{"triangles", {{{-1, -1, 1}, {1, -1, 1}, {0, 1, 1}}}}}},
            {"p", {0, 0, 0}},
            {"q", {0, 0, 2}},
            {"bump", {{"policy", "none"}}}};
  }
  json eval(io::Args& req, const KernelSpec& kernel) const {
    // V(p, q) is decided by closed segment-triangle tests (RayScene::visible): no ray
    // method applies, and "method" is not a key of this op.
    const io::SceneInput in = scene_input(req);
    const auto pc = io::parse_coordinates(req.input("p"), 3, "p");
    const auto qc = io::parse_coordinates(req.input("q"), 3, "q");
    BumpPolicy policy = BumpPolicy::none;
    mpq_class eps = 0;
    std::optional<std::vector<mpq_class>> normal_p, normal_q, error_p, error_q;
    if (req.has("bump")) {
      if (!req.input("bump").is_object())
        throw Error(ErrorCode::bad_argument, "bump: expected {\"policy\": \"none|absolute|relative|normal|error-bound|ulp\", \"epsilon\": e}");
      io::Args& bump = req.object("bump");
      policy = policy_of(bump);
      eps = epsilon_of(bump, policy);
      normal_p = optional_vector(bump, "normal_p"), normal_q = optional_vector(bump, "normal_q");
      error_p = optional_vector(bump, "error_p"), error_q = optional_vector(bump, "error_q");
    } else {
      req.consume("bump");
      req.echo("bump", {{"policy", "none"}});
    }
    if (kernel.family == KernelFamily::implicit && policy != BumpPolicy::none)
      throw Error(ErrorCode::bad_argument, "visible: the implicit kernel takes bump policy none only (a bumped end is a constructed point, which it does not represent yet)");
    return spec::evaluate_or_implicit(kernel, [&](const auto& k, auto& conv) {
      using FT = typename std::decay_t<decltype(k)>::FT;
      const auto scene = scene_of(in, RayMethod::exact, conv);
      SegmentEnd<FT> pe, qe;
      if (normal_p) pe.normal = conv.vector3(*normal_p);
      if (normal_q) qe.normal = conv.vector3(*normal_q);
      if (error_p) pe.error = conv.vector3(*error_p);
      if (error_q) qe.error = conv.vector3(*error_q);
      return answer_json(scene.visible(conv.point3(pc), conv.point3(qc), policy, conv(eps), pe, qe));
    });
  }
  template <Kernel K>
  bool run(const K& k, const double* c) const {
    const auto& s = raycases::leak_scene(k, c, RayMethod::watertight);
    return s.visible(leak_point(k, {c[2], c[3], c[4]}), leak_point(k, leak_far_end(c)), BumpPolicy::none, k.zero());
  }
  // V by exact predicates on the case as given (closed triangles; see RayScene::visible).
  bool reference(const double* c) const {
    require_leak_case(c);
    const FilteredKernel f;
    return raycases::leak_scene(f, c, RayMethod::exact).visible(Point3<double>{c[2], c[3], c[4]}, leak_far_end(c), BumpPolicy::none, 0.0);
  }
  // The same V through a BSP tree of the mesh's polygons under the exact kernel (what
  // bsp_visible answers): an independent algorithm for the same definition.
  static bool bsp_reference(const double* c) {
    const auto [kind, sc] = raycases::leak_mesh_id(c);
    thread_local std::map<std::pair<int, int>, BspTree<ExactKernel>> trees;  // one tree per mesh
    auto it = trees.find({kind, sc});
    if (it == trees.end()) {
      const auto& m = raycases::leak_mesh(kind, sc);
      Scene<mpq_class> scene;
      for (const auto& f : m.faces) {
        Polygon3<mpq_class> poly;
        for (std::size_t i : f) poly.push_back({m.points[i][0], m.points[i][1], m.points[i][2]});
        scene.polygons.push_back(std::move(poly));
      }
      it = trees.emplace(std::pair<int, int>{kind, sc}, BspTree<ExactKernel>(ExactKernel{}, scene, BspOptions{})).first;
    }
    const auto q = leak_far_end(c);
    return it->second.visible({c[2], c[3], c[4]}, {q.x, q.y, q.z});
  }
  json answer_json(bool visible) const { return {{"visible", visible}}; }
  bool parse_answer(const json& j) const { return answer_bool(j, "visible"); }
  // A segment seen as clear that the exact V blocks leaked through the mesh.
  std::uint32_t judge(const double*, bool got, bool exact) const { return got && !exact ? tags.bit(tags::edge_leak) : 0u; }
  std::uint32_t error_mask(const Error&) const { return tags.bit(tags::edge_leak); }
  std::uint32_t exact_guarantee(const double* c) const {
    return raycases::leak_case_stable(c) && leak_far_end_close(c) ? tags.bit(tags::edge_leak) : 0u;
  }
  // libFuzzer: visible and bsp_visible agree under exact, and the implicit kernel answers
  // what the exact kernel answers.
  std::optional<std::string> invariant_violation(const double* c) const {
    if (!raycases::leak_case_valid(c)) return std::nullopt;  // a case no generator made: nothing to check
    if (reference(c) != bsp_reference(c)) return std::string("disagrees with bsp_visible (V through a BSP tree)");
    const auto ex = spec::attempt([&] { return run(ExactKernel{}, c); });
    const auto im = spec::attempt([&] { return run(ImplicitKernel{}, c); });
    if (ex != im) return std::string("differs from the implicit kernel's answer");
    return std::nullopt;
  }
};

// --- depth_complexity, quantitative_invisibility ----------------------------------------------

struct DepthComplexitySpec : CountSpec {
  std::string name() const { return "depth_complexity"; }
  std::string summary() const { return "how many triangles a ray crosses (backfaces counted or ignored); front faces of rays through closed meshes"; }
  spec::Metadata metadata() const { return ray_metadata(true); }  // watertight in every kernel
  json request(const double* c) const {
    json r = mesh_request(c);
    r["backfaces"] = "ignore";
    return r;
  }
  json example() const {
    return {{"scene", {{"triangles", {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 0, 1}, {0, 1, 1}, {1, 0, 1}}}}}},
            {"origin", {0.25, 0.25, 2}},
            {"direction", {0, 0, -1}},
            {"backfaces", "ignore"}};
  }
  json eval(io::Args& req, const KernelSpec& kernel) const { return depth_complexity_answer(req, kernel, std::nullopt); }
  template <class K>
  static std::size_t count(const K& k, const double* c, RayMethod m) {
    return raycases::leak_scene(k, c, m).depth_complexity(leak_ray(k, c), Backfaces::ignore);
  }
  template <Kernel K>
  std::size_t run(const K& k, const double* c) const { return count(k, c, RayMethod::watertight); }
  std::size_t reference(const double* c) const {
    require_leak_case(c);
    return raycases::with_reference_kernel(c, [&](const auto& rk, const double* rc) { return count(rk, rc, RayMethod::exact); });
  }
  std::uint32_t exact_guarantee(const double* c) const { return stable_guarantee(raycases::leak_case_stable(c)); }
};

struct QuantitativeInvisibilitySpec : CountSpec {
  std::string name() const { return "quantitative_invisibility"; }
  std::string summary() const { return "the number of surface crossings strictly between a and b, on segments through closed meshes"; }
  spec::Metadata metadata() const { return ray_metadata(true); }  // watertight in every kernel
  json request(const double* c) const { return {{"scene", leak_scene_json(c)}, {"a", hex_point(c + 2, 3)}, {"b", leak_far_end_json(c)}}; }
  json example() const {
    return {{"scene", {{"triangles", {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 0, 1}, {1, 0, 1}, {0, 1, 1}}}}}},
            {"a", {0.25, 0.25, 2}},
            {"b", {0.25, 0.25, -1}}};
  }
  json eval(io::Args& req, const KernelSpec& kernel) const {
    const io::SceneInput in = scene_input(req);
    const auto ac = io::parse_coordinates(req.input("a"), 3, "a");
    const auto bc = io::parse_coordinates(req.input("b"), 3, "b");
    const Backfaces backfaces = backfaces_of(req);
    const RayMethod method = method_of(req);
    return spec::evaluate(kernel, [&](const auto&, auto& conv) {
      const auto scene = scene_of(in, method, conv);
      return answer_json(scene.quantitative_invisibility(conv.point3(ac), conv.point3(bc), backfaces));
    });
  }
  template <class K>
  static std::size_t count(const K& k, const double* c, RayMethod m) {
    return raycases::leak_scene(k, c, m).quantitative_invisibility(leak_point(k, {c[2], c[3], c[4]}), leak_point(k, leak_far_end(c)));
  }
  template <Kernel K>
  std::size_t run(const K& k, const double* c) const { return count(k, c, RayMethod::watertight); }
  std::size_t reference(const double* c) const {
    require_leak_case(c);
    return count(FilteredKernel{}, c, RayMethod::exact);
  }
  std::uint32_t exact_guarantee(const double* c) const {
    return stable_guarantee(raycases::leak_case_stable(c) && leak_far_end_close(c));
  }
};

// --- spawned rays: bump and spawn_<policy> -------------------------------------------------------

// The epsilon each spawn op uses for the policies that take one (typical scene values).
double spawn_epsilon(BumpPolicy p) {
  switch (p) {
    case BumpPolicy::absolute: return 1e-4;
    case BumpPolicy::relative: return 0x1p-20;
    case BumpPolicy::normal: return 1e-4;
    default: return 0;
  }
}

// spawn_<policy>: pbrt's Reintersect test for one policy, plus a parallel occluder. Eval
// answers the primary hit, the bumped origin, and whether the spawned ray hits the triangle
// and the occluder.
struct SpawnSpec {
  using Answer = raycases::SpawnOutcome;
  static constexpr std::size_t case_size = raycases::spawn_case_size;
  static constexpr auto tags = spec::tag_table(tags::self_hit, tags::occluder_skipped);
  BumpPolicy policy = BumpPolicy::none;

  SpawnSpec() = default;
  explicit SpawnSpec(BumpPolicy p) : policy(p) {}
  std::string name() const {
    std::string n = "spawn_" + std::string(to_string(policy));
    std::replace(n.begin(), n.end(), '-', '_');
    return n;
  }
  std::string summary() const {
    std::string s = "rays spawned from hit points (coordinates 1e-8..1e8) with the " + std::string(to_string(policy)) + " bump";
    if (uses_epsilon(policy)) s += " (epsilon " + json(spawn_epsilon(policy)).dump() + ")";
    return s + ": do they hit their own triangle, or skip a parallel occluder a few ulps away";
  }
  spec::Metadata metadata() const { return ray_metadata(false); }
  std::vector<std::string> families() const { return {"random", "multiscale", "far-from-origin"}; }
  void generate(std::size_t family, Rng& rng, double* c) const { raycases::generate_spawn(rng, static_cast<int>(family), c); }
  json request(const double* c) const {
    const auto occ = raycases::spawn_occluder(c);
    return {{"triangle", hex_points(c, 3, 3)},
            {"origin", hex_point(c + 9, 3)},
            {"direction", hex_point(c + 12, 3)},
            {"spawn_direction", hex_point(c + 15, 3)},
            {"occluder", hex_points(occ.data(), 3, 3)}};
  }
  json example() const {
    const std::array<double, raycases::spawn_case_size> c = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0.25, 0.25, 1, 0, 0, -1, 0.5, 0.25, 1, 4};
    return request(c.data());
  }
  json eval(io::Args& req, const KernelSpec& kernel) const {
    const auto tp = io::parse_points(req.input("triangle"), 3, 3, "triangle");
    const auto op = io::parse_points(req.input("occluder"), 3, 3, "occluder");
    const RayInput ri = ray_input(req);
    const auto wc = io::parse_coordinates(req.input("spawn_direction"), 3, "spawn_direction");
    return spec::evaluate(kernel, [&](const auto& k, auto& conv) {
      using K = std::decay_t<decltype(k)>;
      using FT = typename K::FT;
      const Triangle3<FT> tri{conv.point3(tp[0]), conv.point3(tp[1]), conv.point3(tp[2])};
      const Triangle3<FT> occ{conv.point3(op[0]), conv.point3(op[1]), conv.point3(op[2])};
      const RayScene<K> scene(k, std::vector<SceneTriangle<FT>>{{tri, 0}}, {RayMethod::watertight, Traversal::scan});
      const auto h = scene.first_hit(ray_of(ri, conv));
      Answer a;
      a.valid = h.hit;
      if (!h.hit) return answer_json(a);
      const auto w = conv.vector3(wc);
      const Point3<FT> o = bump_origin(k, SurfacePoint<FT>{h.point, h.normal, h.error}, w, BumpOptions<FT>{policy, k.number(spawn_epsilon(policy))});
      const Ray3<FT> spawned{o, w, {}};
      a.point = rational_point(k, h.point);
      a.origin = rational_point(k, o);
      a.self_hit = ray_triangle(k, spawned, tri, {RayMethod::watertight}).hit;
      a.occluder_hit = ray_triangle(k, spawned, occ, {RayMethod::watertight}).hit;
      return answer_json(a);
    });
  }
  template <Kernel K>
  Answer run(const K& k, const double* c) const { return raycases::run_spawn(k, c, policy, spawn_epsilon(policy)); }
  // The same policy in exact arithmetic; a case whose exact primary ray misses spawns no
  // ray, and nothing is judged on it.
  Answer reference(const double* c) const {
    if (!raycases::spawn_case_ok(c)) throw Error(ErrorCode::bad_argument, "not a spawn case (finite coordinates, a gap exponent in [0, 60])");
    Answer r = raycases::spawn_reference(c, policy, spawn_epsilon(policy));
    if (!r.valid) throw Error(ErrorCode::degenerate, "the exact primary ray misses the triangle: no ray is spawned");
    return r;
  }
  json answer_json(const Answer& a) const {
    json j = {{"hit", a.valid}};
    if (!a.valid) return j;
    j["point"] = point_json(a.point);
    j["origin"] = point_json(a.origin);
    j["self_hit"] = a.self_hit;
    j["occluder_hit"] = a.occluder_hit;
    return j;
  }
  Answer parse_answer(const json& j) const {
    Answer a;
    a.valid = answer_bool(j, "hit");
    if (!a.valid) return a;
    a.self_hit = answer_bool(j, "self_hit");
    a.occluder_hit = answer_bool(j, "occluder_hit");
    a.point = answer_point(j, "point");
    a.origin = answer_point(j, "origin");
    return a;
  }
  // A kernel whose primary ray missed spawned nothing: nothing to judge.
  std::uint32_t judge(const double*, const Answer& got, const Answer& exact) const {
    if (!got.valid) return 0;
    std::uint32_t m = 0;
    if (got.self_hit) m |= tags.bit(tags::self_hit);
    if (exact.occluder_hit && !got.occluder_hit) m |= tags.bit(tags::occluder_skipped);
    return m;
  }
  std::uint32_t error_mask(const Error&) const { return tags.bit(tags::self_hit); }
  // Exact kernels never self-hit; whether they skip the occluder is the policy's own doing.
  std::uint32_t exact_guarantee(const double*) const { return tags.bit(tags::self_hit); }
};

// bump: the bumped origin of a point (eval); its cases are the error-bound spawn test, and
// they replay as spawn_error_bound requests (whose answers bump's judge reads).
struct BumpSpec : SpawnSpec {
  BumpSpec() : SpawnSpec(BumpPolicy::error_bound) {}
  std::string name() const { return "bump"; }
  std::string summary() const { return "the origin of a ray leaving a surface point, offset by a bumping policy (differential: error-bound on spawned rays)"; }
  json request(const double* c) const {
    json r = SpawnSpec::request(c);
    r["op"] = SpawnSpec::name();
    return r;
  }
  json example() const { return {{"policy", "normal"}, {"point", {1, 2, 3}}, {"normal", {0, 0, 2}}, {"epsilon", 0.125}}; }
  json eval(io::Args& req, const KernelSpec& kernel) const {
    const BumpPolicy p = policy_of(req);
    const auto pc = io::parse_coordinates(req.input("point"), 3, "point");
    const auto nc = io::parse_coordinates(req.input("normal"), 3, "normal");
    const auto wc = optional_vector(req, "direction"), ec = optional_vector(req, "error");
    const mpq_class eps = epsilon_of(req, p);
    return spec::evaluate(kernel, [&](const auto& k, auto& conv) {
      using FT = typename std::decay_t<decltype(k)>::FT;
      const auto pt = conv.point3(pc);
      const auto n = conv.vector3(nc);
      const auto w = wc ? conv.vector3(*wc) : n;
      const Vector3<FT> zero{k.zero(), k.zero(), k.zero()};
      const auto err = ec ? conv.vector3(*ec) : zero;
      return json{{"point", point_json(k, bump_origin(k, SurfacePoint<FT>{pt, n, err}, w, BumpOptions<FT>{p, conv(eps)}))}};
    });
  }
};

}  // namespace

namespace {

struct CramerAnswer {
  bool hit;
  mpq_class t;
};

// Cramer's rule on the case's rationals, nullopt where it is not strict (see ray_ops.hpp).
std::optional<CramerAnswer> cramer_reference(const double* c) {
  using V = Vector3<mpq_class>;
  auto vec = [&](const double* p) { return V{mpq_class(p[0]), mpq_class(p[1]), mpq_class(p[2])}; };
  auto det3 = [](const V& a, const V& b, const V& e) {  // a . (b x e), written out
    return mpq_class(a.x * (b.y * e.z - b.z * e.y) - a.y * (b.x * e.z - b.z * e.x) + a.z * (b.x * e.y - b.y * e.x));
  };
  const V o = vec(c), d = vec(c + 3), a = vec(c + 6), b = vec(c + 9), cc = vec(c + 12);
  if (sgn(d.x) == 0 && sgn(d.y) == 0 && sgn(d.z) == 0) return std::nullopt;  // a zero direction is an error, checked elsewhere
  const V e1{b.x - a.x, b.y - a.y, b.z - a.z}, e2{cc.x - a.x, cc.y - a.y, cc.z - a.z}, s{o.x - a.x, o.y - a.y, o.z - a.z};
  const V nd{-d.x, -d.y, -d.z};
  const mpq_class D = det3(e1, e2, nd);
  if (sgn(D) == 0) return std::nullopt;  // parallel to the plane, or a degenerate triangle
  const mpq_class u = det3(s, e2, nd) / D, v = det3(e1, s, nd) / D, t = det3(e1, e2, s) / D;
  const mpq_class w = 1 - u - v;
  if (sgn(u) == 0 || sgn(v) == 0 || sgn(w) == 0 || sgn(t) == 0) return std::nullopt;  // a tie-break decides
  return CramerAnswer{sgn(u) > 0 && sgn(v) > 0 && sgn(w) > 0 && sgn(t) > 0, t};
}

}  // namespace

std::optional<bool> ray_triangle_reference_hit(const double* c) {
  const auto r = cramer_reference(c);
  return r ? std::optional<bool>(r->hit) : std::nullopt;
}

std::optional<std::string> ray_triangle_reference_violation(const double* c) {
  const auto want = cramer_reference(c);
  if (!want) return std::nullopt;
  const ExactKernel k;
  auto pt = [&](const double* p) { return Point3<mpq_class>{k.number(p[0]), k.number(p[1]), k.number(p[2])}; };
  const RayMethod m = ray_triangle_method(c);
  const auto h = ray_triangle(k, Ray3<mpq_class>{pt(c), Vector3<mpq_class>{k.number(c[3]), k.number(c[4]), k.number(c[5])}, {}},
                              Triangle3<mpq_class>{pt(c + 6), pt(c + 9), pt(c + 12)}, {m});
  const std::string method(to_string(m));
  if (h.hit != want->hit)
    return method + (want->hit ? " misses a ray that crosses the triangle's interior" : " hits a ray that misses the triangle");
  if (want->hit && h.t != want->t) return method + " hits at t = " + h.t.get_str() + ", the reference at t = " + want->t.get_str();
  return std::nullopt;
}

void add_ray_ops(std::vector<OpPtr>& ops) {
  ops.push_back(make_spec_op<RayTriangleSpec>());
  ops.push_back(make_spec_op<FirstHitSpec>());
  ops.push_back(make_spec_op<VisibleSpec>());
  ops.push_back(make_spec_op<DepthComplexitySpec>());
  ops.push_back(make_spec_op<QuantitativeInvisibilitySpec>());
  ops.push_back(make_spec_op<BumpSpec>());
  for (RayMethod m : {RayMethod::moller_trumbore, RayMethod::watertight, RayMethod::exact}) ops.push_back(make_spec_op(LeakSpec(m)));
  for (BumpPolicy p : all_bump_policies) ops.push_back(make_spec_op(SpawnSpec(p)));
}

}  // namespace sightline
