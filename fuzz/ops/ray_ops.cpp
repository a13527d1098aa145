// Ray casting and bumping as differential-oracle ops. Every op answers eval requests with
// any kernel and method; the differential ops compare with the exact kernel (not filtered:
// hit points, t and bumped origins are constructions, which filtered rounds).
#include <sightline/fuzz/ops/ray_ops.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <string>

#include <sightline/fuzz/engine/json_io.hpp>
#include <sightline/fuzz/engine/limits.hpp>
#include <sightline/fuzz/engine/scene_io.hpp>
#include <sightline/fuzz/engine/svg.hpp>
#include <sightline/fuzz/engine/with_kernel.hpp>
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

const std::string kSection = "Rays and visibility";

json hex_point(const double* c) { return json::array({hexfloat(c[0]), hexfloat(c[1]), hexfloat(c[2])}); }

template <class K>
json point_json(const K& k, const Point3<typename K::FT>& p) {
  return json::array({io::coordinate(k.to_rational(p.x)), io::coordinate(k.to_rational(p.y)), io::coordinate(k.to_rational(p.z))});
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

// Runs f(k) for the kernel and returns its answer with "inexact_input" when conversions rounded.
template <class F>
json with_converter(const KernelSpec& kernel, F&& f) {
  return with_kernel(kernel, [&](const auto& k) {
    io::Converter<std::decay_t<decltype(k)>> conv{k};
    json answer = f(conv);
    if (conv.inexact) answer["inexact_input"] = true;
    return answer;
  });
}

// --- Op base: the shared plumbing --------------------------------------------------------

class RayOp : public Op {
 public:
  std::string section() const override { return kSection; }
  // What libFuzzer asserts: the exact kernel never shows the tags in exact_guarantee().
  int check_invariants(const double* c) const override {
    std::uint32_t mask = 0;
    differential(KernelSpec{KernelFamily::exact, 0}, c, 1, &mask);
    if ((mask & exact_guarantee(c)) != 0) {
      std::fprintf(stderr, "sightline invariant violated: %s under exact on %s\n", name().c_str(), case_request(c).dump().c_str());
      std::abort();
    }
    return inexact_disagreements(c);
  }

 protected:
  virtual std::uint32_t exact_guarantee(const double*) const { return 0; }
  // How many of float and double disagree with the reference on the case (counted, not asserted).
  int inexact_disagreements(const double* c) const {
    int disagreements = 0;
    for (const auto k : {KernelFamily::float_, KernelFamily::double_}) {
      std::uint32_t mask = 0;
      differential(KernelSpec{k, 0}, c, 1, &mask);
      disagreements += mask != 0;
    }
    return disagreements;
  }
};

// --- ray_triangle --------------------------------------------------------------------------

// Case: origin (3), direction (3), triangle (9), method (0, 1, 2).
class RayTriangleOp final : public RayOp {
 public:
  std::string name() const override { return "ray_triangle"; }
  std::string summary() const override { return "does the ray (t > 0) hit the triangle, and at which t (moller-trumbore, watertight or exact)"; }
  json eval(io::Args& req, const KernelSpec& kernel) const override {
    const RayInput ri = ray_input(req);
    const auto pts = io::parse_points(req.input("triangle"), 3, 3, "triangle");
    const RayMethod method = method_of(req);
    return with_converter(kernel, [&](auto& conv) {
      const auto& k = conv.k;
      using FT = typename std::decay_t<decltype(k)>::FT;
      const auto ray = ray_of(ri, conv);
      const Triangle3<FT> tri{conv.point3(pts[0]), conv.point3(pts[1]), conv.point3(pts[2])};
      const auto h = ray_triangle(k, ray, tri, {method});
      json a = {{"hit", h.hit}, {"t", nullptr}};
      if (h.hit) a["t"] = io::coordinate(k.to_rational(h.t));
      return a;
    });
  }
  json example_request() const override {
    return {{"method", "watertight"}, {"origin", {0.25, 0.25, 1}}, {"direction", {0, 0, -1}}, {"triangle", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}}};
  }
  std::size_t case_size() const override { return 16; }
  std::vector<std::string> families() const override { return {"random", "through-vertex", "through-edge"}; }
  std::vector<std::string> tags() const override { return {std::string(tags::wrong_first_hit.id)}; }
  void generate(std::size_t family, Rng& rng, double* c) const override {
    if (family == 0) {
      gen::uniform_coordinates(rng, c, 15);
    } else {
      const gen::RayCase r = gen::ray_through_feature(rng, family == 2);
      c[0] = r.origin.x, c[1] = r.origin.y, c[2] = r.origin.z, c[3] = r.direction.x, c[4] = r.direction.y, c[5] = r.direction.z;
      for (int v = 0; v < 3; ++v) c[6 + 3 * v] = r.triangle[v].x, c[7 + 3 * v] = r.triangle[v].y, c[8 + 3 * v] = r.triangle[v].z;
    }
    c[15] = static_cast<double>(rng.uniform_int(0, 2));
  }
  static RayMethod case_method(const double* c) {
    return c[15] == 0 ? RayMethod::moller_trumbore : (c[15] == 1 ? RayMethod::watertight : RayMethod::exact);
  }
  template <class K>
  static int run(const K& k, const double* c) {  // -1 no answer, 0 miss, 1 hit
    using FT = typename K::FT;
    auto pt = [&](const double* p) { return Point3<FT>{k.number(p[0]), k.number(p[1]), k.number(p[2])}; };
    const Ray3<FT> ray{pt(c), Vector3<FT>{k.number(c[3]), k.number(c[4]), k.number(c[5])}, {}};
    return ray_triangle(k, ray, Triangle3<FT>{pt(c + 6), pt(c + 9), pt(c + 12)}, {case_method(c)}).hit ? 1 : 0;
  }
  void differential(const KernelSpec& kernel, const double* cases, std::size_t n, std::uint32_t* masks) const override {
    with_kernel(kernel, [&](const auto& k) {
      for (std::size_t i = 0; i < n; ++i) {
        const double* c = cases + i * 16;
        int want;
        try {
          want = run(ExactKernel{}, c);
        } catch (const Error&) {
          masks[i] = 0;  // no exact answer (a zero direction): nothing to compare
          continue;
        }
        try {
          masks[i] = run(k, c) != want ? 1u : 0u;
        } catch (const Error&) {
          masks[i] = 1u;
        }
      }
    });
  }
  json case_request(const double* c) const override {
    return {{"op", name()}, {"method", std::string(to_string(case_method(c)))}, {"origin", hex_point(c)}, {"direction", hex_point(c + 3)},
            {"triangle", json::array({hex_point(c + 6), hex_point(c + 9), hex_point(c + 12)})}};
  }
  // libFuzzer: the exact kernel against the independent Cramer's-rule reference (comparing
  // the exact kernel with itself, as differential() would, could never fail).
  int check_invariants(const double* c) const override {
    if (const auto v = ray_triangle_reference_violation(c)) {
      std::fprintf(stderr, "sightline invariant violated: %s under exact on %s: %s\n", name().c_str(), case_request(c).dump().c_str(),
                   v->c_str());
      std::abort();
    }
    return inexact_disagreements(c);
  }
};

