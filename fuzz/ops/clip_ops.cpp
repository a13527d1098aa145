// Clipping and culling as ops of the differential oracle (issue 5): clip2d, clip_near,
// clip_frustum, clip_crack, cull_frustum and backface. Every comparison is against the
// `exact` kernel, since the outcomes are constructions (clipped polygons), and every
// failure is judged by exact tests on the kernel's output converted to rationals.
#include <sightline/fuzz/ops/clip_ops.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <unordered_map>

#include <sightline/fuzz/engine/json_io.hpp>
#include <sightline/fuzz/engine/limits.hpp>
#include <sightline/fuzz/engine/spec_op.hpp>
#include <sightline/fuzz/engine/svg.hpp>
#include <sightline/fuzz/generators.hpp>
#include <sightline/geom/clip/backface.hpp>
#include <sightline/geom/clip/frustum_clip.hpp>
#include <sightline/geom/clip/frustum_cull.hpp>
#include <sightline/geom/clip/near_plane.hpp>
#include <sightline/geom/clip/sutherland_hodgman.hpp>

using nlohmann::json;

namespace sightline {
namespace {

using Rat = mpq_class;
const char* const kSection = "Clipping and culling";

// Measurement thresholds of the comparisons (not used by any algorithm): a relative
// area error, and an attribute error relative to the attribute function's magnitude at
// the vertex, above which a result counts as lost-area or wrong-attribute.
const Rat kAreaTolerance(1, 1000000);
const Rat kAttributeTolerance(1, 1000000);

// --- JSON helpers --------------------------------------------------------------------------

using spec::attempt;
using spec::hex_point;
using spec::hex_points;

using RatPoints = std::vector<std::vector<Rat>>;

RatPoints parse_polygon(const json& v, std::size_t dim, const std::string& what, std::size_t min_count) {
  if (!v.is_array()) throw Error(ErrorCode::bad_argument, what + ": expected an array of points");
  limits::check(v.size(), limits::polygon_vertices, what, "vertices");
  if (v.size() < min_count)
    throw Error(ErrorCode::wrong_arity, what + ": expected at least " + std::to_string(min_count) + " points, got " + std::to_string(v.size()));
  RatPoints r;
  for (std::size_t i = 0; i < v.size(); ++i) r.push_back(io::parse_coordinates(v[i], dim, what + "[" + std::to_string(i) + "]"));
  return r;
}

// Optional "attributes": one list per vertex, all of the same length.
RatPoints parse_attributes(io::Args& req, std::size_t count) {
  const json* ap = req.optional_input("attributes");
  if (!ap) return {};
  const json& a = *ap;
  if (!a.is_array()) throw Error(ErrorCode::bad_argument, "attributes: expected an array of arrays");
  if (a.size() != count)
    throw Error(ErrorCode::wrong_arity, "attributes: expected one list per vertex (" + std::to_string(count) + "), got " + std::to_string(a.size()));
  RatPoints r;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!a[i].is_array()) throw Error(ErrorCode::bad_argument, "attributes[" + std::to_string(i) + "]: expected an array of numbers");
    if (a[i].size() != a[0].size()) throw Error(ErrorCode::wrong_arity, "attributes: every vertex needs the same number of attributes");
    limits::check(a[i].size(), limits::attributes, "attributes[" + std::to_string(i) + "]", "attributes");
    std::vector<Rat> v;
    for (std::size_t j = 0; j < a[i].size(); ++j) v.push_back(io::parse_number(a[i][j], "attributes[" + std::to_string(i) + "]"));
    r.push_back(std::move(v));
  }
  return r;
}

template <class K>
std::vector<std::vector<typename K::FT>> convert_all(io::Converter<K>& conv, const RatPoints& rows) {
  std::vector<std::vector<typename K::FT>> r;
  for (const auto& row : rows) {
    std::vector<typename K::FT> v;
    for (const auto& q : row) v.push_back(conv(q));
    r.push_back(std::move(v));
  }
  return r;
}

template <class K>
Point4<typename K::FT> point4(io::Converter<K>& conv, const std::vector<Rat>& c) {
  return {conv(c[0]), conv(c[1]), conv(c[2]), conv(c[3])};
}

// A clipped polygon converted to rationals (the kernel's stored values, exactly).
struct RatVertex {
  std::vector<Rat> x, attributes;
};
using RatPolygon = std::vector<RatVertex>;

// A point's exact coordinates: its stored coordinates, or an implicit point's exact value.
template <class K, class P>
std::vector<Rat> rational_coordinates(const K& k, const P& p) {
  std::vector<Rat> x;
  if constexpr (ImplicitPoints2<K> && std::is_same_v<P, PointOf2<K>>) {
    const Point2<Rat> q = k.to_rational(p);
    x = {q.x, q.y};
  } else if constexpr (ImplicitPoints<K> && std::is_same_v<P, PointOf3<K>>) {
    const Point3<Rat> q = k.to_rational(p);
    x = {q.x, q.y, q.z};
  } else if constexpr (ImplicitPoints4<K> && std::is_same_v<P, PointOf4<K>>) {
    const Point4<Rat> q = k.to_rational(p);
    x = {q.x, q.y, q.z, q.w};
  } else {
    for (const auto* c : detail::coords(p)) x.push_back(k.to_rational(*c));
  }
  return x;
}

template <class K, class V>
RatPolygon to_rational(const K& k, const std::vector<V>& poly) {
  RatPolygon r;
  for (const auto& v : poly) {
    RatVertex rv;
    rv.x = rational_coordinates(k, v.point);
    for (const auto& a : v.attributes) rv.attributes.push_back(k.to_rational(a));
    r.push_back(std::move(rv));
  }
  return r;
}

// A case's attribute value (a rational) in kernel K's attribute type: rounded to FT by the
// coordinate kernels (k.number), exact where attributes are exact (the implicit kernel).
template <class K>
AttributeOf<K> attribute_value(const K& k, const Rat& q) {
  if constexpr (ImplicitPoints2<K>) return AttributeOf<K>(q);
  else return k.number(q);
}

// Attribute lists for eval: the kernel's rounding (conv, which notes inexact input) for the
// coordinate kernels; exact rationals where the kernel's attributes are exact.
template <class K>
std::vector<std::vector<AttributeOf<K>>> convert_attributes(io::Converter<K>& conv, const RatPoints& rows) {
  if constexpr (ImplicitPoints2<K>) {
    std::vector<std::vector<AttributeOf<K>>> r;
    for (const auto& row : rows) r.emplace_back(row.begin(), row.end());
    return r;
  } else {
    return convert_all(conv, rows);
  }
}

json polygon_points(const RatPolygon& poly) {
  json pts = json::array();
  for (const auto& v : poly) {
    json p = json::array();
    for (const auto& q : v.x) p.push_back(io::coordinate(q));
    pts.push_back(p);
  }
  return pts;
}

// The inverse of polygon_answer's points (and attributes, when `attributes` is given).
RatPolygon parse_answer_polygon(const json& points, const json* attributes, std::size_t dim, std::string_view what) {
  if (!points.is_array()) throw Error(ErrorCode::bad_argument, std::string(what) + ": expected an array of points");
  if (attributes && (!attributes->is_array() || attributes->size() != points.size()))
    throw Error(ErrorCode::wrong_arity, std::string(what) + ": expected one attribute list per vertex");
  RatPolygon r;
  for (std::size_t i = 0; i < points.size(); ++i) {
    RatVertex v;
    v.x = io::parse_coordinates(points[i], dim, what);
    if (attributes) {
      const json& a = (*attributes)[i];
      if (!a.is_array()) throw Error(ErrorCode::bad_argument, std::string(what) + ": expected attribute lists");
      for (const auto& q : a) v.attributes.push_back(io::parse_number(q, what));
    }
    r.push_back(std::move(v));
  }
  return r;
}

// A clipped polygon's answer ({"polygon", "attributes"}) as a polygon.
RatPolygon parse_polygon_answer(const json& answer, std::size_t dim) {
  const json& attrs = answer.is_object() && answer.contains("attributes") ? answer["attributes"] : json();
  return parse_answer_polygon(spec::answer_member(answer, "polygon"), attrs.is_null() ? nullptr : &attrs, dim, "answer.polygon");
}

json polygon_answer(const RatPolygon& poly, bool with_attributes) {
  json pts = json::array(), attrs = json::array();
  for (const auto& v : poly) {
    json p = json::array(), a = json::array();
    for (const auto& q : v.x) p.push_back(io::coordinate(q));
    for (const auto& q : v.attributes) a.push_back(io::coordinate(q));
    pts.push_back(p);
    attrs.push_back(a);
  }
  json answer = {{"polygon", pts}};
  if (with_attributes) answer["attributes"] = attrs;
  return answer;
}

InsidePolicy parse_policy(io::Args& req) {
  return req.choice("inside", "closed", {"closed", "open"}) == "open" ? InsidePolicy::open : InsidePolicy::closed;
}

// --- Exact measurements on rational outputs ------------------------------------------------

Rat twice_area(const RatPolygon& p) {
  Rat s = 0;
  for (std::size_t i = 0, n = p.size(); i < n; ++i) s += p[i].x[0] * p[(i + 1) % n].x[1] - p[(i + 1) % n].x[0] * p[i].x[1];
  return s;
}

Rat orient2d_value(const std::vector<Rat>& a, const std::vector<Rat>& b, const std::vector<Rat>& c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

// The index of the first vertex equal to its successor, or -1.
int duplicate_vertex(const RatPolygon& p) {
  for (std::size_t i = 0; i < p.size() && p.size() > 1; ++i)
    if (p[i].x == p[(i + 1) % p.size()].x) return static_cast<int>(i);
  return -1;
}

// The index of the first vertex collinear with its two (distinct) neighbours, or -1.
int degenerate_vertex(const RatPolygon& p) {
  const std::size_t n = p.size();
  if (n < 3) return -1;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& a = p[(i + n - 1) % n].x;
    const auto& b = p[i].x;
    const auto& c = p[(i + 1) % n].x;
    if (a != b && b != c && sgn(orient2d_value(a, b, c)) == 0) return static_cast<int>(i);
  }
  return -1;
}

