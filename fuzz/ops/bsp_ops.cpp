// BSP trees, Newell's depth sort and the painter's sorts as differential-oracle ops:
// bsp_build, bsp_order, depth_sort, painter, bsp_visible. Every op's outcome involves
// constructed fragments, so each kernel is compared with `exact`, and orders are judged by
// the exact sample oracle (fuzz/visibility_oracle.hpp).
#include <sightline/fuzz/ops/bsp_ops.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <unordered_map>

#include <sightline/fuzz/bsp_scenes.hpp>
#include <sightline/fuzz/engine/json_io.hpp>
#include <sightline/fuzz/engine/limits.hpp>
#include <sightline/fuzz/engine/scene_io.hpp>
#include <sightline/fuzz/engine/svg.hpp>
#include <sightline/fuzz/engine/with_kernel.hpp>
#include <sightline/fuzz/hexfloat.hpp>
#include <sightline/fuzz/tags.hpp>
#include <sightline/fuzz/visibility_oracle.hpp>
#include <sightline/geom/bsp/bsp_tree.hpp>
#include <sightline/geom/depth_sort/paint_order.hpp>
#include <sightline/geom/ray/scene_queries.hpp>

using nlohmann::json;

namespace sightline {
namespace {

enum class Kind { build, order, depth_sort, painter, visible };

// --- Case layout -------------------------------------------------------------------------
// [0] polygon count m (1..6), [1..6] vertex counts (3 or 4), [7..78] coordinates (6 × 4 × 3),
// [79..81] eye (or view direction), [82] 1 for a direction, [83..88] p and q (bsp_visible),
// [89] heuristic (0..3), [90] seed, [91] painter key (0..2).
constexpr std::size_t kMaxPolys = 6, kCoords = 7, kEye = 79, kMode = 82, kP = 83, kQ = 86, kHeur = 89, kSeed = 90, kKey = 91,
                      kSize = 92;
constexpr int kGrid = 7;  // oracle samples per side

const char* const kHeuristics[] = {"input", "random", "least-splits", "balanced"};
const char* const kKeys[] = {"centroid", "min", "max"};

struct CaseView {
  io::SceneInput scene;
  std::array<double, 3> eye, p, q;
  bool direction;
  BspOptions bsp;
  PainterKey key;
};

std::optional<CaseView> decode(const double* c) {
  CaseView v;
  const double m = c[0];
  if (!(m >= 1 && m <= double(kMaxPolys)) || m != std::floor(m)) return std::nullopt;
  for (std::size_t i = 0; i < std::size_t(m); ++i) {
    const double n = c[1 + i];
    if (n != 3 && n != 4) return std::nullopt;
    std::vector<std::vector<mpq_class>> poly;
    for (std::size_t j = 0; j < std::size_t(n); ++j) {
      const double* x = c + kCoords + (i * 4 + j) * 3;
      if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2])) return std::nullopt;
      poly.push_back({mpq_class(x[0]), mpq_class(x[1]), mpq_class(x[2])});
    }
    v.scene.polygons.push_back(std::move(poly));
  }
  for (int i = 0; i < 3; ++i) v.eye[i] = c[kEye + i], v.p[i] = c[kP + i], v.q[i] = c[kQ + i];
  for (double x : v.eye) if (!std::isfinite(x)) return std::nullopt;
  v.direction = c[kMode] == 1;
  const double h = c[kHeur];
  v.bsp.heuristic = h == 1 ? SplitHeuristic::random : h == 2 ? SplitHeuristic::least_splits : h == 3 ? SplitHeuristic::balanced : SplitHeuristic::input;
  v.bsp.seed = std::isfinite(c[kSeed]) && c[kSeed] >= 0 && c[kSeed] < 1e15 ? static_cast<std::uint64_t>(c[kSeed]) : 1;
  v.bsp.candidates = 4;
  const double k = c[kKey];
  v.key = k == 1 ? PainterKey::min : k == 2 ? PainterKey::max : PainterKey::centroid;
  return v;
}