// --- closed-mesh leak cases (first_hit, visible, depth_complexity, quantitative_invisibility, leak_*) ---

enum : std::uint32_t { kLeak = 1u, kDouble = 2u };

// The leak-case scene as an eval request scene (the mesh's polygons, hex floats).
json leak_scene_json(const double* c) {
  const auto [kind, s] = raycases::leak_mesh_id(c);
  const auto& m = raycases::leak_mesh(kind, s);
  json polys = json::array();
  for (const auto& f : m.faces) {
    json poly = json::array();
    for (std::size_t i : f) poly.push_back(hex_point(m.points[i].data()));
    polys.push_back(poly);
  }
  return {{"polygons", polys}};
}

// The far end of the segment through the mesh: origin + 2^k direction, far past the mesh.
Point3<double> leak_far_end(const double* c) {
  const int s = raycases::leak_mesh_id(c).second;
  const double d = std::max({std::fabs(c[5]), std::fabs(c[6]), std::fabs(c[7])});
  const double reach = std::ldexp(1.0, s + 5) + 2 * std::max({std::fabs(c[2]), std::fabs(c[3]), std::fabs(c[4])});
  // For a tiny d the quotient overflows, and ilogb(inf) + 1 would overflow an int.
  const double ratio = reach / d;
  const int e = std::isfinite(ratio) ? std::ilogb(ratio) : std::ilogb(reach) - std::ilogb(d);
  const double t = std::ldexp(1.0, e + 1);
  return {c[2] + t * c[5], c[3] + t * c[6], c[4] + t * c[7]};
}

// Whether the segment (o, leak_far_end) stays on the case's line to within 2^(s-22) over
// the mesh: between o and q it is at most |fl(q) - q| <= 2^-53 |q| away, so the stability
// of the case's line (raycases::leak_case_stable) carries over to the segment's.
bool leak_far_end_close(const double* c) {
  const auto q = leak_far_end(c);
  const double m = std::max({std::fabs(q.x), std::fabs(q.y), std::fabs(q.z)});
  return std::isfinite(m) && m * 0x1p-52 <= std::ldexp(1.0, raycases::leak_mesh_id(c).second - 22);
}