bool relatively_far(const Rat& got, const Rat& want, const Rat& scale, const Rat& tolerance) {
  return abs(got - want) > tolerance * scale;
}

// Attribute functions: a = coef · (coordinates, 1), exact on rationals.
Rat affine(const double* coef, const std::vector<Rat>& x, bool homogeneous) {
  Rat s = homogeneous ? Rat(0) : Rat(coef[x.size()]);
  for (std::size_t i = 0; i < x.size(); ++i) s += Rat(coef[i]) * x[i];
  return s;
}
Rat affine_scale(const double* coef, const std::vector<Rat>& x, bool homogeneous) {
  Rat s = homogeneous ? Rat(0) : Rat(std::fabs(coef[x.size()]));
  for (std::size_t i = 0; i < x.size(); ++i) s += Rat(std::fabs(coef[i])) * abs(x[i]);
  return s;
}

// The index of the first vertex whose attribute is off the exact attribute function, or -1.
int wrong_attribute(const RatPolygon& p, const double* coef, bool homogeneous) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p[i].attributes.empty()) continue;
    if (relatively_far(p[i].attributes[0], affine(coef, p[i].x, homogeneous), affine_scale(coef, p[i].x, homogeneous), kAttributeTolerance))
      return static_cast<int>(i);
  }
  return -1;
}

// --- Pictures --------------------------------------------------------------------------------

using Pt = std::array<double, 2>;
using Pts = std::vector<Pt>;

struct Frame {
  double minx = INFINITY, miny = INFINITY, maxx = -INFINITY, maxy = -INFINITY, scale = 1, w, h, margin = 30;
  Frame(const std::vector<const Pts*>& sets, double w_, double h_) : w(w_), h(h_) {
    for (const auto* s : sets)
      for (const auto& p : *s)
        if (std::isfinite(p[0]) && std::isfinite(p[1]))
          minx = std::min(minx, p[0]), maxx = std::max(maxx, p[0]), miny = std::min(miny, p[1]), maxy = std::max(maxy, p[1]);
    if (!(minx <= maxx)) minx = maxx = miny = maxy = 0;
    const double sx = maxx > minx ? (w - 2 * margin) / (maxx - minx) : 1, sy = maxy > miny ? (h - 2 * margin - 30) / (maxy - miny) : 1;
    scale = std::min(sx, sy);
    if (!std::isfinite(scale) || scale <= 0) scale = 1;
  }
  double x(double v) const { return margin + (v - minx) * scale; }
  double y(double v) const { return h - margin - (v - miny) * scale; }
  std::string points(const Pts& p) const {
    std::string s;
    for (const auto& q : p) s += svg::num(x(q[0])) + "," + svg::num(y(q[1])) + " ";
    return s;
  }
};

// Boundary (grey), subject (blue outline), exact result (green fill), the kernel's result
// (red outline) and the offending vertex (red ring), with two caption lines.
struct ClipPicture {
  std::vector<Pts> guides;  // boundary lines, drawn dashed (open polylines)
  Pts boundary, subject, exact, got;
  std::optional<Pt> mark;
  std::string exact_caption, kernel_caption, note;
  std::string svg(int w, int h) const {
    std::vector<const Pts*> sets{&boundary, &subject, &exact, &got};
    for (const auto& g : guides) sets.push_back(&g);
    Frame f(sets, w, h);
    std::string s = svg::open(w, h) + svg::rect(0, 0, w, h, "#fbfbf8", "#ddd");
    for (const auto& g : guides)
      s += "<polyline points=\"" + f.points(g) + "\" fill=\"none\" stroke=\"#999\" stroke-dasharray=\"5 3\"/>";
    if (!boundary.empty()) s += svg::polygon(f.points(boundary), "#eeeeee", "#888");
    if (!subject.empty()) s += "<polygon points=\"" + f.points(subject) + "\" fill=\"none\" stroke=\"#1f6feb\" stroke-width=\"1.5\"/>";
    if (!exact.empty()) s += svg::polygon(f.points(exact), "#2da44e55", "#2da44e");
    if (!got.empty()) s += "<polygon points=\"" + f.points(got) + "\" fill=\"none\" stroke=\"#d1242f\" stroke-width=\"1.2\" stroke-dasharray=\"3 2\"/>";
    if (mark) s += "<circle cx=\"" + svg::num(f.x((*mark)[0])) + "\" cy=\"" + svg::num(f.y((*mark)[1])) + "\" r=\"7\" fill=\"none\" stroke=\"#d1242f\" stroke-width=\"2\"/>";
    s += svg::text(6, 14, exact_caption, 11, "#2da44e");
    s += svg::text(6, 28, kernel_caption, 11, "#d1242f");
    s += svg::text(6, h - 6, note, 9, "#777");
    return s + svg::close();
  }
};

Pts project(const RatPolygon& p, int a, int b) {
  Pts r;
  for (const auto& v : p) r.push_back({v.x[a].get_d(), v.x[b].get_d()});
  return r;
}
Pts project(const double* c, std::size_t count, std::size_t dim, int a, int b) {
  Pts r;
  for (std::size_t i = 0; i < count; ++i) r.push_back({c[i * dim + a], c[i * dim + b]});
  return r;
}

std::string describe(const std::optional<RatPolygon>& p) {
  if (!p) return "no answer (the evaluation failed)";
  if (p->empty()) return "empty";
  return std::to_string(p->size()) + " vertices";
}

// What a clipped polygon's picture shows: its tags and offending vertex (judge_marked),
// none when the reference rejects the case, non-finite when the kernel had no answer.
template <class Spec>
std::pair<std::uint32_t, int> picture_verdict(const Spec& spec, const double* c, const std::optional<RatPolygon>& got,
                                              const std::optional<RatPolygon>& exact) {
  if (!exact) return {0u, -1};
  if (!got) return {Spec::tags.bit(tags::non_finite), -1};
  return spec.judge_marked(c, *got, *exact);
}

// The two caption lines: the exact result, and the kernel's with the names of its tags.
template <class Table>
void caption(ClipPicture& p, const Table& table, std::uint32_t mask, const std::optional<RatPolygon>& got, const std::optional<RatPolygon>& exact,
             const std::string& kernel) {
  std::string which;
  for (std::size_t i = 0; i < table.size(); ++i)
    if (mask & (1u << i)) which += (which.empty() ? "" : ", ") + std::string(table.list[i].id);
  p.exact_caption = "exact: " + describe(exact);
  p.kernel_caption = kernel + ": " + describe(got) + (which.empty() ? "" : " — " + which);
}

// --- The ops ---------------------------------------------------------------------------------

// Whether the implicit kernel's answer differs from the exact kernel's (both failing with
// an Error counts as agreement: the exact kernel is the reference for which cases exist).
template <class Spec>
std::optional<std::string> implicit_differs(const Spec& spec, const double* c) {
  const auto ex = spec::attempt([&] { return spec.run(ExactKernel{}, c); });
  const auto im = spec::attempt([&] { return spec.run(ImplicitKernel{}, c); });
  if (ex.has_value() != im.has_value() || (ex && spec.answer_json(*ex) != spec.answer_json(*im)))
    return std::string("differs from the implicit kernel's answer");
  return std::nullopt;
}

// What every clip and cull op shares: its section, and answers that are constructions
// (clipped polygons), judged against the exact kernel's.
struct ClipSpec {
  spec::Metadata metadata() const {
    spec::Metadata m;
    m.section = kSection;
    return m;
  }
};


// ---- clip2d ---------------------------------------------------------------------------------
// Case: subject 4 points (8), boundary 4 points (8), attribute a = αx + βy + γ (3).

void convex_quad(Rng& rng, double* out, double unit) {
  for (;;) {
    const double q[8] = {-double(rng.uniform_int(4, 64)), -double(rng.uniform_int(4, 64)), double(rng.uniform_int(4, 64)), -double(rng.uniform_int(4, 64)),
                         double(rng.uniform_int(4, 64)),  double(rng.uniform_int(4, 64)),  -double(rng.uniform_int(4, 64)), double(rng.uniform_int(4, 64))};
    std::vector<Point2<double>> b;
    for (int i = 0; i < 4; ++i) b.push_back({q[2 * i] * unit, q[2 * i + 1] * unit});
    try {
      convex_orientation(FilteredKernel{}, b);
    } catch (const Error&) {
      continue;
    }
    for (int i = 0; i < 4; ++i) out[2 * i] = b[i].x, out[2 * i + 1] = b[i].y;
    return;
  }
}

// Subject vertices on the boundary's edge lines (c + j/8 (d - c)), at its vertices, or on
// a grid; `near` then moves one coordinate by 1-4 float ulps; all scaled by 2^s.
void subject_on_boundary(Rng& rng, const double* boundary, std::size_t count, double* out, bool near) {
  for (std::size_t i = 0; i < count; ++i) {
    const int e = static_cast<int>(rng.uniform_int(0, 3));
    const double* c = boundary + 2 * e;
    const double* d = boundary + 2 * ((e + 1) % 4);
    const int kind = static_cast<int>(rng.uniform_int(0, 3));
    if (kind <= 1) {
      const double t = double(rng.uniform_int(-8, 16)) / 8;
      out[2 * i] = c[0] + t * (d[0] - c[0]), out[2 * i + 1] = c[1] + t * (d[1] - c[1]);
    } else if (kind == 2) {
      out[2 * i] = c[0], out[2 * i + 1] = c[1];
    } else {
      out[2 * i] = double(rng.uniform_int(-80, 80)), out[2 * i + 1] = double(rng.uniform_int(-80, 80));
    }
  }
  if (near) gen::nudge(rng, out, 2 * count);
}