void encode(const gen::ScenePoints& s, double* c) {
  std::fill(c, c + kSize, 0.0);
  c[0] = double(std::min(s.size(), kMaxPolys));
  for (std::size_t i = 0; i < s.size() && i < kMaxPolys; ++i) {
    c[1 + i] = double(std::min<std::size_t>(s[i].size(), 4));
    for (std::size_t j = 0; j < s[i].size() && j < 4; ++j)
      for (int a = 0; a < 3; ++a) c[kCoords + (i * 4 + j) * 3 + a] = s[i][j][a];
  }
}

// An eye outside the scene's bounding box (or the direction toward the scene from there),
// rounded to float.
void place_eye(Rng& rng, const gen::ScenePoints& s, bool from_above, double* c) {
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (auto& poly : s)
    for (auto& p : poly)
      for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], p[a]), hi[a] = std::max(hi[a], p[a]);
  double r = 0, mid[3];
  for (int a = 0; a < 3; ++a) mid[a] = (lo[a] + hi[a]) / 2, r = std::max(r, hi[a] - lo[a]);
  double d[3] = {rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
  if (from_above) d[0] *= 0.2, d[1] *= 0.2, d[2] = 1;
  const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) + 1e-9;
  const bool direction = rng.uniform_int(0, 3) == 0;
  for (int a = 0; a < 3; ++a) {
    const double u = d[a] / len;
    c[kEye + a] = float(direction ? -u : mid[a] + 3 * r * u);
  }
  c[kMode] = direction ? 1 : 0;
}

// Segment endpoints: random in the box, or on the scene's planes (vertices, edge midpoints).
void place_segment(Rng& rng, const gen::ScenePoints& s, bool on_planes, double* c) {
  for (int e = 0; e < 2; ++e) {
    double* out = c + (e == 0 ? kP : kQ);
    const auto& poly = s[rng.uniform_int(0, long(s.size()) - 1)];
    const auto& a = poly[rng.uniform_int(0, long(poly.size()) - 1)];
    const auto& b = poly[rng.uniform_int(0, long(poly.size()) - 1)];
    for (int i = 0; i < 3; ++i) {
      out[i] = on_planes ? float((a[i] + b[i]) / 2) : float(a[i] + (b[i] - a[i]) * rng.uniform(-1, 2) + rng.uniform(-0.5, 0.5) * std::fabs(a[i] - b[i]));
    }
  }
}

// --- Running one kernel --------------------------------------------------------------------

struct Outcome {
  std::vector<oracle::Painted> painted;  // back to front, exact coordinates
  std::size_t fragments = 0, nodes = 0, depth = 0, splits = 0, wrong_side = 0;
  bool visible = false;
};

// Typed failures of a run, by the tag they stand for.
enum class RunError { none, fragment_limit, nontermination, rejected };

// Newell's sort and the painter's sort (kernels whose points are coordinates only).
template <class K>
Outcome run_paint_order(const K& k, Kind kind, const Scene<typename K::FT>& scene, const Point3<typename K::FT>& eye, const CaseView& v) {
  using FT = typename K::FT;
  Outcome out;
  const Viewpoint<FT> viewpoint = v.direction ? Viewpoint<FT>::from_direction(Vector3<FT>{eye.x, eye.y, eye.z}) : Viewpoint<FT>::from_eye(eye);
  PaintOrderOptions options;
  options.method = kind == Kind::painter ? PaintMethod::painter : PaintMethod::newell;
  options.painter_key = v.key;
  if (kind == Kind::painter) {
    // The view's errors first, then the polygons' (the painter's sort itself checks no
    // polygon: reject degenerate, non-planar, non-convex ones like the other ops).
    if (viewpoint.at_infinity) view_from_direction(k, viewpoint.direction);
    else view_from_eye(k, scene, viewpoint.eye);
    source_planes(k, scene);
  }
  const PaintOrder<FT> r = paint_order(k, scene, viewpoint, options);
  for (const auto& f : r.fragments) out.painted.push_back({f.source, oracle::rational(k, f.polygon)});
  out.fragments = r.fragments.size(), out.splits = r.splits;
  return out;
}