const std::vector<std::string> kLeakFamilies = {"random", "through-vertex", "through-edge"};

// Ops whose differential runs on leak cases (raycases::leak_case_size doubles).
class LeakCaseOp : public RayOp {
 public:
  std::size_t case_size() const override { return raycases::leak_case_size; }
  std::vector<std::string> families() const override { return kLeakFamilies; }
  void generate(std::size_t family, Rng& rng, double* c) const override { raycases::generate_leak(rng, static_cast<int>(family), c); }
  void differential(const KernelSpec& kernel, const double* cases, std::size_t n, std::uint32_t* masks) const override {
    with_kernel(kernel, [&](const auto& k) {
      for (std::size_t i = 0; i < n; ++i) {
        const double* c = cases + i * raycases::leak_case_size;
        masks[i] = 0;
        if (!raycases::leak_case_valid(c)) continue;  // a malformed replayed case: no answer to compare
        try {
          masks[i] = compare(k, c);
        } catch (const Error&) {
          masks[i] = kLeak;  // no answer: counted as a leak (the ray got nowhere)
        }
      }
    });
  }
  json mesh_request(const double* c) const {
    return {{"op", name()}, {"scene", leak_scene_json(c)}, {"origin", hex_point(c + 2)}, {"direction", hex_point(c + 5)}};
  }

 protected:
  virtual std::uint32_t compare_double(const DoubleKernel& k, const double* c) const = 0;
  // One dispatch per kernel type (templates cannot be virtual): run<K> calls compare(k, c),
  // which calls the compare_* override for K.
  template <class K>
  std::uint32_t compare(const K& k, const double* c) const;
  virtual std::uint32_t compare_float(const FloatKernel&, const double*) const = 0;
  virtual std::uint32_t compare_filtered(const FilteredKernel&, const double*) const = 0;
  virtual std::uint32_t compare_exact(const ExactKernel&, const double*) const = 0;
  virtual std::uint32_t compare_mpfr(const MpfrKernel&, const double*) const = 0;
  virtual std::uint32_t compare_epick(const CgalEpickKernel&, const double*) const = 0;
  virtual std::uint32_t compare_epeck(const CgalEpeckKernel&, const double*) const = 0;
};

template <class K>
std::uint32_t LeakCaseOp::compare(const K& k, const double* c) const {
  if constexpr (std::is_same_v<K, FloatKernel>) return compare_float(k, c);
  else if constexpr (std::is_same_v<K, DoubleKernel>) return compare_double(k, c);
  else if constexpr (std::is_same_v<K, FilteredKernel>) return compare_filtered(k, c);
  else if constexpr (std::is_same_v<K, ExactKernel>) return compare_exact(k, c);
  else if constexpr (std::is_same_v<K, MpfrKernel>) return compare_mpfr(k, c);
  else if constexpr (std::is_same_v<K, CgalEpickKernel>) return compare_epick(k, c);
  else return compare_epeck(k, c);
}

// CRTP: Derived::mask(k, c) gives the outcome mask; this fills in the compare_* overrides.
template <class Derived>
class LeakCaseOpT : public LeakCaseOp {
 protected:
  std::uint32_t compare_float(const FloatKernel& k, const double* c) const override { return self().mask(k, c); }
  std::uint32_t compare_double(const DoubleKernel& k, const double* c) const override { return self().mask(k, c); }
  std::uint32_t compare_filtered(const FilteredKernel& k, const double* c) const override { return self().mask(k, c); }
  std::uint32_t compare_exact(const ExactKernel& k, const double* c) const override { return self().mask(k, c); }
  std::uint32_t compare_mpfr(const MpfrKernel& k, const double* c) const override { return self().mask(k, c); }
  std::uint32_t compare_epick(const CgalEpickKernel& k, const double* c) const override { return self().mask(k, c); }
  std::uint32_t compare_epeck(const CgalEpeckKernel& k, const double* c) const override { return self().mask(k, c); }

 private:
  const Derived& self() const { return static_cast<const Derived&>(*this); }
};

std::uint32_t count_mask(std::size_t got, std::size_t want) { return got < want ? kLeak : (got > want ? kDouble : 0u); }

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
  return with_converter(kernel, [&](auto& conv) {
    const auto scene = scene_of(in, method, conv);
    return json{{"count", scene.depth_complexity(ray_of(ri, conv), backfaces)}};
  });
}