// Whether a polygon is simple, by exact orientation tests: distinct vertices, no vertex on
// an edge it does not bound, and no two edges crossing.
bool simple_polygon(const std::vector<Point2<Rat>>& p) {
  const ExactKernel e;
  const std::size_t n = p.size();
  auto on_segment = [&](const Point2<Rat>& a, const Point2<Rat>& b, const Point2<Rat>& q) {
    return e.orient2d(a, b, q) == Sign::zero && std::min(a.x, b.x) <= q.x && q.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= q.y &&
           q.y <= std::max(a.y, b.y);
  };
  auto opposite = [](Sign s, Sign t) { return to_int(s) * to_int(t) < 0; };
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j)
      if (p[i].x == p[j].x && p[i].y == p[j].y) return false;
    for (std::size_t j = 0; j < n; ++j)  // edge j runs from p[j] to p[j + 1]
      if (j != i && (j + 1) % n != i && on_segment(p[j], p[(j + 1) % n], p[i])) return false;
  }
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 2; j < n; ++j) {
      if ((j + 1) % n == i) continue;  // adjacent edges meet at a vertex
      const auto &a = p[i], &b = p[(i + 1) % n], &q = p[j], &r = p[(j + 1) % n];
      if (opposite(e.orient2d(a, b, q), e.orient2d(a, b, r)) && opposite(e.orient2d(q, r, a), e.orient2d(q, r, b))) return false;
    }
  return true;
}

void scale_case(double* c, std::size_t n, double s) {
  for (std::size_t i = 0; i < n; ++i) c[i] *= s;
}

struct Clip2dSpec : ClipSpec {
  using Answer = RatPolygon;
  static constexpr std::size_t case_size = 19;
  static constexpr auto tags = spec::tag_table(tags::outside_boundary, tags::spurious_empty, tags::lost_area, tags::degenerate_edge,
                                               tags::duplicate_vertex, tags::wrong_attribute, tags::non_finite);
  std::string name() const { return "clip2d"; }
  // run() and eval compile under the implicit kernel (clip2d's cut_at_line), which answers
  // exactly what exact answers (invariant_violation).
  static constexpr bool implicit_points = true;
  bool supports_kernel(const KernelSpec&) const { return true; }
  std::string summary() const {
    return "Sutherland-Hodgman: a polygon clipped by a convex boundary, closed or open inside policy, optional cleanup, attributes interpolated";
  }
  json example() const {
    return {{"subject", {{-1, -1}, {2, -1}, {2, 2}, {-1, 2}}}, {"boundary", {{0, 0}, {4, 0}, {0, 4}}}, {"inside", "closed"}, {"cleanup", true},
            {"attributes", {{0}, {3}, {6}, {3}}}};
  }
  json eval(io::Args& req, const KernelSpec& kernel) const {
    const auto subject = parse_polygon(req.input("subject"), 2, "subject", 3);
    const auto boundary = parse_polygon(req.input("boundary"), 2, "boundary", 3);
    const auto attrs = parse_attributes(req, subject.size());
    Clip2dOptions opt{parse_policy(req), req.flag("cleanup", false)};
    opt.max_work = limits::clip2d_work;
    return with_kernel_or_implicit(kernel, [&](const auto& k) {
      using K = std::decay_t<decltype(k)>;
      using FT = typename K::FT;
      io::Converter<K> conv{k};
      std::vector<Point2<FT>> s, b;
      for (const auto& p : subject) s.push_back(conv.point2(p));
      for (const auto& p : boundary) b.push_back(conv.point2(p));
      const auto out = clip2d(k, make_clip_polygon(k, s, convert_attributes(conv, attrs)), b, opt);
      json answer = polygon_answer(to_rational(k, out), !attrs.empty());
      if (conv.inexact) answer["inexact_input"] = true;
      return answer;
    });
  }
  std::vector<std::string> families() const { return {"random", "on-boundary", "near-boundary"}; }
  void generate(std::size_t family, Rng& rng, double* c) const {
    if (family == 0) {
      gen::uniform_coordinates(rng, c, 8);
      convex_quad(rng, c + 8, 1.0 / 64);
      gen::uniform_coordinates(rng, c + 16, 3);
      return;
    }
    convex_quad(rng, c + 8, 1);
    subject_on_boundary(rng, c + 8, 4, c, false);
    for (int i = 0; i < 3; ++i) c[16 + i] = double(rng.uniform_int(-7, 7));
    const double s = gen::random_scale(rng);
    scale_case(c, 16, s);
    c[18] *= s;  // the attribute's constant term scales with the coordinates
    // After scaling, so that a moved value (a subnormal float, when it was 0) stays a float.
    if (family == 2) gen::nudge(rng, c, 8);
  }
  json request(const double* c) const {
    json attrs = json::array();
    for (int i = 0; i < 4; ++i) attrs.push_back(json::array({io::coordinate(attribute(c, i))}));
    return {{"subject", hex_points(c, 4, 2)}, {"boundary", hex_points(c + 8, 4, 2)}, {"inside", "closed"}, {"cleanup", true}, {"attributes", attrs}};
  }

  static Rat attribute(const double* c, int i) { return Rat(c[16]) * Rat(c[2 * i]) + Rat(c[17]) * Rat(c[2 * i + 1]) + Rat(c[18]); }

  template <class K>
  RatPolygon run(const K& k, const double* c) const {
    using FT = typename K::FT;
    std::vector<Point2<FT>> s, b;
    std::vector<std::vector<AttributeOf<K>>> a;
    for (int i = 0; i < 4; ++i) {
      s.push_back({k.number(c[2 * i]), k.number(c[2 * i + 1])});
      b.push_back({k.number(c[8 + 2 * i]), k.number(c[9 + 2 * i])});
      a.push_back({attribute_value(k, attribute(c, i))});
    }
    return to_rational(k, clip2d(k, make_clip_polygon(k, s, a), b, {InsidePolicy::closed, true}));
  }

  json answer_json(const RatPolygon& p) const { return polygon_answer(p, true); }
  RatPolygon parse_answer(const json& a) const { return parse_polygon_answer(a, 2); }

  // Tags, and the offending vertex (index into the kernel's result) when there is one.
  std::pair<std::uint32_t, int> judge_marked(const double* c, const RatPolygon& got, const RatPolygon& exact) const {
    std::uint32_t m = 0;
    int mark = -1;
    const ExactKernel e;
    std::vector<Point2<Rat>> b;
    for (int i = 0; i < 4; ++i) b.push_back({Rat(c[8 + 2 * i]), Rat(c[9 + 2 * i])});
    const Sign orientation = convex_orientation(e, b);
    for (std::size_t i = 0; i < got.size() && mark < 0; ++i) {
      const Point2<Rat> p{got[i].x[0], got[i].x[1]};
      for (int j = 0; j < 4; ++j)
        if (e.orient2d(b[j], b[(j + 1) % 4], p) == Sign(-to_int(orientation))) {
          m |= tags.bit(tags::outside_boundary);
          mark = static_cast<int>(i);
          break;
        }
    }
    const Rat ea = twice_area(exact), ga = twice_area(got);
    if (got.empty() && !exact.empty()) m |= tags.bit(tags::spurious_empty);
    if (!got.empty() && relatively_far(ga, ea, abs(ea), kAreaTolerance)) m |= tags.bit(tags::lost_area);
    if (const int i = degenerate_vertex(got); i >= 0) m |= tags.bit(tags::degenerate_edge), mark = mark < 0 ? i : mark;
    if (const int i = duplicate_vertex(got); i >= 0) m |= tags.bit(tags::duplicate_vertex), mark = mark < 0 ? i : mark;
    const double coef[3] = {c[16], c[17], c[18]};
    if (const int i = wrong_attribute(got, coef, false); i >= 0) m |= tags.bit(tags::wrong_attribute), mark = mark < 0 ? i : mark;
    return {m, mark};
  }
  std::uint32_t judge(const double* c, const RatPolygon& got, const RatPolygon& exact) const { return judge_marked(c, got, exact).first; }
  // libFuzzer: the implicit kernel answers exactly what the exact kernel answers (equal
  // rational vertices and attributes, or the same error).
  std::optional<std::string> invariant_violation(const double* c) const { return implicit_differs(*this, c); }
  // A library's Boolean operation is defined on simple polygons only (its fill rule decides
  // what a self-intersecting ring covers, where Sutherland-Hodgman sums the winding), so an
  // external subject may refuse a subject polygon that is not simple with bad_argument
  // (docs/peers.md). The refusal passes exactly when the polygon is not simple; refusing a
  // simple one loses its area (spurious-empty when the exact clip has area).
  std::optional<std::uint32_t> refusal_mask(const double* c, ErrorCode code, const RatPolygon& exact) const {
    if (code != ErrorCode::bad_argument) return std::nullopt;
    std::vector<Point2<Rat>> s;
    for (int i = 0; i < 4; ++i) s.push_back({Rat(c[2 * i]), Rat(c[2 * i + 1])});
    if (!simple_polygon(s)) return 0u;
    return exact.empty() ? 0u : tags.bit(tags::spurious_empty);
  }
  std::string picture(const double* c, const std::optional<RatPolygon>& got, const std::optional<RatPolygon>& exact, const std::string& kernel,
                      int w, int h) const {
    ClipPicture p;
    p.subject = project(c, 4, 2, 0, 1);
    p.boundary = project(c + 8, 4, 2, 0, 1);
    if (exact) p.exact = project(*exact, 0, 1);
    if (got) p.got = project(*got, 0, 1);
    const auto [mask, mark] = picture_verdict(*this, c, got, exact);
    if (got && mark >= 0) p.mark = Pt{(*got)[mark].x[0].get_d(), (*got)[mark].x[1].get_d()};
    caption(p, tags, mask, got, exact, kernel);
    p.note = "grey boundary, blue subject, green exact, red dashed " + kernel + ", ring: offending vertex";
    return p.svg(w, h);
  }
};

// ---- clip_crack -----------------------------------------------------------------------------
// Case: a, b, c, d (8) and a boundary of 4 points (8). Triangles (a, b, c) and (b, a, d)
// share the edge ab; both are clipped against the boundary with an attribute that is 0 on
// ab and 1 at the apex, so the vertices on ab are the ones whose attribute is exactly 0.

// What clip_crack answers: both clipped triangles, the first one's cuts on the shared edge,
// and whether the two sets of cuts are bitwise identical (true when a piece has no area).
struct CrackAnswer {
  RatPolygon first, second;
  std::vector<std::vector<Rat>> shared;
  bool identical = true;
};