template <class K>
Outcome run(const K& k, Kind kind, const CaseView& v) {
  using FT = typename K::FT;
  io::Converter<K> conv{k};
  const Scene<FT> scene = io::to_kernel(conv, v.scene);
  const Point3<FT> eye{k.number(v.eye[0]), k.number(v.eye[1]), k.number(v.eye[2])};
  Outcome out;
  if (kind == Kind::build || kind == Kind::order || kind == Kind::visible) {
    BspTree<K> tree(k, scene, v.bsp);
    out.fragments = tree.stats().fragments, out.nodes = tree.stats().nodes, out.depth = tree.stats().depth;
    out.splits = tree.stats().splits;
    if (kind == Kind::visible) {
      // (Op::supports_kernel refuses implicit points here: visible needs orient3d with two
      // constructed points.)
      if constexpr (ImplicitPoints<K>) throw_unsupported_kernel("bsp_visible", KernelSpec{KernelFamily::implicit, 0});
      else {
        const Point3<FT> p{k.number(v.p[0]), k.number(v.p[1]), k.number(v.p[2])}, q{k.number(v.q[0]), k.number(v.q[1]), k.number(v.q[2])};
        out.visible = tree.visible(p, q);
        return out;
      }
    }
    out.wrong_side = oracle::wrong_side_fragments(k, tree);
    std::vector<std::size_t> order;
    if (kind == Kind::order) order = v.direction ? tree.back_to_front_direction(Vector3<FT>{eye.x, eye.y, eye.z}) : tree.back_to_front(eye);
    else
      for (std::size_t i = 0; i < tree.fragments().size(); ++i) order.push_back(i);
    for (std::size_t f : order) out.painted.push_back({tree.fragments()[f].source, oracle::rational(k, tree.fragments()[f].polygon)});
    return out;
  }
  if constexpr (ImplicitPoints<K>) throw_unsupported_kernel(kind == Kind::painter ? "painter" : "depth_sort", KernelSpec{KernelFamily::implicit, 0});
  else return run_paint_order(k, kind, scene, eye, v);
}

// By code only (never by message): each kind of failure has its own ErrorCode.
RunError classify_error(const Error& e) {
  switch (e.code()) {
    case ErrorCode::no_convergence: return RunError::nontermination;
    case ErrorCode::limit_exceeded: return RunError::fragment_limit;
    default: return RunError::rejected;
  }
}

// The exact scene and view the oracle judges against.
struct Reference {
  Scene<mpq_class> scene;
  View<mpq_class> view;
};

Reference reference_of(const CaseView& v) {
  const ExactKernel k;
  io::Converter<ExactKernel> conv{k};
  Reference r{io::to_kernel(conv, v.scene), {}};
  const Point3<mpq_class> eye{v.eye[0], v.eye[1], v.eye[2]};
  r.view = v.direction ? view_from_direction(k, Vector3<mpq_class>{eye.x, eye.y, eye.z}) : view_from_eye(k, r.scene, eye);
  return r;
}

json fragments_json(const std::vector<oracle::Painted>& painted) {
  json list = json::array();
  for (const auto& f : painted) {
    json poly = json::array();
    for (const auto& p : f.polygon) poly.push_back({io::coordinate(p.x), io::coordinate(p.y), io::coordinate(p.z)});
    list.push_back({{"source", f.source}, {"polygon", std::move(poly)}});
  }
  return list;
}

// --- Eval arguments ------------------------------------------------------------------------

std::array<double, 3> as_double_point(const json& v, const char* what) {
  const auto c = io::parse_coordinates(v, 3, what);
  std::array<double, 3> p;
  for (int i = 0; i < 3; ++i) {
    p[i] = c[i].get_d();
    if (mpq_class(p[i]) != c[i]) throw Error(ErrorCode::bad_argument, std::string(what) + ": coordinates must be doubles here");
  }
  return p;
}

void parse_bsp_options(io::Args& req, BspOptions& o, std::size_t polygons) {
  const std::string h = req.choice("heuristic", "least-splits", {"input", "random", "least-splits", "balanced"});
  o.heuristic = h == "input" ? SplitHeuristic::input
                : h == "random" ? SplitHeuristic::random
                : h == "balanced" ? SplitHeuristic::balanced
                                  : SplitHeuristic::least_splits;
  o.seed = static_cast<std::uint64_t>(req.integer("seed", 1, 0, (1ll << 53)));
  o.candidates = static_cast<std::size_t>(req.integer("candidates", 10, 1, limits::bsp_candidates, true));
  const auto fallback = static_cast<long long>(std::min<std::size_t>(64 * polygons + 4096, limits::bsp_fragments));
  o.max_fragments = static_cast<std::size_t>(req.integer("max_fragments", fallback, 1, limits::bsp_fragments, true));
}