// leak_<method>: crossings of a closed mesh by a ray through a shared vertex or edge.
class LeakOp final : public LeakCaseOpT<LeakOp> {
 public:
  explicit LeakOp(RayMethod m) : method_(m) {}
  std::string name() const override {
    std::string n = "leak_" + std::string(to_string(method_));
    std::replace(n.begin(), n.end(), '-', '_');
    return n;
  }
  std::string summary() const override {
    return "crossings of a closed mesh (1e-8..1e8) by rays exactly through shared edges and vertices, " + std::string(to_string(method_)) +
           " test; fewer is a leak, more a double hit";
  }
  std::vector<std::string> tags() const override { return {std::string(tags::edge_leak.id), std::string(tags::double_hit.id)}; }
  json eval(io::Args& req, const KernelSpec& kernel) const override {
    return depth_complexity_answer(req, kernel, method_);
  }
  json example_request() const override {
    json r = mesh_request(example_case().data());
    r.erase("op");
    return r;
  }
  json case_request(const double* c) const override { return mesh_request(c); }
  template <class K>
  std::uint32_t mask(const K& k, const double* c) const {
    return count_mask(raycases::leak_crossings(k, c, method_), raycases::leak_reference(c, method_));
  }
  std::uint32_t exact_guarantee(const double* c) const override {
    return raycases::leak_case_stable(c) ? (kLeak | kDouble) : 0u;
  }
  // watertight and exact decide with exact predicates in every kernel (det2_sign,
  // orient3d_exact); Möller–Trumbore does not.
  bool exact_in_every_kernel() const override { return method_ != RayMethod::moller_trumbore; }

 private:
  static std::array<double, raycases::leak_case_size> example_case() {
    // A ray through a corner of the box mesh (kind 3, scale 2^0), shared by three quads.
    std::array<double, raycases::leak_case_size> c{};
    c[0] = 3, c[1] = 0;
    const double x[3] = {-1, -0.5, -0.75};
    c[5] = 2, c[6] = 1, c[7] = 1;
    for (int i = 0; i < 3; ++i) c[2 + i] = x[i] - 2 * c[5 + i];
    return c;
  }
  RayMethod method_;
};

// --- first_hit -------------------------------------------------------------------------------