struct ClipCrackSpec : ClipSpec {
  using Answer = CrackAnswer;
  static constexpr std::size_t case_size = 16;
  static constexpr auto tags = spec::tag_table(tags::crack, tags::non_finite);
  std::string name() const { return "clip_crack"; }
  static constexpr bool implicit_points = true;  // as clip2d
  bool supports_kernel(const KernelSpec&) const { return true; }
  std::optional<std::string> invariant_violation(const double* c) const { return implicit_differs(*this, c); }
  std::string summary() const {
    return "two triangles sharing an edge clipped by one boundary: when both keep area, their vertices on the shared edge must be bitwise identical";
  }
  json example() const {
    return {{"a", {-2, 0.25}}, {"b", {3, 0.5}}, {"c", {0, 3}}, {"d", {0.5, -3}}, {"boundary", {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}}};
  }
  template <class K>
  struct SharedCuts {
    std::array<std::vector<PointOf2<K>>, 2> cuts;
    bool both_faces = true;  // both clipped triangles have area (a zero-area piece cannot open a crack)
  };
  template <class K>
  static SharedCuts<K> shared_cuts(const K& k, const std::array<Point2<typename K::FT>, 4>& v, const std::vector<Point2<typename K::FT>>& boundary,
                                   std::array<RatPolygon, 2>& results) {
    using FT = typename K::FT;
    using A = AttributeOf<K>;
    using P = PointOf2<K>;
    const A zero = attribute_value(k, Rat(0)), one = attribute_value(k, Rat(1));
    const auto t1 = make_clip_polygon(k, std::vector<Point2<FT>>{v[0], v[1], v[2]}, std::vector<std::vector<A>>{{zero}, {zero}, {one}});
    const auto t2 = make_clip_polygon(k, std::vector<Point2<FT>>{v[1], v[0], v[3]}, std::vector<std::vector<A>>{{zero}, {zero}, {one}});
    SharedCuts<K> out;
    int i = 0;
    for (const auto& t : {t1, t2}) {
      const auto r = clip2d(k, t, boundary);
      results[i] = to_rational(k, r);
      if (sgn(twice_area(results[i])) == 0) out.both_faces = false;
      auto& cuts = out.cuts[i];
      for (const auto& x : r)
        if (k.sign(x.attributes[0]) == Sign::zero) cuts.push_back(x.point);
      // As a set: a result may pass through one cut twice (at a boundary corner).
      std::sort(cuts.begin(), cuts.end(), [&](const P& p, const P& q) { return compare_lexicographic(k, p, q) == Sign::negative; });
      cuts.erase(std::unique(cuts.begin(), cuts.end(), [&](const P& p, const P& q) { return compare_lexicographic(k, p, q) == Sign::zero; }), cuts.end());
      ++i;
    }
    return out;
  }
  template <class K>
  static bool identical(const K& k, const SharedCuts<K>& s) {
    if (!s.both_faces) return true;
    const auto& cuts = s.cuts;
    if (cuts[0].size() != cuts[1].size()) return false;
    for (std::size_t i = 0; i < cuts[0].size(); ++i)
      if (compare_lexicographic(k, cuts[0][i], cuts[1][i]) != Sign::zero) return false;
    return true;
  }
  template <class K>
  static CrackAnswer crack_answer(const K& k, const std::array<Point2<typename K::FT>, 4>& v, const std::vector<Point2<typename K::FT>>& boundary) {
    CrackAnswer a;
    std::array<RatPolygon, 2> results;
    const auto cuts = shared_cuts(k, v, boundary, results);
    a.first = std::move(results[0]), a.second = std::move(results[1]);
    for (const auto& q : cuts.cuts[0]) a.shared.push_back(rational_coordinates(k, q));
    a.identical = identical(k, cuts);
    return a;
  }
  json eval(io::Args& req, const KernelSpec& kernel) const {
    std::array<std::vector<Rat>, 4> v;
    const char* names[] = {"a", "b", "c", "d"};
    for (int i = 0; i < 4; ++i) v[i] = io::parse_coordinates(req.input(names[i]), 2, names[i]);
    const auto boundary = parse_polygon(req.input("boundary"), 2, "boundary", 3);
    limits::check(boundary.size(), limits::clip_crack_boundary, "boundary", "vertices");
    return spec::evaluate_or_implicit(kernel, [&](const auto& k, auto& conv) {
      using K = std::decay_t<decltype(k)>;
      std::array<Point2<typename K::FT>, 4> p{conv.point2(v[0]), conv.point2(v[1]), conv.point2(v[2]), conv.point2(v[3])};
      std::vector<Point2<typename K::FT>> b;
      for (const auto& q : boundary) b.push_back(conv.point2(q));
      return answer_json(crack_answer(k, p, b));
    });
  }
  std::vector<std::string> families() const { return {"random", "on-boundary", "near-boundary"}; }
  void generate(std::size_t family, Rng& rng, double* c) const {
    if (family == 0) {
      gen::uniform_coordinates(rng, c, 8);
      convex_quad(rng, c + 8, 1.0 / 64);
      return;
    }
    convex_quad(rng, c + 8, 1);
    subject_on_boundary(rng, c + 8, 4, c, false);
    scale_case(c, 16, gen::random_scale(rng));
    if (family == 2) gen::nudge(rng, c, 8);  // after scaling: a moved value stays a float
  }
  json request(const double* c) const {
    return {{"a", hex_point(c, 2)}, {"b", hex_point(c + 2, 2)}, {"c", hex_point(c + 4, 2)}, {"d", hex_point(c + 6, 2)},
            {"boundary", hex_points(c + 8, 4, 2)}};
  }
  template <class K>
  CrackAnswer run(const K& k, const double* c) const {
    using P = Point2<typename K::FT>;
    auto pt = [&](int i) { return P{k.number(c[2 * i]), k.number(c[2 * i + 1])}; };
    const std::array<P, 4> v{pt(0), pt(1), pt(2), pt(3)};
    std::vector<P> b;
    for (int i = 0; i < 4; ++i) b.push_back(pt(4 + i));
    return crack_answer(k, v, b);
  }
  json answer_json(const CrackAnswer& a) const {
    json shared = json::array();
    for (const auto& q : a.shared) shared.push_back(json::array({io::coordinate(q[0]), io::coordinate(q[1])}));
    return {{"first", polygon_points(a.first)}, {"second", polygon_points(a.second)}, {"shared_edge_vertices", shared}, {"identical", a.identical}};
  }
  CrackAnswer parse_answer(const json& answer) const {
    CrackAnswer a;
    a.first = parse_answer_polygon(spec::answer_member(answer, "first"), nullptr, 2, "answer.first");
    a.second = parse_answer_polygon(spec::answer_member(answer, "second"), nullptr, 2, "answer.second");
    for (const auto& v : parse_answer_polygon(spec::answer_member(answer, "shared_edge_vertices"), nullptr, 2, "answer.shared_edge_vertices"))
      a.shared.push_back(v.x);
    const json& same = spec::answer_member(answer, "identical");
    if (!same.is_boolean()) throw Error(ErrorCode::bad_argument, "answer: \"identical\" must be true or false");
    a.identical = same.get<bool>();
    return a;
  }
  // The subject's own verdict on its cuts: they are its constructions, which only it can
  // compare bitwise (the exact answer only tells that the case is valid).
  std::uint32_t judge(const double*, const CrackAnswer& got, const CrackAnswer&) const { return got.identical ? 0 : tags.bit(tags::crack); }
  std::string picture(const double* c, const std::optional<CrackAnswer>& got, const std::optional<CrackAnswer>&, const std::string& kernel, int w,
                      int h) const {
    ClipPicture p;
    p.boundary = project(c + 8, 4, 2, 0, 1);
    p.subject = {{c[0], c[1]}, {c[2], c[3]}, {c[4], c[5]}, {c[0], c[1]}, {c[6], c[7]}, {c[2], c[3]}};
    if (got) p.exact = project(got->first, 0, 1), p.got = project(got->second, 0, 1);
    p.exact_caption = "first triangle clipped (green), second (red dashed)";
    p.kernel_caption = kernel + ": " + (!got ? "no answer" : (got->identical ? "shared cuts bitwise identical" : "crack: the shared cuts differ"));
    p.note = "blue: the two triangles sharing edge ab; grey: boundary";
    return p.svg(w, h);
  }
};

// ---- clip_near ------------------------------------------------------------------------------
// Case: 4 points (12), zn (1), attribute a = αx + βy + γz + δ (4).