// The request's scene, viewpoint and options as a CaseView (eval shares the runner).
CaseView parse_request(io::Args& req, Kind kind) {
  CaseView v;
  const std::size_t max_polygons = kind == Kind::depth_sort ? limits::depth_sort_polygons
                                   : kind == Kind::painter  ? limits::scene_polygons
                                                            : limits::bsp_polygons;
  v.scene = io::parse_scene(req, "scene", max_polygons);
  v.eye = {0, 0, 0}, v.p = v.eye, v.q = v.eye, v.direction = false;
  if (kind == Kind::build || kind == Kind::order || kind == Kind::visible) parse_bsp_options(req, v.bsp, v.scene.polygons.size());
  v.key = PainterKey::centroid;
  if (kind == Kind::order || kind == Kind::depth_sort || kind == Kind::painter) {
    const bool e = req.has("eye"), d = req.has("direction");
    if (e == d) throw Error(ErrorCode::bad_argument, "give exactly one of \"eye\" (a point) or \"direction\" (a view direction)");
    v.direction = d;
    v.eye = as_double_point(req.input(d ? "direction" : "eye"), d ? "direction" : "eye");
    if (d && v.eye[0] == 0 && v.eye[1] == 0 && v.eye[2] == 0) throw Error(ErrorCode::degenerate, "direction: the view direction is zero");
  }
  if (kind == Kind::painter) {
    const std::string k = req.choice("key", "centroid", {"centroid", "min", "max"});
    v.key = k == "min" ? PainterKey::min : k == "max" ? PainterKey::max : PainterKey::centroid;
  }
  if (kind == Kind::visible) {
    v.p = as_double_point(req.input("p"), "p"), v.q = as_double_point(req.input("q"), "q");
    // As the visible op: the open segment between equal points is empty, not a question.
    if (v.p == v.q) throw Error(ErrorCode::degenerate, "the two points coincide: the segment between them is empty");
  }
  return v;
}

json point_json(const std::array<double, 3>& p) { return json::array({hexfloat(p[0]), hexfloat(p[1]), hexfloat(p[2])}); }

// --- The op --------------------------------------------------------------------------------

class BspOp final : public Op {
 public:
  explicit BspOp(Kind kind) : kind_(kind) {}

  std::string name() const override {
    switch (kind_) {
      case Kind::build: return "bsp_build";
      case Kind::order: return "bsp_order";
      case Kind::depth_sort: return "depth_sort";
      case Kind::painter: return "painter";
      case Kind::visible: return "bsp_visible";
    }
    return "";
  }
  std::string summary() const override {
    switch (kind_) {
      case Kind::build: return "a BSP tree of convex polygons: nodes, fragments and depth for a split heuristic";
      case Kind::order: return "the back-to-front order of a BSP tree's fragments for an eye point or a view direction";
      case Kind::depth_sort: return "Newell's depth sort: fragments back to front, splitting cycles and interpenetrations";
      case Kind::painter: return "the painter's sort of whole polygons by centroid, minimum or maximum depth (matplotlib's way)";
      case Kind::visible: return "whether the open segment pq meets no polygon, through a BSP tree";
    }
    return "";
  }
  std::string section() const override { return "BSP trees and depth sort"; }
  Cost case_cost() const override { return Cost::scene; }
  bool exact_under_exact_kernels() const override { return kind_ != Kind::painter; }  // a heuristic

  // implicit: the BSP build and its orders (geom/split.hpp's split_fragment); bsp_visible,
  // depth_sort and painter refuse it.
  bool supports_kernel(const KernelSpec& kernel) const override {
    return kernel.family != KernelFamily::implicit || kind_ == Kind::build || kind_ == Kind::order;
  }