class FirstHitOp final : public LeakCaseOpT<FirstHitOp> {
 public:
  std::string name() const override { return "first_hit"; }
  // Not exact in every kernel (rounded depths can swap two surfaces closer than their error
  // bound), but its families, rays through shared features of closed meshes, have no such
  // pair: watertight decides them exactly, and 0 of 30,000 fail in float (docs/rays.md).
  bool float_fails_on_its_families() const override { return false; }
  std::string summary() const override { return "the nearest hit of a ray in a scene: primitive, t, point (and its error bound in inexact kernels)"; }
  std::vector<std::string> tags() const override { return {std::string(tags::wrong_first_hit.id)}; }
  json eval(io::Args& req, const KernelSpec& kernel) const override {
    const io::SceneInput in = scene_input(req);
    const RayInput ri = ray_input(req);
    const RayMethod method = method_of(req);
    return with_converter(kernel, [&](auto& conv) {
      const auto& k = conv.k;
      using K = std::decay_t<decltype(k)>;
      const RayScene<K> scene = scene_of(in, method, conv);
      const auto h = scene.first_hit(ray_of(ri, conv));
      json a = {{"hit", h.hit}, {"primitive", nullptr}, {"t", nullptr}, {"point", nullptr}};
      if (h.hit) {
        a["primitive"] = h.primitive;
        a["t"] = io::coordinate(k.to_rational(h.t));
        a["point"] = point_json(k, h.point);
        if constexpr (!K::exact_constructions) a["error"] = point_json(k, Point3<typename K::FT>{h.error.x, h.error.y, h.error.z});
      }
      return a;
    });
  }
  json example_request() const override {
    return {{"scene", {{"triangles", {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 0, 1}, {1, 0, 1}, {0, 1, 1}}}}}},
            {"origin", {0.25, 0.25, 2}},
            {"direction", {0, 0, -1}}};
  }
  json case_request(const double* c) const override { return mesh_request(c); }
  // Wrong when hit and miss differ, or when the chosen triangle's plane meets the exact line
  // at another t than the exact first hit (triangles around a shared vertex or edge meet it
  // at the same t, so any of them is right there). The kernel's answer comes from its BVH;
  // the reference is a brute-force scan of every triangle by the exact method, so the op
  // also checks the BVH's box filter (a box skipped wrongly is a wrong first hit).
  template <class K>
  std::uint32_t mask(const K& k, const double* c) const {
    const auto h = raycases::leak_scene(k, c, RayMethod::watertight).first_hit(ray(k, c));
    return raycases::with_reference_kernel(c, [&](const auto& rk, const double* rc) {
      const auto& ref_scene = raycases::leak_scene(rk, rc, RayMethod::exact, Traversal::scan);
      const auto r = ref_scene.first_hit(ray(rk, rc));
      if (h.hit != r.hit) return 1u;
      if (!h.hit) return 0u;
      const auto& tris = ref_scene.triangles();
      return exact_t(tris[h.triangle], c) == exact_t(tris[r.triangle], c) ? 0u : 1u;
    });
  }
  template <class FT>
  static mpq_class exact_t(const Triangle3<FT>& t, const double* c) {
    const ExactKernel e;
    const auto q = [](const Point3<FT>& p) { return Point3<mpq_class>{mpq_class(p.x), mpq_class(p.y), mpq_class(p.z)}; };
    const Point3<mpq_class> a = q(t.a), b = q(t.b), cc = q(t.c), o{c[2], c[3], c[4]};
    const Vector3<mpq_class> d{c[5], c[6], c[7]};
    const auto n = cross(b - a, cc - a);
    const mpq_class dn = dot(d, n);
    if (e.sign(dn) == Sign::zero) return -1;
    return mpq_class(dot(a - o, n) / dn);
  }
  template <class K>
  static Ray3<typename K::FT> ray(const K& k, const double* c) {
    return {{k.number(c[2]), k.number(c[3]), k.number(c[4])}, {k.number(c[5]), k.number(c[6]), k.number(c[7])}, {}};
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

class VisibleOp final : public LeakCaseOpT<VisibleOp> {
 public:
  bool exact_in_every_kernel() const override { return true; }  // watertight in every kernel
  std::string name() const override { return "visible"; }
  std::string summary() const override { return "V(p, q): no scene point on the open segment between the bumped ends; tested on segments through closed meshes"; }
  std::vector<std::string> tags() const override { return {std::string(tags::edge_leak.id)}; }
  json eval(io::Args& req, const KernelSpec& kernel) const override {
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
    return with_converter(kernel, [&](auto& conv) {
      using K = std::decay_t<decltype(conv.k)>;
      using FT = typename K::FT;
      const RayScene<K> scene = scene_of(in, RayMethod::exact, conv);
      SegmentEnd<FT> pe, qe;
      if (normal_p) pe.normal = conv.vector3(*normal_p);
      if (normal_q) qe.normal = conv.vector3(*normal_q);
      if (error_p) pe.error = conv.vector3(*error_p);
      if (error_q) qe.error = conv.vector3(*error_q);
      return json{{"visible", scene.visible(conv.point3(pc), conv.point3(qc), policy, conv(eps), pe, qe)}};
    });
  }
  json example_request() const override {
    return {{"scene", {{"triangles", {{{-1, -1, 1}, {1, -1, 1}, {0, 1, 1}}}}}},
            {"p", {0, 0, 0}},
            {"q", {0, 0, 2}},
            {"bump", {{"policy", "none"}}}};
  }
  json case_request(const double* c) const override {
    const auto q = leak_far_end(c);
    const double qq[3] = {q.x, q.y, q.z};
    return {{"op", name()}, {"scene", leak_scene_json(c)}, {"p", hex_point(c + 2)}, {"q", hex_point(qq)}, {"bump", {{"policy", "none"}}}};
  }
  // V by exact predicates on the case as given (closed triangles; see RayScene::visible).
  static bool run_reference(const double* c) {
    const FilteredKernel f;
    const auto q = leak_far_end(c);
    return raycases::leak_scene(f, c, RayMethod::exact).visible(Point3<double>{c[2], c[3], c[4]}, q, BumpPolicy::none, 0.0);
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
  // libFuzzer: besides the generic invariants, visible and bsp_visible agree under exact.
  int check_invariants(const double* c) const override {
    if (raycases::leak_case_valid(c) && run_reference(c) != bsp_reference(c)) {
      std::fprintf(stderr, "sightline invariant violated: visible != bsp_visible under exact on %s\n", case_request(c).dump().c_str());
      std::abort();
    }
    return RayOp::check_invariants(c);
  }
  template <class K>
  static bool run(const K& k, const double* c) {
    const auto q = leak_far_end(c);
    const auto& s = raycases::leak_scene(k, c, RayMethod::watertight);
    return s.visible({k.number(c[2]), k.number(c[3]), k.number(c[4])}, {k.number(q.x), k.number(q.y), k.number(q.z)}, BumpPolicy::none,
                     k.zero());
  }
  template <class K>
  std::uint32_t mask(const K& k, const double* c) const {
    return run(k, c) && !run_reference(c) ? 1u : 0u;
  }
  std::uint32_t exact_guarantee(const double* c) const override {
    return raycases::leak_case_stable(c) && leak_far_end_close(c) ? 1u : 0u;
  }
};

// --- depth_complexity, quantitative_invisibility ----------------------------------------------

class DepthComplexityOp final : public LeakCaseOpT<DepthComplexityOp> {
 public:
  bool exact_in_every_kernel() const override { return true; }  // watertight in every kernel
  std::string name() const override { return "depth_complexity"; }
  std::string summary() const override { return "how many triangles a ray crosses (backfaces counted or ignored); front faces of rays through closed meshes"; }
  std::vector<std::string> tags() const override { return {std::string(tags::edge_leak.id), std::string(tags::double_hit.id)}; }
  json eval(io::Args& req, const KernelSpec& kernel) const override {
    return depth_complexity_answer(req, kernel, std::nullopt);
  }
  json example_request() const override {
    return {{"scene", {{"triangles", {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 0, 1}, {0, 1, 1}, {1, 0, 1}}}}}},
            {"origin", {0.25, 0.25, 2}},
            {"direction", {0, 0, -1}},
            {"backfaces", "ignore"}};
  }
  json case_request(const double* c) const override {
    json r = mesh_request(c);
    r["backfaces"] = "ignore";
    return r;
  }
  template <class K>
  static std::size_t run(const K& k, const double* c, RayMethod m) {
    const auto& s = raycases::leak_scene(k, c, m);
    return s.depth_complexity(FirstHitOp::ray(k, c), Backfaces::ignore);
  }
  template <class K>
  std::uint32_t mask(const K& k, const double* c) const {
    return count_mask(run(k, c, RayMethod::watertight),
                      raycases::with_reference_kernel(c, [&](const auto& rk, const double* rc) { return run(rk, rc, RayMethod::exact); }));
  }
  std::uint32_t exact_guarantee(const double* c) const override { return raycases::leak_case_stable(c) ? (kLeak | kDouble) : 0u; }
};