struct ClipNearSpec : ClipSpec {
  using Answer = RatPolygon;
  static constexpr std::size_t case_size = 17;
  static constexpr auto tags =
      spec::tag_table(tags::behind_near_plane, tags::spurious_empty, tags::duplicate_vertex, tags::wrong_attribute, tags::non_finite);
  std::string name() const { return "clip_near"; }
  // run() and eval compile under the implicit kernel (clip_near's cut_at_z), which answers
  // exactly what exact answers (invariant_violation).
  static constexpr bool implicit_points = true;
  bool supports_kernel(const KernelSpec&) const { return true; }
  std::optional<std::string> invariant_violation(const double* c) const { return implicit_differs(*this, c); }
  std::string summary() const { return "a camera-space polygon clipped by the near plane z = zn < 0 (visible side z <= zn), attributes interpolated"; }
  json example() const {
    return {{"polygon", {{0, 0, 0}, {8, 4, -4}, {0, 4, -4}}}, {"zn", -1}, {"attributes", {{10}, {30}, {30}}}};
  }
  json eval(io::Args& req, const KernelSpec& kernel) const {
    const auto poly = parse_polygon(req.input("polygon"), 3, "polygon", 3);
    const auto attrs = parse_attributes(req, poly.size());
    const Rat zn = io::parse_number(req.input("zn"), "zn");
    const InsidePolicy inside = parse_policy(req);
    return with_kernel_or_implicit(kernel, [&](const auto& k) {
      using K = std::decay_t<decltype(k)>;
      io::Converter<K> conv{k};
      std::vector<Point3<typename K::FT>> pts;
      for (const auto& p : poly) pts.push_back(conv.point3(p));
      const auto out = clip_near(k, make_clip_polygon(k, pts, convert_attributes(conv, attrs)), conv(zn), {inside});
      json answer = polygon_answer(to_rational(k, out), !attrs.empty());
      if (conv.inexact) answer["inexact_input"] = true;
      return answer;
    });
  }
  std::vector<std::string> families() const { return {"random", "on-plane", "near-plane"}; }
  void generate(std::size_t family, Rng& rng, double* c) const {
    if (family == 0) {
      gen::uniform_coordinates(rng, c, 12);
      // z in [-2.5, 1.5), zn in [-1, 0): rounded to floats, so every kernel sees them alike.
      for (int i = 0; i < 4; ++i) c[3 * i + 2] = to_float_grid(c[3 * i + 2] * 2 - 0.5);
      c[12] = to_float_grid(-std::fabs(gen::uniform_coordinate(rng)) - 0x1p-10);
      gen::uniform_coordinates(rng, c + 13, 4);
      return;
    }
    c[12] = -double(rng.uniform_int(1, 64));
    for (int i = 0; i < 4; ++i) {
      c[3 * i] = double(rng.uniform_int(-64, 64)), c[3 * i + 1] = double(rng.uniform_int(-64, 64));
      c[3 * i + 2] = rng.coin() ? c[12] : c[12] + double(rng.uniform_int(-64, 64));
    }
    for (int i = 0; i < 4; ++i) c[13 + i] = double(rng.uniform_int(-7, 7));
    const double s = gen::random_scale(rng);
    scale_case(c, 13, s);
    c[16] *= s;
    if (family == 2) {  // after scaling, so that a moved value stays a float; zn stays negative
      gen::nudge(rng, c, 12);
      if (rng.coin()) c[12] = gen::float_ulps(c[12], rng.coin() ? 1 : -1);
    }
  }
  static Rat attribute(const double* c, int i) {
    return Rat(c[13]) * Rat(c[3 * i]) + Rat(c[14]) * Rat(c[3 * i + 1]) + Rat(c[15]) * Rat(c[3 * i + 2]) + Rat(c[16]);
  }
  json request(const double* c) const {
    json attrs = json::array();
    for (int i = 0; i < 4; ++i) attrs.push_back(json::array({io::coordinate(attribute(c, i))}));
    return {{"polygon", hex_points(c, 4, 3)}, {"zn", hexfloat(c[12])}, {"attributes", attrs}};
  }
  template <class K>
  RatPolygon run(const K& k, const double* c) const {
    using FT = typename K::FT;
    std::vector<Point3<FT>> s;
    std::vector<std::vector<AttributeOf<K>>> a;
    for (int i = 0; i < 4; ++i)
      s.push_back({k.number(c[3 * i]), k.number(c[3 * i + 1]), k.number(c[3 * i + 2])}), a.push_back({attribute_value(k, attribute(c, i))});
    return to_rational(k, clip_near(k, make_clip_polygon(k, s, a), k.number(c[12])));
  }
  json answer_json(const RatPolygon& p) const { return polygon_answer(p, true); }
  RatPolygon parse_answer(const json& a) const { return parse_polygon_answer(a, 3); }
  std::pair<std::uint32_t, int> judge_marked(const double* c, const RatPolygon& got, const RatPolygon& exact) const {
    std::uint32_t m = 0;
    int mark = -1;
    const Rat zn(c[12]);
    for (std::size_t i = 0; i < got.size(); ++i)
      if (got[i].x[2] > zn) {
        m |= tags.bit(tags::behind_near_plane), mark = static_cast<int>(i);
        break;
      }
    if (got.empty() && !exact.empty()) m |= tags.bit(tags::spurious_empty);
    if (duplicate_vertex(got) >= 0 && duplicate_vertex(exact) < 0) m |= tags.bit(tags::duplicate_vertex), mark = mark < 0 ? duplicate_vertex(got) : mark;
    const double coef[4] = {c[13], c[14], c[15], c[16]};
    if (const int i = wrong_attribute(got, coef, false); i >= 0) m |= tags.bit(tags::wrong_attribute), mark = mark < 0 ? i : mark;
    return {m, mark};
  }
  std::uint32_t judge(const double* c, const RatPolygon& got, const RatPolygon& exact) const { return judge_marked(c, got, exact).first; }
  std::string picture(const double* c, const std::optional<RatPolygon>& got, const std::optional<RatPolygon>& exact, const std::string& kernel,
                      int w, int h) const {
    // Side view: x horizontally, z vertically, the near plane as a dashed line.
    ClipPicture p;
    p.subject = project(c, 4, 3, 0, 2);
    if (exact) p.exact = project(*exact, 0, 2);
    if (got) p.got = project(*got, 0, 2);
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& q : p.subject) lo = std::min(lo, q[0]), hi = std::max(hi, q[0]);
    p.guides.push_back({{lo, c[12]}, {hi, c[12]}});
    const auto [mask, mark] = picture_verdict(*this, c, got, exact);
    if (got && mark >= 0) p.mark = Pt{(*got)[mark].x[0].get_d(), (*got)[mark].x[2].get_d()};
    caption(p, tags, mask, got, exact, kernel);
    p.note = "side view (x right, z up); dashed: near plane z = zn; visible below it";
    return p.svg(w, h);
  }
};

// ---- clip_frustum ---------------------------------------------------------------------------
// Case: 3 homogeneous points (12), attribute a = αx + βy + γz + δw (4), depth flag (1: >= 0.5
// means zero-to-one).

struct ClipFrustumSpec : ClipSpec {
  using Answer = RatPolygon;
  static constexpr std::size_t case_size = 17;
  static constexpr auto tags =
      spec::tag_table(tags::outside_boundary, tags::spurious_empty, tags::duplicate_vertex, tags::wrong_attribute, tags::non_finite);
  std::string name() const { return "clip_frustum"; }
  // run() and eval compile under the implicit kernel (clip_frustum's clip-space cuts), which
  // answers exactly what exact answers (invariant_violation).
  static constexpr bool implicit_points = true;
  bool supports_kernel(const KernelSpec&) const { return true; }
  std::optional<std::string> invariant_violation(const double* c) const { return implicit_differs(*this, c); }
  std::string summary() const {
    return "a polygon clipped in homogeneous clip space by -w <= x, y, z <= w (or 0 <= z <= w), correct for w <= 0, attributes in clip space";
  }
  json example() const {
    return {{"polygon", {{0, 0, 0.5, 1}, {0.5, 0, 0.5, 1}, {0, 0, -3, -2}}}, {"depth", "gl"}, {"attributes", {{1}, {2}, {3}}}};
  }
  static DepthRange parse_depth(io::Args& req) {
    return req.choice("depth", "gl", {"gl", "zero-to-one"}) == "gl" ? DepthRange::gl : DepthRange::zero_to_one;
  }
  json eval(io::Args& req, const KernelSpec& kernel) const {
    const auto poly = parse_polygon(req.input("polygon"), 4, "polygon", 3);
    const auto attrs = parse_attributes(req, poly.size());
    const DepthRange depth = parse_depth(req);
    const InsidePolicy inside = parse_policy(req);
    return with_kernel_or_implicit(kernel, [&](const auto& k) {
      using K = std::decay_t<decltype(k)>;
      io::Converter<K> conv{k};
      std::vector<Point4<typename K::FT>> pts;
      for (const auto& p : poly) pts.push_back(point4(conv, p));
      const auto out = clip_frustum(k, make_clip_polygon(k, pts, convert_attributes(conv, attrs)), {depth, inside});
      json answer = polygon_answer(to_rational(k, out), !attrs.empty());
      if (conv.inexact) answer["inexact_input"] = true;
      return answer;
    });
  }
  std::vector<std::string> families() const { return {"random", "on-plane", "near-plane"}; }
  void generate(std::size_t family, Rng& rng, double* c) const {
    c[16] = rng.coin() ? 1 : 0;
    if (family == 0) {
      for (int i = 0; i < 12; ++i) c[i] = 2 * gen::uniform_coordinate(rng);
      for (int i = 0; i < 3; ++i) c[4 * i + 3] = to_float_grid(gen::uniform_coordinate(rng) * 1.5 + 0.5);  // w in [-1, 2), a float
      gen::uniform_coordinates(rng, c + 12, 4);
      return;
    }
    // Vertices with coordinates exactly ±w (on a clip plane) or 0 on a small grid, some
    // with w <= 0.
    for (int i = 0; i < 3; ++i) {
      const double w = double(rng.uniform_int(-4, 32));
      c[4 * i + 3] = w;
      for (int a = 0; a < 3; ++a) {
        const int kind = static_cast<int>(rng.uniform_int(0, 3));
        c[4 * i + a] = kind == 0 ? w : (kind == 1 ? -w : double(rng.uniform_int(-48, 48)));
      }
    }
    for (int i = 0; i < 4; ++i) c[12 + i] = double(rng.uniform_int(-7, 7));
    scale_case(c, 12, gen::random_scale(rng));
    if (family == 2) gen::nudge(rng, c, 12);  // after scaling: a moved value stays a float
  }
  static Rat attribute(const double* c, int i) {
    Rat s = 0;
    for (int a = 0; a < 4; ++a) s += Rat(c[12 + a]) * Rat(c[4 * i + a]);
    return s;
  }
  json request(const double* c) const {
    json attrs = json::array();
    for (int i = 0; i < 3; ++i) attrs.push_back(json::array({io::coordinate(attribute(c, i))}));
    return {{"polygon", hex_points(c, 3, 4)}, {"depth", c[16] >= 0.5 ? "zero-to-one" : "gl"}, {"attributes", attrs}};
  }
  static DepthRange depth_of(const double* c) { return c[16] >= 0.5 ? DepthRange::zero_to_one : DepthRange::gl; }
  template <class K>
  RatPolygon run(const K& k, const double* c) const {
    using FT = typename K::FT;
    std::vector<Point4<FT>> s;
    std::vector<std::vector<AttributeOf<K>>> a;
    for (int i = 0; i < 3; ++i)
      s.push_back({k.number(c[4 * i]), k.number(c[4 * i + 1]), k.number(c[4 * i + 2]), k.number(c[4 * i + 3])}),
          a.push_back({attribute_value(k, attribute(c, i))});
    return to_rational(k, clip_frustum(k, make_clip_polygon(k, s, a), {depth_of(c)}));
  }
  json answer_json(const RatPolygon& p) const { return polygon_answer(p, true); }
  RatPolygon parse_answer(const json& a) const { return parse_polygon_answer(a, 4); }
  std::pair<std::uint32_t, int> judge_marked(const double* c, const RatPolygon& got, const RatPolygon& exact) const {
    std::uint32_t m = 0;
    int mark = -1;
    const ExactKernel e;
    for (std::size_t i = 0; i < got.size() && mark < 0; ++i) {
      const auto& x = got[i].x;
      for (int plane = 0; plane < 6; ++plane)
        if (frustum_side(e, Point4<Rat>{x[0], x[1], x[2], x[3]}, plane, depth_of(c)) == Sign::negative) {
          m |= tags.bit(tags::outside_boundary), mark = static_cast<int>(i);
          break;
        }
    }
    if (got.empty() && !exact.empty()) m |= tags.bit(tags::spurious_empty);
    if (duplicate_vertex(got) >= 0 && duplicate_vertex(exact) < 0) m |= tags.bit(tags::duplicate_vertex), mark = mark < 0 ? duplicate_vertex(got) : mark;
    const double coef[4] = {c[12], c[13], c[14], c[15]};
    if (const int i = wrong_attribute(got, coef, true); i >= 0) m |= tags.bit(tags::wrong_attribute), mark = mark < 0 ? i : mark;
    return {m, mark};
  }
  std::uint32_t judge(const double* c, const RatPolygon& got, const RatPolygon& exact) const { return judge_marked(c, got, exact).first; }
  std::string picture(const double* c, const std::optional<RatPolygon>& got, const std::optional<RatPolygon>& exact, const std::string& kernel,
                      int w, int h) const {
    // The (x, w) plane: the planes w = x and w = -x as dashed lines, the eye's w = 0 below.
    ClipPicture p;
    p.subject = project(c, 3, 4, 0, 3);
    if (exact) p.exact = project(*exact, 0, 3);
    if (got) p.got = project(*got, 0, 3);
    double r = 0;
    for (const auto& q : p.subject) r = std::max({r, std::fabs(q[0]), std::fabs(q[1])});
    p.guides.push_back({{-r, r}, {0, 0}, {r, r}});
    const auto [mask, mark] = picture_verdict(*this, c, got, exact);
    if (got && mark >= 0) p.mark = Pt{(*got)[mark].x[0].get_d(), (*got)[mark].x[3].get_d()};
    caption(p, tags, mask, got, exact, kernel);
    p.note = "projection on (x right, w up); dashed: w = |x|, the x planes; inside is above";
    return p.svg(w, h);
  }
};