  json eval(io::Args& request, const KernelSpec& kernel) const override {
    const CaseView v = parse_request(request, kind_);
    return with_kernel_or_implicit(kernel, [&](const auto& k) {
      const Outcome o = run(k, kind_, v);
      json a;
      switch (kind_) {
        case Kind::build: a = {{"nodes", o.nodes}, {"fragments", o.fragments}, {"depth", o.depth}, {"splits", o.splits}}; break;
        case Kind::order:
        case Kind::painter: a = {{"fragments", fragments_json(o.painted)}}; break;
        case Kind::depth_sort: a = {{"fragments", fragments_json(o.painted)}, {"splits", o.splits}}; break;
        case Kind::visible: a = {{"visible", o.visible}}; break;
      }
      return a;
    });
  }

  json example_request() const override {
    const json tri = {{"triangles", {{{0, 0, 0}, {2, 0, 0}, {0, 2, 0}}, {{0, 0, 1}, {2, 0, -1}, {0, 2, 1}}}}};
    switch (kind_) {
      case Kind::build: return {{"scene", tri}, {"heuristic", "least-splits"}, {"seed", 1}, {"candidates", 10}};
      case Kind::order: return {{"scene", tri}, {"eye", {0.5, 0.5, 10}}, {"heuristic", "input"}};
      case Kind::depth_sort: return {{"scene", tri}, {"eye", {0.5, 0.5, 10}}};
      case Kind::painter: return {{"scene", tri}, {"direction", {0, 0, -1}}, {"key", "centroid"}};
      case Kind::visible: return {{"scene", tri}, {"p", {0.25, 0.25, 2}}, {"q", {0.25, 0.25, -2}}};
    }
    return {};
  }

  std::size_t case_size() const override { return kSize; }
  std::vector<std::string> families() const override {
    if (kind_ == Kind::visible) return {"random", "cyclic", "interpenetrating", "on-plane"};
    return {"random", "cyclic", "interpenetrating"};
  }
  std::vector<std::string> tags() const override {
    switch (kind_) {
      case Kind::build: return {id(tags::fragment_blowup), id(tags::wrong_side_fragment), id(tags::crack), id(tags::rejected_input)};
      case Kind::order:
        return {id(tags::misordered_sample), id(tags::crack), id(tags::wrong_side_fragment), id(tags::fragment_blowup), id(tags::rejected_input)};
      case Kind::depth_sort:
        return {id(tags::misordered_sample), id(tags::crack), id(tags::fragment_blowup), id(tags::nontermination), id(tags::rejected_input)};
      case Kind::painter: return {id(tags::misordered_sample), id(tags::rejected_input)};
      case Kind::visible: return {id(tags::wrong_visibility), id(tags::rejected_input)};
    }
    return {};
  }

  void generate(std::size_t family, Rng& rng, double* c) const override {
    gen::ScenePoints s;
    if (family == 1) s = gen::cyclic_sticks(rng);
    else if (family == 2) s = gen::interpenetrating(rng, std::size_t(rng.uniform_int(2, 4)));
    else s = gen::random_triangles(rng, std::size_t(rng.uniform_int(2, 6)));
    encode(s, c);
    place_eye(rng, s, family == 1, c);
    place_segment(rng, s, family == 3 || rng.coin(), c);
    c[kHeur] = double(rng.uniform_int(0, 3));
    c[kSeed] = double(rng.uniform_int(0, 1000));
    c[kKey] = double(rng.uniform_int(0, 2));
  }

  void differential(const KernelSpec& kernel, const double* cases, std::size_t n, std::uint32_t* masks) const override {
    with_kernel_or_implicit(kernel, [&](const auto& k) {
      for (std::size_t i = 0; i < n; ++i) masks[i] = compare(k, cases + i * kSize);
    });
  }

  json case_request(const double* c) const override {
    json r = {{"op", name()}};
    const auto v = decode(c);
    if (!v) return r;
    json polys = json::array();
    for (std::size_t i = 0; i < std::size_t(c[0]); ++i) {
      json poly = json::array();
      for (std::size_t j = 0; j < std::size_t(c[1 + i]); ++j) {
        const double* x = c + kCoords + (i * 4 + j) * 3;
        poly.push_back(json::array({hexfloat(x[0]), hexfloat(x[1]), hexfloat(x[2])}));
      }
      polys.push_back(std::move(poly));
    }
    r["scene"] = {{"polygons", polys}};
    if (kind_ == Kind::order || kind_ == Kind::depth_sort || kind_ == Kind::painter) r[v->direction ? "direction" : "eye"] = point_json(v->eye);
    if (kind_ == Kind::build || kind_ == Kind::order || kind_ == Kind::visible) {
      r["heuristic"] = kHeuristics[int(v->bsp.heuristic)];
      r["seed"] = v->bsp.seed;
      r["candidates"] = v->bsp.candidates;
    }
    if (kind_ == Kind::painter) r["key"] = kKeys[int(v->key)];
    if (kind_ == Kind::visible) r["p"] = point_json(v->p), r["q"] = point_json(v->q);
    return r;
  }