class QuantitativeInvisibilityOp final : public LeakCaseOpT<QuantitativeInvisibilityOp> {
 public:
  bool exact_in_every_kernel() const override { return true; }  // watertight in every kernel
  std::string name() const override { return "quantitative_invisibility"; }
  std::string summary() const override { return "the number of surface crossings strictly between a and b, on segments through closed meshes"; }
  std::vector<std::string> tags() const override { return {std::string(tags::edge_leak.id), std::string(tags::double_hit.id)}; }
  json eval(io::Args& req, const KernelSpec& kernel) const override {
    const io::SceneInput in = scene_input(req);
    const auto ac = io::parse_coordinates(req.input("a"), 3, "a");
    const auto bc = io::parse_coordinates(req.input("b"), 3, "b");
    const Backfaces backfaces = backfaces_of(req);
    const RayMethod method = method_of(req);
    return with_converter(kernel, [&](auto& conv) {
      const auto scene = scene_of(in, method, conv);
      return json{{"count", scene.quantitative_invisibility(conv.point3(ac), conv.point3(bc), backfaces)}};
    });
  }
  json example_request() const override {
    return {{"scene", {{"triangles", {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 0, 1}, {1, 0, 1}, {0, 1, 1}}}}}},
            {"a", {0.25, 0.25, 2}},
            {"b", {0.25, 0.25, -1}}};
  }
  json case_request(const double* c) const override {
    const auto q = leak_far_end(c);
    const double qq[3] = {q.x, q.y, q.z};
    return {{"op", name()}, {"scene", leak_scene_json(c)}, {"a", hex_point(c + 2)}, {"b", hex_point(qq)}};
  }
  template <class K>
  static std::size_t run(const K& k, const double* c, RayMethod m) {
    const auto q = leak_far_end(c);
    const auto& s = raycases::leak_scene(k, c, m);
    return s.quantitative_invisibility({k.number(c[2]), k.number(c[3]), k.number(c[4])}, {k.number(q.x), k.number(q.y), k.number(q.z)});
  }
  template <class K>
  std::uint32_t mask(const K& k, const double* c) const {
    return count_mask(run(k, c, RayMethod::watertight), run(FilteredKernel{}, c, RayMethod::exact));
  }
  std::uint32_t exact_guarantee(const double* c) const override {
    return raycases::leak_case_stable(c) && leak_far_end_close(c) ? (kLeak | kDouble) : 0u;
  }
};