// ---- cull_frustum ---------------------------------------------------------------------------
// Case: kind (0 triangle, 1 box, 2 sphere), 6 planes (24: normal, offset), object (9:
// triangle p q r; box min max; sphere centre, radius).

// The six inward planes of a camera, computed in double (tan, sqrt) before any kernel sees
// them: every kernel then receives the same plane coefficients.
std::array<std::array<double, 4>, 6> camera_planes(io::Args& f) {
  auto vec = [&](const char* key) {
    const auto v = io::parse_coordinates(f.input(key), 3, std::string("frustum.") + key);
    return std::array<double, 3>{v[0].get_d(), v[1].get_d(), v[2].get_d()};
  };
  auto scalar = [&](const char* key) { return io::parse_number(f.input(key), std::string("frustum.") + key).get_d(); };
  const auto eye = vec("eye"), target = vec("target"), up = vec("up");
  const double fov = scalar("fov_y_degrees"), aspect = scalar("aspect"), znear = scalar("near"), zfar = scalar("far");
  if (!(fov > 0 && fov < 180)) throw Error(ErrorCode::bad_argument, "frustum.fov_y_degrees: expected 0 < fov < 180");
  if (!(aspect > 0)) throw Error(ErrorCode::bad_argument, "frustum.aspect: expected > 0");
  if (!(znear > 0 && zfar > znear)) throw Error(ErrorCode::bad_argument, "frustum: expected 0 < near < far");
  auto sub = [](auto a, auto b) { return std::array<double, 3>{a[0] - b[0], a[1] - b[1], a[2] - b[2]}; };
  auto crs = [](auto a, auto b) { return std::array<double, 3>{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; };
  auto dt = [](auto a, auto b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  auto unit = [&](std::array<double, 3> a, const char* what) {
    const double l = std::sqrt(dt(a, a));
    if (!(l > 0) || !std::isfinite(l)) throw Error(ErrorCode::degenerate, std::string("frustum: ") + what);
    return std::array<double, 3>{a[0] / l, a[1] / l, a[2] / l};
  };
  const auto fw = unit(sub(target, eye), "eye and target coincide");
  const auto rt = unit(crs(fw, up), "up is parallel to the view direction");
  const auto u = crs(rt, fw);
  const double ty = std::tan(fov * 3.14159265358979323846 / 360), tx = ty * aspect;
  std::array<std::array<double, 3>, 6> n;
  n[0] = fw;                                                                      // near
  n[1] = {-fw[0], -fw[1], -fw[2]};                                                // far
  for (int i = 0; i < 3; ++i) n[2][i] = tx * fw[i] + rt[i], n[3][i] = tx * fw[i] - rt[i];  // left, right
  for (int i = 0; i < 3; ++i) n[4][i] = ty * fw[i] + u[i], n[5][i] = ty * fw[i] - u[i];    // bottom, top
  std::array<std::array<double, 4>, 6> planes;
  for (int p = 0; p < 6; ++p) planes[p] = {n[p][0], n[p][1], n[p][2], -dt(n[p], eye)};
  planes[0][3] -= znear;
  planes[1][3] += zfar;
  return planes;
}

struct CullFrustumSpec : ClipSpec {
  using Answer = bool;  // culled
  static constexpr std::size_t case_size = 34;
  static constexpr auto tags = spec::tag_table(tags::false_cull, tags::non_finite);
  std::string name() const { return "cull_frustum"; }
  // run() and eval compile under the implicit kernel. The planes are inputs (a camera's
  // are computed in double before any kernel sees them), every decision is side_of_plane or
  // a sign on input numbers (filtered), and the sphere test's (n·c + d)² − r² n·n is
  // evaluated in rationals (DecisionOf): it answers what exact answers.
  static constexpr bool implicit_points = true;
  bool supports_kernel(const KernelSpec&) const { return true; }
  std::string summary() const {
    return "conservative frustum culling of a polygon, box or sphere: culled only when entirely outside one plane";
  }
  json example() const {
    return {{"sphere", {{"center", {0, 0, -5}}, {"radius", 1}}},
            {"frustum", {{"eye", {0, 0, 0}}, {"target", {0, 0, -1}}, {"up", {0, 1, 0}}, {"fov_y_degrees", 90}, {"aspect", 1}, {"near", 1}, {"far", 100}}}};
  }
  json eval(io::Args& req, const KernelSpec& kernel) const {
    if (!req.input("frustum").is_object()) throw Error(ErrorCode::bad_argument, "frustum: expected {\"planes\": [...]} or a camera");
    io::Args& f = req.object("frustum");
    std::array<std::array<Rat, 4>, 6> planes;
    if (f.has("planes")) {
      const json& ps = f.input("planes");
      if (!ps.is_array() || ps.size() != 6) throw Error(ErrorCode::wrong_arity, "frustum.planes: expected 6 planes");
      for (int i = 0; i < 6; ++i) {
        io::Args plane(ps[i], "frustum.planes[" + std::to_string(i) + "]");
        const auto nrm = io::parse_coordinates(plane.input("normal"), 3, "frustum.planes.normal");
        planes[i] = {nrm[0], nrm[1], nrm[2], io::parse_number(plane.input("offset"), "frustum.planes.offset")};
        plane.finish();
      }
    } else {
      const auto cam = camera_planes(f);
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 4; ++j) planes[i][j] = Rat(cam[i][j]);
    }
    const int kinds = req.has("polygon") + req.has("box") + req.has("sphere");
    if (kinds != 1) throw Error(ErrorCode::bad_argument, "expected exactly one of \"polygon\", \"box\", \"sphere\"");
    RatPoints object;
    int kind = 0;
    if (req.has("polygon")) object = parse_polygon(req.input("polygon"), 3, "polygon", 1);
    else if (req.has("box")) kind = 1, object = parse_polygon(req.input("box"), 3, "box", 2);
    else {
      kind = 2;
      if (!req.input("sphere").is_object()) throw Error(ErrorCode::bad_argument, "sphere: expected {\"center\": c, \"radius\": r}");
      io::Args& s = req.object("sphere");
      object.push_back(io::parse_coordinates(s.input("center"), 3, "sphere.center"));
      object.push_back({io::parse_number(s.input("radius"), "sphere.radius")});
    }
    if (kind == 1 && object.size() != 2) throw Error(ErrorCode::wrong_arity, "box: expected [min, max]");
    return spec::evaluate_or_implicit(kernel, [&](const auto& k, auto& conv) {
      using K = std::decay_t<decltype(k)>;
      auto plane = [&](int i) {
        return Plane3<typename K::FT>{{conv(planes[i][0]), conv(planes[i][1]), conv(planes[i][2])}, conv(planes[i][3])};
      };
      const Frustum<typename K::FT> fr{{plane(0), plane(1), plane(2), plane(3), plane(4), plane(5)}};
      check_frustum(k, fr);
      bool culled;
      if (kind == 0) {
        std::vector<Point3<typename K::FT>> pts;
        for (const auto& p : object) pts.push_back(conv.point3(p));
        culled = cull_polygon(k, fr, pts);
      } else if (kind == 1) {
        culled = cull_box(k, fr, {conv.point3(object[0]), conv.point3(object[1])});
      } else {
        culled = cull_sphere(k, fr, {conv.point3(object[0]), conv(object[1][0])});
      }
      return answer_json(culled);
    });
  }
  std::vector<std::string> families() const { return {"random", "tangent", "near-tangent"}; }
  void generate(std::size_t family, Rng& rng, double* c) const {
    c[0] = double(rng.uniform_int(0, 2));
    double* pl = c + 1;
    double* ob = c + 25;
    if (family == 0) {
      // A camera at a random place looking at a random target, planes rounded to floats.
      const json cam = {{"eye", {rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2)}},
                        {"target", {rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2)}},
                        {"up", {0, 1, 0}}, {"fov_y_degrees", rng.uniform(20, 120)}, {"aspect", rng.uniform(0.5, 2)},
                        {"near", rng.uniform(0.01, 0.5)}, {"far", rng.uniform(5, 50)}};
      std::array<std::array<double, 4>, 6> planes{};
      try {
        io::Args cam_args(cam, "frustum");
        planes = camera_planes(cam_args);
      } catch (const Error&) {
        planes = {{{0, 0, -1, -1}, {0, 0, 1, 10}, {1, 0, -1, 0}, {-1, 0, -1, 0}, {0, 1, -1, 0}, {0, -1, -1, 0}}};
      }
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 4; ++j) pl[4 * i + j] = to_float_grid(planes[i][j]);
      for (int i = 0; i < 9; ++i) ob[i] = 4 * gen::uniform_coordinate(rng);
      if (c[0] == 1)
        for (int i = 0; i < 3; ++i)
          if (ob[i] > ob[3 + i]) std::swap(ob[i], ob[3 + i]);
      if (c[0] == 2) ob[3] = std::fabs(ob[3]);
      return;
    }
    // Planes with Pythagorean integer normals (|n| = 5 or 13) and integer offsets, and an
    // object exactly touching one plane from outside; near-tangent moves one number by
    // 1-4 ulps. Everything scaled by 2^s (planes' offsets and objects alike).
    static const int normals[][3] = {{3, 4, 0}, {0, 3, 4}, {4, 0, 3}, {-3, 4, 0}, {0, -3, 4}, {4, 0, -3}, {5, 12, 0}, {0, 5, -12}, {12, 0, 5}};
    for (int i = 0; i < 6; ++i) {
      const auto& n = normals[rng.uniform_int(0, 8)];
      const double sgn = rng.coin() ? 1 : -1;
      pl[4 * i] = sgn * n[0], pl[4 * i + 1] = sgn * n[1], pl[4 * i + 2] = sgn * n[2], pl[4 * i + 3] = double(rng.uniform_int(-40, 40));
    }
    const int t = static_cast<int>(rng.uniform_int(0, 5));
    const double* h = pl + 4 * t;
    const double len = std::fabs(h[0]) + std::fabs(h[1]) + std::fabs(h[2]) == 7 ? 5 : 13;  // |n| for the triples above
    auto value = [&](const double* p) { return h[0] * p[0] + h[1] * p[1] + h[2] * p[2] + h[3]; };
    for (;;) {
      for (int i = 0; i < 9; ++i) ob[i] = double(rng.uniform_int(-60, 60));
      if (c[0] == 0) {  // a triangle with one vertex on plane t, the others outside it
        // (drawn until the plane value is 0: small integers make that a matter of a few hundred draws)
        if (value(ob) != 0 || value(ob + 3) >= 0 || value(ob + 6) >= 0) continue;
      } else if (c[0] == 1) {
        for (int i = 0; i < 3; ++i)
          if (ob[i] > ob[3 + i]) std::swap(ob[i], ob[3 + i]);
        const double p[3] = {h[0] >= 0 ? ob[3] : ob[0], h[1] >= 0 ? ob[4] : ob[1], h[2] >= 0 ? ob[5] : ob[2]};
        if (value(p) != 0) continue;  // the box's farthest corner on the plane
      } else {
        const double v = value(ob);
        if (!(v < 0) || std::fmod(-v, len) != 0) continue;
        ob[3] = -v / len;  // exactly tangent
      }
      break;
    }
    const double s = gen::random_scale(rng);
    for (int i = 0; i < 6; ++i) pl[4 * i + 3] *= s;
    scale_case(ob, 9, s);
    if (family == 2) gen::nudge(rng, ob, c[0] == 2 ? 4 : (c[0] == 1 ? 6 : 9));  // after scaling: stays a float
  }
  json request(const double* c) const {
    json planes = json::array();
    for (int i = 0; i < 6; ++i) planes.push_back({{"normal", hex_point(c + 1 + 4 * i, 3)}, {"offset", hexfloat(c[4 + 4 * i])}});
    json r = {{"frustum", {{"planes", planes}}}};
    const double* ob = c + 25;
    const int kind = kind_of(c);
    if (kind == 0) r["polygon"] = hex_points(ob, 3, 3);
    else if (kind == 1) r["box"] = hex_points(ob, 2, 3);
    else r["sphere"] = {{"center", hex_point(ob, 3)}, {"radius", hexfloat(ob[3])}};
    return r;
  }
  static int kind_of(const double* c) { return c[0] >= 1.5 ? 2 : (c[0] >= 0.5 ? 1 : 0); }
  template <class K>
  bool run(const K& k, const double* c) const {
    using FT = typename K::FT;
    using P = Point3<FT>;
    auto plane = [&](int i) {
      const double* p = c + 1 + 4 * i;
      return Plane3<FT>{{k.number(p[0]), k.number(p[1]), k.number(p[2])}, k.number(p[3])};
    };
    const Frustum<FT> fr{{plane(0), plane(1), plane(2), plane(3), plane(4), plane(5)}};
    check_frustum(k, fr);
    const double* ob = c + 25;
    auto pt = [&](int i) { return P{k.number(ob[3 * i]), k.number(ob[3 * i + 1]), k.number(ob[3 * i + 2])}; };
    switch (kind_of(c)) {
      case 0: return cull_polygon(k, fr, {pt(0), pt(1), pt(2)});
      case 1: return cull_box(k, fr, {pt(0), pt(1)});
      default: return cull_sphere(k, fr, {pt(0), k.number(ob[3])});
    }
  }
  json answer_json(bool culled) const { return {{"culled", culled}}; }
  bool parse_answer(const json& a) const {
    const json& v = spec::answer_member(a, "culled");
    if (!v.is_boolean()) throw Error(ErrorCode::bad_argument, "answer: \"culled\" must be true or false");
    return v.get<bool>();
  }
  std::uint32_t judge(const double*, bool got, bool exact) const { return got && !exact ? tags.bit(tags::false_cull) : 0; }
  // libFuzzer: the exact kernel against the independent reference (differential() under
  // exact compares the exact kernel with itself), and the implicit kernel against exact.
  std::optional<std::string> invariant_violation(const double* c) const {
    if (auto v = cull_frustum_reference_violation(c)) return v;
    return implicit_differs(*this, c);
  }
  std::string picture(const double* c, const std::optional<bool>& got, const std::optional<bool>& exact, const std::string& kernel, int w, int h) const {
    const char* kinds[] = {"triangle", "box", "sphere"};
    auto word = [](const std::optional<bool>& b) { return !b ? std::string("no answer") : (*b ? std::string("culled") : std::string("kept")); };
    std::string s = svg::open(w, h) + svg::rect(0, 0, w, h, "#fbfbf8", "#ddd");
    // Schematic: the plane as a line, the object on its exact side (touching when kept by exact).
    const double y0 = h / 2.0 + 10;
    s += svg::line(20, y0, w - 20, y0, "#1f6feb", 2) + svg::text(24, y0 - 6, "frustum plane (inside above)", 10, "#1f6feb");
    const double cy = exact && *exact ? y0 + 40 : y0 + 26;
    s += "<circle cx=\"" + svg::num(w / 2.0) + "\" cy=\"" + svg::num(cy) + "\" r=\"26\" fill=\"#2da44e33\" stroke=\"#2da44e\"/>";
    s += svg::text(6, 14, std::string("exact: ") + kinds[kind_of(c)] + " " + word(exact), 11, "#2da44e");
    s += svg::text(6, 28, kernel + ": " + word(got), 11, "#d1242f");
    s += svg::text(6, h - 6, "schematic: the object touches or crosses the plane", 9, "#777");
    return s + svg::close();
  }
};