  std::string picture(const double* c, const KernelSpec& kernel, int w, int h) const override;

  int check_invariants(const double* c) const override {
    // Under the exact kernel, the exact methods pass the oracle on every valid case.
    if (kind_ != Kind::painter) {
      const std::uint32_t m = compare(ExactKernel{}, c);
      if (m != 0) {
        std::fprintf(stderr, "sightline invariant violated: %s exact fails the oracle on %s\n", name().c_str(), case_request(c).dump().c_str());
        std::abort();
      }
    }
    if (kind_ == Kind::visible) {  // bsp_visible and visible agree under exact (same V, two algorithms)
      if (const auto v = decode(c); v && v->p != v->q && expected(c, *v).valid) {
        const ExactKernel k;
        io::Converter<ExactKernel> conv{k};
        const RayScene<ExactKernel> rays(k, io::to_kernel(conv, v->scene), {RayMethod::exact});
        const Point3<mpq_class> p{v->p[0], v->p[1], v->p[2]}, q{v->q[0], v->q[1], v->q[2]};
        if (rays.visible(p, q, BumpPolicy::none, mpq_class(0)) != expected(c, *v).exact.visible) {
          std::fprintf(stderr, "sightline invariant violated: bsp_visible != visible under exact on %s\n", case_request(c).dump().c_str());
          std::abort();
        }
      }
    }
    // The implicit kernel answers exactly what the exact kernel answers (fragments as
    // rationals, order, tree statistics).
    if (kind_ == Kind::build || kind_ == Kind::order) {
      const KernelSpec implicit{KernelFamily::implicit, 0};
      if (outcome(implicit, c) != outcome(KernelSpec{KernelFamily::exact, 0}, c)) {
        std::fprintf(stderr, "sightline invariant violated: %s implicit != exact on %s\n", name().c_str(), case_request(c).dump().c_str());
        std::abort();
      }
    }
    int disagreements = 0;
    for (const auto f : {KernelFamily::float_, KernelFamily::double_}) {
      std::uint32_t mask = 0;
      differential(KernelSpec{f, 0}, c, 1, &mask);
      disagreements += mask != 0;
    }
    return disagreements;
  }

 private:
  static std::string id(const tags::TagInfo& t) { return std::string(t.id); }

  std::uint32_t bit(const tags::TagInfo& t) const {
    const auto ts = tags();
    for (std::size_t i = 0; i < ts.size(); ++i)
      if (ts[i] == t.id) return 1u << i;
    return 0;
  }

  // The exact outcome and reference of a case, computed once per case and thread: the engine
  // runs one batch of cases per kernel in turn, so every kernel after the first reuses them.
  struct Expected {
    bool valid = false;
    Outcome exact;
    Reference ref;
  };
  const Expected& expected(const double* c, const CaseView& v) const {
    thread_local std::unordered_map<std::string, Expected> cache;
    std::string key(reinterpret_cast<const char*>(c), kSize * sizeof(double));
    key += static_cast<char>(kind_);
    if (auto it = cache.find(key); it != cache.end()) return it->second;
    if (cache.size() > 8192) cache.clear();
    Expected e;
    try {
      e.exact = run(ExactKernel{}, kind_, v);
      if (kind_ != Kind::build && kind_ != Kind::visible) {
        e.ref = reference_of(v);
        source_planes(ExactKernel{}, e.ref.scene);  // the painter's sort itself checks no polygon
      }
      e.valid = true;
    } catch (const Error&) {
      e.valid = false;  // not a valid case (degenerate polygon, eye inside the scene, ...)
    }
    return cache.emplace(std::move(key), std::move(e)).first->second;
  }