// --- spawned rays: bump and spawn_<policy> -------------------------------------------------------

enum : std::uint32_t { kSelfHit = 1u, kSkipped = 2u };

// The epsilon each spawn op uses for the policies that take one (typical scene values).
double spawn_epsilon(BumpPolicy p) {
  switch (p) {
    case BumpPolicy::absolute: return 1e-4;
    case BumpPolicy::relative: return 0x1p-20;
    case BumpPolicy::normal: return 1e-4;
    default: return 0;
  }
}

class SpawnCaseOp : public RayOp {
 public:
  std::size_t case_size() const override { return raycases::spawn_case_size; }
  std::vector<std::string> families() const override { return {"random", "multiscale", "far-from-origin"}; }
  std::vector<std::string> tags() const override { return {std::string(tags::self_hit.id), std::string(tags::occluder_skipped.id)}; }
  void generate(std::size_t family, Rng& rng, double* c) const override { raycases::generate_spawn(rng, static_cast<int>(family), c); }
  void differential(const KernelSpec& kernel, const double* cases, std::size_t n, std::uint32_t* masks) const override {
    with_kernel(kernel, [&](const auto& k) {
      for (std::size_t i = 0; i < n; ++i) {
        const double* c = cases + i * raycases::spawn_case_size;
        masks[i] = 0;
        if (!raycases::spawn_case_ok(c)) continue;
        raycases::SpawnOutcome ref;
        try {
          ref = raycases::spawn_reference(c, policy_, spawn_epsilon(policy_));
        } catch (const Error&) {
          continue;  // no exact answer (a zero direction): nothing to compare
        }
        if (!ref.valid) continue;
        try {
          const auto got = raycases::run_spawn(k, c, policy_, spawn_epsilon(policy_));
          if (!got.valid) continue;  // the kernel's primary ray missed: nothing was spawned
          if (got.self_hit) masks[i] |= kSelfHit;
          if (ref.occluder_hit && !got.occluder_hit) masks[i] |= kSkipped;
        } catch (const Error&) {
          masks[i] = kSelfHit;
        }
      }
    });
  }
  std::uint32_t exact_guarantee(const double*) const override { return kSelfHit; }

 protected:
  explicit SpawnCaseOp(BumpPolicy p) : policy_(p) {}
  json spawn_request(const double* c) const {
    const auto occ = raycases::spawn_occluder(c);
    return {{"op", name()},
            {"triangle", json::array({hex_point(c), hex_point(c + 3), hex_point(c + 6)})},
            {"origin", hex_point(c + 9)},
            {"direction", hex_point(c + 12)},
            {"spawn_direction", hex_point(c + 15)},
            {"occluder", json::array({hex_point(occ.data()), hex_point(occ.data() + 3), hex_point(occ.data() + 6)})}};
  }
  BumpPolicy policy_;
};

// spawn_<policy>: pbrt's Reintersect test for one policy, plus a parallel occluder.
class SpawnOp final : public SpawnCaseOp {
 public:
  explicit SpawnOp(BumpPolicy p) : SpawnCaseOp(p) {}
  std::string name() const override {
    std::string n = "spawn_" + std::string(to_string(policy_));
    std::replace(n.begin(), n.end(), '-', '_');
    return n;
  }
  std::string summary() const override {
    std::string s = "rays spawned from hit points (coordinates 1e-8..1e8) with the " + std::string(to_string(policy_)) + " bump";
    if (uses_epsilon(policy_)) s += " (epsilon " + json(spawn_epsilon(policy_)).dump() + ")";
    return s + ": do they hit their own triangle, or skip a parallel occluder a few ulps away";
  }
  // Eval: the primary hit, the bumped origin, and whether the spawned ray hits the triangle
  // and the occluder.
  json eval(io::Args& req, const KernelSpec& kernel) const override {
    const auto tp = io::parse_points(req.input("triangle"), 3, 3, "triangle");
    const auto op = io::parse_points(req.input("occluder"), 3, 3, "occluder");
    const RayInput ri = ray_input(req);
    const auto wc = io::parse_coordinates(req.input("spawn_direction"), 3, "spawn_direction");
    return with_converter(kernel, [&](auto& conv) {
      const auto& k = conv.k;
      using K = std::decay_t<decltype(k)>;
      using FT = typename K::FT;
      const Triangle3<FT> tri{conv.point3(tp[0]), conv.point3(tp[1]), conv.point3(tp[2])};
      const Triangle3<FT> occ{conv.point3(op[0]), conv.point3(op[1]), conv.point3(op[2])};
      const RayScene<K> scene(k, std::vector<SceneTriangle<FT>>{{tri, 0}}, {RayMethod::watertight, Traversal::scan});
      const auto h = scene.first_hit(ray_of(ri, conv));
      json a = {{"hit", h.hit}};
      if (!h.hit) return a;
      const auto w = conv.vector3(wc);
      const Point3<FT> o = bump_origin(k, SurfacePoint<FT>{h.point, h.normal, h.error}, w, BumpOptions<FT>{policy_, k.number(spawn_epsilon(policy_))});
      const Ray3<FT> spawned{o, w, {}};
      a["point"] = point_json(k, h.point);
      a["origin"] = point_json(k, o);
      a["self_hit"] = ray_triangle(k, spawned, tri, {RayMethod::watertight}).hit;
      a["occluder_hit"] = ray_triangle(k, spawned, occ, {RayMethod::watertight}).hit;
      return a;
    });
  }
  json example_request() const override {
    json r = spawn_request(example_case().data());
    r.erase("op");
    return r;
  }
  json case_request(const double* c) const override { return spawn_request(c); }