// ---- backface -------------------------------------------------------------------------------
// Case: a planar quad (12) and the eye (3).

// The answer under the four choices of the plane's vertex (the case asks for vertex 0:
// eval answers {"side": facings[0]}).
using Facings = std::array<Facing, 4>;

Facing parse_facing(const json& v) {
  for (const Facing f : {Facing::front, Facing::back, Facing::contour})
    if (v.is_string() && v.get<std::string>() == to_string(f)) return f;
  throw Error(ErrorCode::bad_argument, "answer: \"side\" must be front, back or contour");
}

struct BackfaceSpec : ClipSpec {
  using Answer = Facings;
  static constexpr std::size_t case_size = 15;
  static constexpr auto tags =
      spec::tag_table(tags::backface_vertex_dependent, tags::sign_flip, tags::false_zero, tags::false_nonzero, tags::non_finite);
  std::string name() const { return "backface"; }
  // run() and eval compile under the implicit kernel: every decision is orient3d on input
  // points (filtered) or, for a mixed fan, the sign of the Newell sum in rationals
  // (DecisionOf), so it answers what exact answers (invariant_violation).
  static constexpr bool implicit_points = true;
  bool supports_kernel(const KernelSpec&) const { return true; }
  std::optional<std::string> invariant_violation(const double* c) const { return implicit_differs(*this, c); }
  // One answer (for one vertex) cannot show vertex dependence.
  spec::Metadata metadata() const {
    spec::Metadata m = ClipSpec::metadata();
    m.unseen_in_one_answer = tags.bit(tags::backface_vertex_dependent);
    return m;
  }
  std::string summary() const {
    return "front, back or contour of a planar polygon seen from an eye, tested against the plane through a chosen vertex";
  }
  json example() const { return {{"polygon", {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}}, {"eye", {0, 0, 5}}, {"vertex", 2}}; }
  json eval(io::Args& req, const KernelSpec& kernel) const {
    const auto poly = parse_polygon(req.input("polygon"), 3, "polygon", 3);
    const auto eye = io::parse_coordinates(req.input("eye"), 3, "eye");
    const auto vertex = static_cast<std::size_t>(req.integer("vertex", 0, 0, static_cast<long long>(poly.size()) - 1));
    // The input is validated exactly (planarity), whatever kernel answers.
    {
      io::Converter<ExactKernel> conv{ExactKernel{}};
      std::vector<Point3<Rat>> pts;
      for (const auto& p : poly) pts.push_back(conv.point3(p));
      check_planar_polygon(ExactKernel{}, pts);
    }
    return spec::evaluate_or_implicit(kernel, [&](const auto& k, auto& conv) {
      using K = std::decay_t<decltype(k)>;
      std::vector<Point3<typename K::FT>> pts;
      for (const auto& p : poly) pts.push_back(conv.point3(p));
      return json{{"side", to_string(backface(k, pts, conv.point3(eye), vertex))}};
    });
  }
  std::vector<std::string> families() const { return {"random", "contour", "near-contour"}; }
  void generate(std::size_t family, Rng& rng, double* c) const {
    // Five coplanar points (float grid or multi-scale, gen::coplanar_triangles); four make a
    // quad ordered by angle in the xy projection (the plane is z = ax + by + c, so the
    // projection is one to one and the quad is simple), the fifth is the eye for contour.
    const auto t = gen::coplanar_triangles(rng, gen::Family::degenerate);
    std::array<Point3<double>, 4> q{t.a[0], t.a[1], t.a[2], t.b[0]};
    double cx = 0, cy = 0;
    for (const auto& p : q) cx += p.x / 4, cy += p.y / 4;
    std::sort(q.begin(), q.end(), [&](const auto& a, const auto& b) { return std::atan2(a.y - cy, a.x - cx) < std::atan2(b.y - cy, b.x - cx); });
    for (int i = 0; i < 4; ++i) c[3 * i] = q[i].x, c[3 * i + 1] = q[i].y, c[3 * i + 2] = q[i].z;
    if (family == 0) {
      double m = 0;
      for (int i = 0; i < 12; ++i) m = std::max(m, std::fabs(c[i]));
      for (int i = 0; i < 3; ++i) c[12 + i] = to_float_grid(m * 2 * gen::uniform_coordinate(rng));
    } else {
      c[12] = t.b[1].x, c[13] = t.b[1].y, c[14] = t.b[1].z;
      if (family == 2) gen::nudge(rng, c + 12, 3);
    }
  }
  json request(const double* c) const { return {{"polygon", hex_points(c, 4, 3)}, {"eye", hex_point(c + 12, 3)}, {"vertex", 0}}; }
  // Under the exact kernel (the reference) an input that is not planar is rejected, as
  // eval rejects it whatever kernel answers: no kernel is blamed for it. The implicit
  // kernel, which answers as exact does, rejects it too.
  template <class K>
  Facings run(const K& k, const double* c) const {
    if constexpr (std::is_same_v<K, ExactKernel> || std::is_same_v<K, ImplicitKernel>)
      if (!valid(c)) throw Error(ErrorCode::degenerate, "backface: the polygon is not planar");
    using P = Point3<typename K::FT>;
    std::vector<P> pts;
    for (int i = 0; i < 4; ++i) pts.push_back({k.number(c[3 * i]), k.number(c[3 * i + 1]), k.number(c[3 * i + 2])});
    const P eye{k.number(c[12]), k.number(c[13]), k.number(c[14])};
    return {backface(k, pts, eye, 0), backface(k, pts, eye, 1), backface(k, pts, eye, 2), backface(k, pts, eye, 3)};
  }
  static bool valid(const double* c) {
    std::vector<Point3<Rat>> pts;
    for (int i = 0; i < 4; ++i) pts.push_back({Rat(c[3 * i]), Rat(c[3 * i + 1]), Rat(c[3 * i + 2])});
    return attempt([&] {
             check_planar_polygon(ExactKernel{}, pts);
             return true;
           })
        .has_value();
  }
  json answer_json(const Facings& f) const { return {{"side", to_string(f[0])}}; }
  // One answer names one vertex's side: as if every vertex gave it (vertex dependence
  // shows only in the campaign's own kernels, which answer for all four).
  Facings parse_answer(const json& a) const {
    const Facing f = parse_facing(spec::answer_member(a, "side"));
    return {f, f, f, f};
  }
  std::uint32_t judge(const double*, const Facings& got, const Facings& exact) const {
    std::uint32_t m = 0;
    for (int i = 1; i < 4; ++i)
      if (got[i] != got[0]) m |= tags.bit(tags::backface_vertex_dependent);
    const Facing g = got[0], e = exact[0];
    if (g != e) m |= e == Facing::contour ? tags.bit(tags::false_nonzero) : (g == Facing::contour ? tags.bit(tags::false_zero) : tags.bit(tags::sign_flip));
    return m;
  }
  std::string picture(const double* c, const std::optional<Facings>& got, const std::optional<Facings>& exact, const std::string& kernel, int w,
                      int h) const {
    ClipPicture p;
    // Projection along z (the quad's plane is z = ax + by + c), the eye marked.
    p.subject = project(c, 4, 3, 0, 1);
    p.mark = Pt{c[12], c[13]};
    auto words = [](const std::optional<Facings>& f) {
      if (!f) return std::string("no answer");
      std::string s;
      for (int i = 0; i < 4; ++i) s += (i ? ", " : "") + std::string("v") + std::to_string(i) + ": " + to_string((*f)[i]);
      return s;
    };
    p.exact_caption = "exact: " + words(exact);
    p.kernel_caption = kernel + ": " + words(got);
    p.note = "projection along z; blue: the polygon, ring: the eye";
    return p.svg(w, h);
  }
};