  // The tags that apply to kernel k on case c (0 for cases the exact kernel rejects).
  template <class K>
  std::uint32_t compare(const K& k, const double* c) const {
    const auto v = decode(c);
    if (!v) return 0;
    const Expected& e = expected(c, *v);
    if (!e.valid) return 0;
    const Outcome& exact = e.exact;
    const Reference& ref = e.ref;
    Outcome got;
    try {
      got = run(k, kind_, *v);
    } catch (const Error& e) {
      switch (classify_error(e)) {
        case RunError::nontermination: return bit(tags::nontermination);
        case RunError::fragment_limit: return bit(tags::fragment_blowup);
        default: return bit(tags::rejected_input);
      }
    }
    std::uint32_t m = 0;
    if (kind_ == Kind::visible) return got.visible != exact.visible ? bit(tags::wrong_visibility) : 0;
    if (got.fragments > exact.fragments && kind_ != Kind::painter) m |= bit(tags::fragment_blowup);
    if (got.wrong_side > 0) m |= bit(tags::wrong_side_fragment);
    if (kind_ != Kind::painter) {
      io::Converter<ExactKernel> conv{ExactKernel{}};
      const auto scene = io::to_kernel(conv, v->scene);
      if (!oracle::coverage_failures(scene, got.painted).empty()) m |= bit(tags::crack);
    }
    if (kind_ != Kind::build) {
      const auto rep = oracle::check_samples(ref.scene, got.painted, ref.view, kGrid);
      if (rep.misordered > 0) m |= bit(tags::misordered_sample);
      if (rep.uncovered > 0) m |= bit(tags::crack);
    }
    return m;
  }

  Kind kind_;
};

// The kernel's painted order, projected by the exact view and filled per source polygon
// (later fragments on top).
std::string BspOp::picture(const double* c, const KernelSpec& kernel, int w, int h) const {
  const auto v = decode(c);
  if (!v) return {};
  static const char* colors[] = {"#4e79a7", "#f28e2b", "#e15759", "#76b7b2", "#59a14f", "#edc948"};
  try {
    const Reference ref = reference_of(*v);
    Outcome got = with_kernel_or_implicit(kernel, [&](const auto& k) { return run(k, kind_ == Kind::build ? Kind::order : kind_, *v); });
    if (got.painted.empty()) return {};  // bsp_visible: nothing painted to draw
    const ExactKernel ek;
    std::vector<std::vector<std::array<double, 2>>> polys;
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    for (const auto& f : got.painted) {
      std::vector<std::array<double, 2>> pts;
      for (const auto& p : f.polygon) {
        const auto s = screen_point(ek, ref.view, p);
        const double x = s.x.get_d(), y = s.y.get_d();
        pts.push_back({x, y});
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
      }
      polys.push_back(std::move(pts));
    }
    const double sc = std::min((w - 20) / std::max(x1 - x0, 1e-300), (h - 40) / std::max(y1 - y0, 1e-300));
    std::string s = svg::open(w, h) + svg::rect(0, 0, w, h, "#fbfbf8", "#ddd");
    for (std::size_t i = 0; i < polys.size(); ++i) {
      std::string pts;
      for (const auto& p : polys[i]) pts += svg::num(10 + (p[0] - x0) * sc) + "," + svg::num(h - 10 - (p[1] - y0) * sc) + " ";
      s += svg::polygon(pts, colors[got.painted[i].source % 6], "#222");
    }
    s += svg::text(6, 14, kernel.name() + ": " + std::to_string(got.painted.size()) + " fragments painted back to front", 11);
    return s + svg::close();
  } catch (const Error&) {
    return {};
  }
}

}  // namespace

std::string_view bsp_error_tag(const Error& e) {
  switch (classify_error(e)) {
    case RunError::nontermination: return tags::nontermination.id;
    case RunError::fragment_limit: return tags::fragment_blowup.id;
    default: return tags::rejected_input.id;
  }
}

void add_bsp_ops(std::vector<OpPtr>& ops) {
  for (Kind k : {Kind::build, Kind::order, Kind::depth_sort, Kind::painter, Kind::visible}) ops.push_back(std::make_unique<BspOp>(k));
}

}  // namespace sightline