 private:
  static std::array<double, raycases::spawn_case_size> example_case() {
    return {0, 0, 0, 1, 0, 0, 0, 1, 0, 0.25, 0.25, 1, 0, 0, -1, 0.5, 0.25, 1, 4};
  }
};

// bump: the bumped origin of a point (eval); its differential is the error-bound spawn test.
class BumpOp final : public SpawnCaseOp {
 public:
  BumpOp() : SpawnCaseOp(BumpPolicy::error_bound) {}
  std::string name() const override { return "bump"; }
  std::string summary() const override { return "the origin of a ray leaving a surface point, offset by a bumping policy (differential: error-bound on spawned rays)"; }
  json eval(io::Args& req, const KernelSpec& kernel) const override {
    const BumpPolicy policy = policy_of(req);
    const auto pc = io::parse_coordinates(req.input("point"), 3, "point");
    const auto nc = io::parse_coordinates(req.input("normal"), 3, "normal");
    const auto wc = optional_vector(req, "direction"), ec = optional_vector(req, "error");
    const mpq_class eps = epsilon_of(req, policy);
    return with_converter(kernel, [&](auto& conv) {
      const auto& k = conv.k;
      using FT = typename std::decay_t<decltype(k)>::FT;
      const auto p = conv.point3(pc);
      const auto n = conv.vector3(nc);
      const auto w = wc ? conv.vector3(*wc) : n;
      const Vector3<FT> zero{k.zero(), k.zero(), k.zero()};
      const auto err = ec ? conv.vector3(*ec) : zero;
      return json{{"point", point_json(k, bump_origin(k, SurfacePoint<FT>{p, n, err}, w, BumpOptions<FT>{policy, conv(eps)}))}};
    });
  }
  json example_request() const override { return {{"policy", "normal"}, {"point", {1, 2, 3}}, {"normal", {0, 0, 2}}, {"epsilon", 0.125}}; }
  json case_request(const double* c) const override {
    // The error-bound spawn of the case, as the spawn_error_bound op replays it.
    json r = spawn_request(c);
    r["op"] = "spawn_error_bound";
    return r;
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
  const RayMethod m = RayTriangleOp::case_method(c);
  const auto h = ray_triangle(k, Ray3<mpq_class>{pt(c), Vector3<mpq_class>{k.number(c[3]), k.number(c[4]), k.number(c[5])}, {}},
                              Triangle3<mpq_class>{pt(c + 6), pt(c + 9), pt(c + 12)}, {m});
  const std::string method(to_string(m));
  if (h.hit != want->hit)
    return method + (want->hit ? " misses a ray that crosses the triangle's interior" : " hits a ray that misses the triangle");
  if (want->hit && h.t != want->t) return method + " hits at t = " + h.t.get_str() + ", the reference at t = " + want->t.get_str();
  return std::nullopt;
}

void add_ray_ops(std::vector<OpPtr>& ops) {
  ops.push_back(std::make_unique<RayTriangleOp>());
  ops.push_back(std::make_unique<FirstHitOp>());
  ops.push_back(std::make_unique<VisibleOp>());
  ops.push_back(std::make_unique<DepthComplexityOp>());
  ops.push_back(std::make_unique<QuantitativeInvisibilityOp>());
  ops.push_back(std::make_unique<BumpOp>());
  for (RayMethod m : {RayMethod::moller_trumbore, RayMethod::watertight, RayMethod::exact}) ops.push_back(std::make_unique<LeakOp>(m));
  for (BumpPolicy p : all_bump_policies) ops.push_back(std::make_unique<SpawnOp>(p));
}

}  // namespace sightline