// The sign of a + r sqrt(q) for rationals a, r >= 0, q >= 0: exact when q is a square,
// otherwise sqrt(q) is irrational and bracketed by rationals lo < sqrt(q) < hi, refined
// until a + r lo and a + r hi have one sign (they must: a + r sqrt(q) is not zero).
int sign_plus_root(const mpq_class& a, const mpq_class& r, const mpq_class& q) {
  if (sgn(r) == 0 || sgn(q) == 0) return sgn(a);
  const mpz_class& num = q.get_num();
  const mpz_class& den = q.get_den();
  auto ratio = [](const mpz_class& n, const mpz_class& d) {
    mpq_class x(n, d);
    x.canonicalize();
    return x;
  };
  if (mpz_perfect_square_p(num.get_mpz_t()) && mpz_perfect_square_p(den.get_mpz_t()))
    return sgn(mpq_class(a + r * ratio(mpz_class(sqrt(num)), mpz_class(sqrt(den)))));
  const mpz_class nd = num * den;  // sqrt(q) = sqrt(num den) / den
  for (unsigned bits = 32;; bits += 32) {
    const mpz_class scale = mpz_class(1) << bits;
    const mpz_class s = sqrt(nd * scale * scale);  // floor
    const mpq_class lo = ratio(s, den * scale), hi = ratio(mpz_class(s + 1), mpz_class(den * scale));
    if (sgn(mpq_class(a + r * lo)) >= 0) return 1;
    if (sgn(mpq_class(a + r * hi)) <= 0) return -1;
  }
}

}  // namespace

std::optional<bool> cull_frustum_reference(const double* c) {
  auto q = [](double x) { return mpq_class(x); };
  const double* ob = c + 25;
  const int kind = CullFrustumSpec::kind_of(c);
  if (kind == 1)
    for (int a = 0; a < 3; ++a)
      if (ob[a] > ob[3 + a]) return std::nullopt;  // min > max
  if (kind == 2 && ob[3] < 0) return std::nullopt;  // negative radius
  bool culled = false;
  for (int i = 0; i < 6; ++i) {
    const double* p = c + 1 + 4 * i;
    if (p[0] == 0 && p[1] == 0 && p[2] == 0) return std::nullopt;  // zero normal
    auto value = [&](double x, double y, double z) { return mpq_class(q(p[0]) * q(x) + q(p[1]) * q(y) + q(p[2]) * q(z) + q(p[3])); };
    bool outside = true;
    if (kind == 0) {
      for (int v = 0; v < 3 && outside; ++v) outside = sgn(value(ob[3 * v], ob[3 * v + 1], ob[3 * v + 2])) < 0;
    } else if (kind == 1) {
      for (int corner = 0; corner < 8 && outside; ++corner)
        outside = sgn(value(ob[(corner & 1) ? 3 : 0], ob[(corner & 2) ? 4 : 1], ob[(corner & 4) ? 5 : 2])) < 0;
    } else {
      const mpq_class n2 = q(p[0]) * q(p[0]) + q(p[1]) * q(p[1]) + q(p[2]) * q(p[2]);
      outside = sign_plus_root(value(ob[0], ob[1], ob[2]), q(ob[3]), n2) < 0;  // n.c + d + r |n| < 0
    }
    culled = culled || outside;  // every plane is still checked for a zero normal
  }
  return culled;
}

std::optional<std::string> cull_frustum_reference_violation(const double* c) {
  const auto want = cull_frustum_reference(c);
  std::optional<bool> got;
  std::string error;
  try {
    got = CullFrustumSpec{}.run(ExactKernel{}, c);
  } catch (const Error& e) {
    error = e.what();
  }
  if (!want) return got ? std::optional<std::string>("the exact kernel answered an invalid case (zero normal, min > max or negative radius)")
                        : std::nullopt;
  if (!got) return "the exact kernel rejected a valid case: " + error;
  if (*got != *want) return std::string("the exact kernel ") + (*got ? "culls" : "keeps") + " an object the reference " + (*want ? "culls" : "keeps");
  return std::nullopt;
}

void add_clip_ops(std::vector<OpPtr>& ops) {
  ops.push_back(make_spec_op<Clip2dSpec>());
  ops.push_back(make_spec_op<ClipCrackSpec>());
  ops.push_back(make_spec_op<ClipNearSpec>());
  ops.push_back(make_spec_op<ClipFrustumSpec>());
  ops.push_back(make_spec_op<CullFrustumSpec>());
  ops.push_back(make_spec_op<BackfaceSpec>());
}

}  // namespace sightline
