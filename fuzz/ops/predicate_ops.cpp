// The foundation's predicates as differential-oracle ops. Each predicate is described by a
// small spec (layout, generators, eval arguments, picture); SignOp turns a spec into an Op.
#include <sightline/fuzz/ops/predicate_ops.hpp>

#include <array>
#include <optional>
#include <cmath>
#include <string>

#include <sightline/fuzz/engine/json_io.hpp>
#include <sightline/fuzz/engine/svg.hpp>
#include <sightline/fuzz/engine/with_kernel.hpp>
#include <sightline/fuzz/generators.hpp>
#include <sightline/fuzz/hexfloat.hpp>
#include <sightline/fuzz/tags.hpp>

using nlohmann::json;

namespace sightline {
namespace {

using gen::Family;

const std::vector<std::string> kFamilies = {"random", "degenerate", "near-degenerate"};
Family family_of(std::size_t i) { return static_cast<Family>(i); }

// Bits of the sign tags, in the order of SignOp::tags().
enum : std::uint32_t { kSignFlip = 1u, kFalseZero = 2u, kFalseNonzero = 4u, kNonFinite = 8u };

std::uint32_t compare_signs(Sign kernel, Sign exact) {
  if (kernel == exact) return 0;
  if (exact == Sign::zero) return kFalseNonzero;
  if (kernel == Sign::zero) return kFalseZero;
  return kSignFlip;
}

json hex_point(const double* c, std::size_t dim) {
  json p = json::array();
  for (std::size_t i = 0; i < dim; ++i) p.push_back(hexfloat(c[i]));
  return p;
}

bool exactly_float(const mpq_class& q) {
  bool inexact = true;
  try {
    round_to_float(q, &inexact);
  } catch (const Error&) {
    return false;
  }
  return !inexact;
}

// --- Pictures ------------------------------------------------------------------------------

// Maps model coordinates into a w x h box with a margin, keeping the aspect ratio.
struct Frame {
  double minx, miny, scale, w, h, margin = 24;
  Frame(const std::vector<std::array<double, 2>>& pts, double w_, double h_) : w(w_), h(h_) {
    double maxx = -INFINITY, maxy = -INFINITY;
    minx = miny = INFINITY;
    for (auto& p : pts) {
      minx = std::min(minx, p[0]), maxx = std::max(maxx, p[0]);
      miny = std::min(miny, p[1]), maxy = std::max(maxy, p[1]);
    }
    const double sx = maxx > minx ? (w - 2 * margin) / (maxx - minx) : 1, sy = maxy > miny ? (h - 2 * margin) / (maxy - miny) : 1;
    scale = std::min(sx, sy);
    if (!std::isfinite(scale) || scale <= 0) scale = 1;
  }
  double x(double v) const { return margin + (v - minx) * scale; }
  double y(double v) const { return h - margin - (v - miny) * scale; }
};

std::string sign_word(Sign s, const char* neg, const char* zero, const char* pos) {
  return s == Sign::positive ? pos : (s == Sign::negative ? neg : zero);
}

// What the picture of a case must say: the exact sign, and what the kernel answered (no
// answer when it overflowed).
struct Verdict {
  Sign exact;
  std::optional<Sign> answer;
  std::string kernel;
};

// The frame, the two caption lines and the footnote every picture shares.
std::string picture_frame(int w, int h, const Verdict& v, const std::string& subject, const char* neg, const char* zero,
                          const char* pos, const std::string& body, const std::string& note) {
  std::string s = svg::open(w, h) + svg::rect(0, 0, w, h, "#fbfbf8", "#ddd") + body;
  s += svg::text(6, 14, "exact: " + subject + " " + sign_word(v.exact, neg, zero, pos), 11);
  s += svg::text(6, 28, v.kernel + ": " + (v.answer ? subject + " " + sign_word(*v.answer, neg, zero, pos) : std::string("no answer")), 11,
                 "#d1242f");
  s += svg::text(6, h - 6, note, 9, "#777");
  return s + svg::close();
}

double side_offset(Sign s, double amount) { return s == Sign::positive ? amount : (s == Sign::negative ? -amount : 0.0); }

// Three points with the line through the first two; r is drawn on its exact side, at a
// visible distance, since the true distance is usually far below a pixel.
std::string orient2d_picture(const double* c, const Verdict& v, int w, int h) {
  // Normalised frame: p at the left, q at the right, r at its projection on pq.
  const double dx = c[2] - c[0], dy = c[3] - c[1];
  const double len2 = dx * dx + dy * dy;
  const double t = len2 > 0 ? ((c[4] - c[0]) * dx + (c[5] - c[1]) * dy) / len2 : 0.5;
  const double rt = std::isfinite(t) ? std::clamp(t, -2.0, 3.0) : 0.5;
  Frame f({{std::min(0.0, rt) - 0.1, -0.3}, {std::max(1.0, rt) + 0.1, 0.3}}, w, h);
  const double off = side_offset(v.exact, 0.2);
  std::string b = svg::line(f.x(std::min(0.0, rt) - 0.1), f.y(0), f.x(std::max(1.0, rt) + 0.1), f.y(0), "#888", 1,
                            "stroke-dasharray=\"4 3\"");
  b += svg::circle(f.x(0), f.y(0), 4, "#1f6feb") + svg::text(f.x(0), f.y(0) + 18, "p", 12, "#1f6feb", "middle");
  b += svg::circle(f.x(1), f.y(0), 4, "#1f6feb") + svg::text(f.x(1), f.y(0) + 18, "q", 12, "#1f6feb", "middle");
  b += svg::circle(f.x(rt), f.y(off), 5, "#d1242f") + svg::text(f.x(rt), f.y(off) - 9, "r", 12, "#d1242f", "middle");
  return picture_frame(w, h, v, "r", "right of pq", "on pq", "left of pq", b, "schematic: distance to pq exaggerated");
}

// The triangle pqr projected along its dominant normal axis, and s.
std::string orient3d_picture(const double* c, const Verdict& v, int w, int h) {
  const Point3<double> p{c[0], c[1], c[2]}, q{c[3], c[4], c[5]}, r{c[6], c[7], c[8]}, s3{c[9], c[10], c[11]};
  const double nx = std::fabs((q.y - p.y) * (r.z - p.z) - (q.z - p.z) * (r.y - p.y));
  const double ny = std::fabs((q.z - p.z) * (r.x - p.x) - (q.x - p.x) * (r.z - p.z));
  const double nz = std::fabs((q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x));
  const int drop = (nx >= ny && nx >= nz) ? 0 : (ny >= nz ? 1 : 2);
  auto proj = [&](const Point3<double>& a) -> std::array<double, 2> {
    if (drop == 0) return {a.y, a.z};
    if (drop == 1) return {a.x, a.z};
    return {a.x, a.y};
  };
  const std::vector<std::array<double, 2>> pts{proj(p), proj(q), proj(r), proj(s3)};
  Frame f(pts, w, h);
  std::string poly;
  for (int i = 0; i < 3; ++i) poly += svg::num(f.x(pts[i][0])) + "," + svg::num(f.y(pts[i][1])) + " ";
  std::string b = svg::polygon(poly, "#dbe9ff", "#1f6feb");
  const char* names[] = {"p", "q", "r"};
  for (int i = 0; i < 3; ++i) b += svg::text(f.x(pts[i][0]), f.y(pts[i][1]) - 6, names[i], 12, "#1f6feb", "middle");
  b += svg::circle(f.x(pts[3][0]), f.y(pts[3][1]), 5, "#d1242f") + svg::text(f.x(pts[3][0]) + 8, f.y(pts[3][1]), "s", 12, "#d1242f");
  return picture_frame(w, h, v, "s", "below plane pqr", "on plane pqr", "above plane pqr", b,
                       std::string("projection along ") + "xyz"[drop]);
}

// Side view of the plane n . x + d = 0 with its normal, and s on its exact side.
std::string plane_picture(const double*, const Verdict& v, int w, int h) {
  const double y0 = h / 2.0 + 10, off = side_offset(v.exact, 30);
  std::string b = svg::line(20, y0, w - 20, y0, "#1f6feb", 2);
  b += svg::line(w / 2.0, y0, w / 2.0, y0 - 36, "#1f6feb", 1.5) + svg::text(w / 2.0 + 5, y0 - 30, "n", 12, "#1f6feb");
  b += svg::circle(w * 0.72, y0 - off, 5, "#d1242f") + svg::text(w * 0.72 + 8, y0 - off - 4, "s", 12, "#d1242f");
  return picture_frame(w, h, v, "s", "behind the plane", "on the plane", "in front of the plane (where n points)", b,
                       "schematic side view");
}

// a along the horizontal, b at an acute, right or obtuse angle as the exact sign says.
std::string dot_picture(const double*, const Verdict& v, int w, int h) {
  const double ox = w / 2.0 - 20, oy = h - 34, len = 70;
  const double angle = v.exact == Sign::positive ? 0.9 : (v.exact == Sign::negative ? 2.2 : 1.5707963267948966);
  std::string b = svg::line(ox, oy, ox + len * 1.4, oy, "#1f6feb", 2) + svg::text(ox + len * 1.4 + 4, oy + 4, "a", 12, "#1f6feb");
  b += svg::line(ox, oy, ox + len * std::cos(angle), oy - len * std::sin(angle), "#d1242f", 2);
  b += svg::text(ox + len * std::cos(angle) - 4, oy - len * std::sin(angle) - 6, "b", 12, "#d1242f");
  return picture_frame(w, h, v, "the angle between a and b is", "obtuse", "right", "acute", b, "schematic, in the plane of a and b");
}

// p at the centre, q on the circle of radius |p - q|, r inside, on or outside it.
std::string sqdist_picture(const double*, const Verdict& v, int w, int h) {
  const double cx = w / 2.0, cy = h / 2.0 + 12, rad = 46;
  const double rr = v.exact == Sign::positive ? rad * 0.6 : (v.exact == Sign::negative ? rad * 1.4 : rad);
  std::string b = "<circle cx=\"" + svg::num(cx) + "\" cy=\"" + svg::num(cy) + "\" r=\"" + svg::num(rad) +
                  "\" fill=\"none\" stroke=\"#888\" stroke-dasharray=\"4 3\"/>";
  b += svg::circle(cx, cy, 4, "#1f6feb") + svg::text(cx + 6, cy + 4, "p", 12, "#1f6feb");
  b += svg::circle(cx + rad, cy, 4, "#1f6feb") + svg::text(cx + rad + 6, cy + 4, "q", 12, "#1f6feb");
  b += svg::circle(cx - rr * 0.6, cy - rr * 0.8, 5, "#d1242f") + svg::text(cx - rr * 0.6 - 14, cy - rr * 0.8, "r", 12, "#d1242f");
  return picture_frame(w, h, v, "q is", "closer to p than r", "as far from p as r", "farther from p than r", b,
                       "schematic: the circle through q around p");
}

// --- Specs ---------------------------------------------------------------------------------

struct Orient2dSpec {
  static constexpr const char* name = "orient2d";
  static constexpr const char* summary = "sign of det[q - p, r - p]: 1 when p, q, r turn counter-clockwise";
  static constexpr const char* key = "sign";
  static constexpr std::size_t size = 6;
  static void generate(Family f, Rng& rng, double* c) {
    const auto pts = gen::points2(rng, f);
    for (int i = 0; i < 3; ++i) c[2 * i] = pts[i].x, c[2 * i + 1] = pts[i].y;
  }
  template <class K>
  static Sign run(const K& k, const double* c) {
    using P = Point2<typename K::FT>;
    return k.orient2d(P{k.number(c[0]), k.number(c[1])}, P{k.number(c[2]), k.number(c[3])}, P{k.number(c[4]), k.number(c[5])});
  }
  template <class K>
  static Sign eval(io::Args& req, io::Converter<K>& conv) {
    const auto pts = io::parse_points(req.input("points"), 3, 2, "points");
    return conv.k.orient2d(conv.point2(pts[0]), conv.point2(pts[1]), conv.point2(pts[2]));
  }
  static json request(const double* c) { return {{"points", json::array({hex_point(c, 2), hex_point(c + 2, 2), hex_point(c + 4, 2)})}}; }
  static json example() { return {{"points", json::array({{0, 0}, {1, 0}, {0, 1}})}}; }
  static std::string picture(const double* c, const Verdict& v, int w, int h) { return orient2d_picture(c, v, w, h); }
};

struct Orient3dSpec {
  static constexpr const char* name = "orient3d";
  static constexpr const char* summary =
      "sign of det[q - p, r - p, s - p]: 1 when s is on the side of plane pqr from which p, q, r appear counter-clockwise";
  static constexpr const char* key = "sign";
  static constexpr std::size_t size = 12;
  static void generate(Family f, Rng& rng, double* c) {
    const auto pts = gen::points3(rng, f);
    for (int i = 0; i < 4; ++i) c[3 * i] = pts[i].x, c[3 * i + 1] = pts[i].y, c[3 * i + 2] = pts[i].z;
  }
  template <class K>
  static Sign run(const K& k, const double* c) {
    using P = Point3<typename K::FT>;
    auto pt = [&](int i) { return P{k.number(c[3 * i]), k.number(c[3 * i + 1]), k.number(c[3 * i + 2])}; };
    return k.orient3d(pt(0), pt(1), pt(2), pt(3));
  }
  template <class K>
  static Sign eval(io::Args& req, io::Converter<K>& conv) {
    const auto pts = io::parse_points(req.input("points"), 4, 3, "points");
    return conv.k.orient3d(conv.point3(pts[0]), conv.point3(pts[1]), conv.point3(pts[2]), conv.point3(pts[3]));
  }
  static json request(const double* c) {
    return {{"points", json::array({hex_point(c, 3), hex_point(c + 3, 3), hex_point(c + 6, 3), hex_point(c + 9, 3)})}};
  }
  static json example() { return {{"points", json::array({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}})}}; }
  static std::string picture(const double* c, const Verdict& v, int w, int h) { return orient3d_picture(c, v, w, h); }
};

// side_of_plane with the plane as normal and offset: the case is (nx, ny, nz, d, sx, sy, sz).
// Eval also takes the plane through three points (then it is orient3d).
struct SideOfPlaneSpec {
  static constexpr const char* name = "side_of_plane";
  static constexpr const char* summary = "sign of n . s + d: 1 on the side the normal points to (or the plane through three points)";
  static constexpr const char* key = "side";
  static constexpr std::size_t size = 7;
  static void generate(Family f, Rng& rng, double* c) {
    if (f == Family::random) return gen::uniform_coordinates(rng, c, size);
    for (;;) {  // s on a multi-scale or grid configuration, n small integers, d = -(n . s) when that is a float
      const auto s = gen::points3(rng, Family::degenerate, false)[0];
      const double n[3] = {double(rng.uniform_int(-31, 31)), double(rng.uniform_int(-31, 31)), double(rng.uniform_int(-31, 31))};
      if (n[0] == 0 && n[1] == 0 && n[2] == 0) continue;
      const mpq_class d = -(mpq_class(n[0]) * s.x + mpq_class(n[1]) * s.y + mpq_class(n[2]) * s.z);
      if (!exactly_float(d)) continue;
      const double scale = gen::random_scale(rng);
      c[0] = n[0], c[1] = n[1], c[2] = n[2], c[3] = d.get_d() * scale;
      c[4] = s.x * scale, c[5] = s.y * scale, c[6] = s.z * scale;
      if (f == Family::near_degenerate) gen::nudge(rng, c + 3, 4);
      return;
    }
  }
  template <class K>
  static Sign run(const K& k, const double* c) {
    const Plane3<typename K::FT> plane{{k.number(c[0]), k.number(c[1]), k.number(c[2])}, k.number(c[3])};
    return k.side_of_plane(plane, Point3<typename K::FT>{k.number(c[4]), k.number(c[5]), k.number(c[6])});
  }
  template <class K>
  static Sign eval(io::Args& req, io::Converter<K>& conv) {
    if (!req.input("plane").is_object())
      throw Error(ErrorCode::bad_argument, "plane: expected {\"points\": [p, q, r]} or {\"normal\": [a, b, c], \"offset\": d}");
    io::Args& plane = req.object("plane");
    const auto s = conv.point3(io::parse_coordinates(req.input("point"), 3, "point"));
    if (plane.has("points")) {
      const auto pts = io::parse_points(plane.input("points"), 3, 3, "plane.points");
      return conv.k.side_of_plane(PlaneThroughPoints<typename K::FT>{conv.point3(pts[0]), conv.point3(pts[1]), conv.point3(pts[2])}, s);
    }
    const auto n = conv.vector3(io::parse_coordinates(plane.input("normal"), 3, "plane.normal"));
    const auto d = conv(io::parse_number(plane.input("offset"), "plane.offset"));
    return conv.k.side_of_plane(Plane3<typename K::FT>{n, d}, s);
  }
  static json request(const double* c) {
    return {{"plane", {{"normal", hex_point(c, 3)}, {"offset", hexfloat(c[3])}}}, {"point", hex_point(c + 4, 3)}};
  }
  static json example() { return {{"plane", {{"normal", {0, 0, 1}}, {"offset", -1}}}, {"point", {0, 0, 2}}}; }
  static std::string picture(const double* c, const Verdict& v, int w, int h) { return plane_picture(c, v, w, h); }
};

// dot_sign in 3D: the case is (ax, ay, az, bx, by, bz).
struct DotSignSpec {
  static constexpr const char* name = "dot_sign";
  static constexpr const char* summary = "sign of a . b: 1 when the angle between a and b is acute, 0 when they are orthogonal";
  static constexpr const char* key = "sign";
  static constexpr std::size_t size = 6;
  static void generate(Family f, Rng& rng, double* c) {
    if (f == Family::random) return gen::uniform_coordinates(rng, c, size);
    for (;;) {
      const auto a = gen::points3(rng, Family::degenerate, false)[0];
      const double sa = gen::random_scale(rng), sb = gen::random_scale(rng);
      c[0] = a.x * sa, c[1] = a.y * sa, c[2] = a.z * sa;
      if (rng.coin()) {  // b = a x e, e a random small integer vector: orthogonal, few bits when a is on a grid
        const double e[3] = {double(rng.uniform_int(-15, 15)), double(rng.uniform_int(-15, 15)), double(rng.uniform_int(-15, 15))};
        const mpq_class bx = mpq_class(a.y) * e[2] - mpq_class(a.z) * e[1], by = mpq_class(a.z) * e[0] - mpq_class(a.x) * e[2],
                        bz = mpq_class(a.x) * e[1] - mpq_class(a.y) * e[0];
        if (!exactly_float(bx) || !exactly_float(by) || !exactly_float(bz)) continue;
        c[3] = bx.get_d() * sb, c[4] = by.get_d() * sb, c[5] = bz.get_d() * sb;
      } else {  // b a rotated copy of a within a coordinate plane
        const int plane = static_cast<int>(rng.uniform_int(0, 2));
        const double b[3][3] = {{-a.y, a.x, 0}, {a.z, 0, -a.x}, {0, -a.z, a.y}};
        c[3] = b[plane][0] * sb, c[4] = b[plane][1] * sb, c[5] = b[plane][2] * sb;
      }
      if (f == Family::near_degenerate) gen::nudge(rng, c, 6);
      return;
    }
  }
  template <class K>
  static Sign run(const K& k, const double* c) {
    using V = Vector3<typename K::FT>;
    return k.dot_sign(V{k.number(c[0]), k.number(c[1]), k.number(c[2])}, V{k.number(c[3]), k.number(c[4]), k.number(c[5])});
  }
  template <class K>
  static Sign eval(io::Args& req, io::Converter<K>& conv) {
    const json& a = req.input("a");
    const std::size_t dim = a.is_array() && a.size() == 2 ? 2 : 3;
    const auto av = io::parse_coordinates(a, dim, "a");
    const auto bv = io::parse_coordinates(req.input("b"), dim, "b");
    if (dim == 2) return conv.k.dot_sign(conv.vector2(av), conv.vector2(bv));
    return conv.k.dot_sign(conv.vector3(av), conv.vector3(bv));
  }
  static json request(const double* c) { return {{"a", hex_point(c, 3)}, {"b", hex_point(c + 3, 3)}}; }
  static json example() { return {{"a", {1, 2, 0}}, {"b", {-2, 1, 5}}}; }
  static std::string picture(const double* c, const Verdict& v, int w, int h) { return dot_picture(c, v, w, h); }
};

// compare_squared_distance in 3D: the case is (p, q, r).
struct CompareSquaredDistanceSpec {
  static constexpr const char* name = "compare_squared_distance";
  static constexpr const char* summary = "sign of |p - q|^2 - |p - r|^2: -1 when q is closer to p than r is";
  static constexpr const char* key = "sign";
  static constexpr std::size_t size = 9;
  static void generate(Family f, Rng& rng, double* c) {
    if (f == Family::random) return gen::uniform_coordinates(rng, c, size);
    for (;;) {  // r = p + sigma(q - p), sigma a signed permutation of the axes: equidistant exactly
      const auto pts = gen::points3(rng, Family::degenerate, false);
      const auto& p = pts[0];
      const auto& q = pts[1];
      const mpq_class d[3] = {mpq_class(q.x) - p.x, mpq_class(q.y) - p.y, mpq_class(q.z) - p.z};
      int perm[3] = {0, 1, 2};
      for (int i = 2; i > 0; --i) std::swap(perm[i], perm[rng.uniform_int(0, i)]);
      const double base[3] = {p.x, p.y, p.z};
      double r[3];
      bool ok = true;
      for (int i = 0; i < 3 && ok; ++i) {
        const mpq_class v = base[i] + (rng.coin() ? d[perm[i]] : mpq_class(-d[perm[i]]));
        ok = exactly_float(v);
        r[i] = v.get_d();
      }
      if (!ok) continue;
      const double s = gen::random_scale(rng);
      c[0] = p.x * s, c[1] = p.y * s, c[2] = p.z * s, c[3] = q.x * s, c[4] = q.y * s, c[5] = q.z * s;
      c[6] = r[0] * s, c[7] = r[1] * s, c[8] = r[2] * s;
      if (f == Family::near_degenerate) gen::nudge(rng, c + 6, 3);
      return;
    }
  }
  template <class K>
  static Sign run(const K& k, const double* c) {
    using P = Point3<typename K::FT>;
    auto pt = [&](int i) { return P{k.number(c[3 * i]), k.number(c[3 * i + 1]), k.number(c[3 * i + 2])}; };
    return k.compare_squared_distance(pt(0), pt(1), pt(2));
  }
  template <class K>
  static Sign eval(io::Args& req, io::Converter<K>& conv) {
    const json& p = req.input("p");
    const std::size_t dim = p.is_array() && p.size() == 2 ? 2 : 3;
    const auto pv = io::parse_coordinates(p, dim, "p");
    const auto qv = io::parse_coordinates(req.input("q"), dim, "q");
    const auto rv = io::parse_coordinates(req.input("r"), dim, "r");
    if (dim == 2) return conv.k.compare_squared_distance(conv.point2(pv), conv.point2(qv), conv.point2(rv));
    return conv.k.compare_squared_distance(conv.point3(pv), conv.point3(qv), conv.point3(rv));
  }
  static json request(const double* c) { return {{"p", hex_point(c, 3)}, {"q", hex_point(c + 3, 3)}, {"r", hex_point(c + 6, 3)}}; }
  static json example() { return {{"p", {0, 0, 0}}, {"q", {1, 0, 0}}, {"r", {0, 2, 0}}}; }
  static std::string picture(const double* c, const Verdict& v, int w, int h) { return sqdist_picture(c, v, w, h); }
};

// --- The op ----------------------------------------------------------------------------------

template <class Spec>
class SignOp final : public Op {
 public:
  std::string name() const override { return Spec::name; }
  std::string summary() const override { return Spec::summary; }
  std::string section() const override { return "Predicates"; }
  Cost case_cost() const override { return Cost::predicate; }
  bool answers_are_predicates() const override { return true; }
  KernelSpec reference(const KernelSpec& kernel) const override { return kernel.reference(); }

  json eval(io::Args& request, const KernelSpec& kernel) const override {
    return with_kernel(kernel, [&](const auto& k) {
      io::Converter<std::decay_t<decltype(k)>> conv{k};
      const Sign s = Spec::eval(request, conv);
      json answer = {{Spec::key, to_int(s)}};
      if (conv.inexact) answer["inexact_input"] = true;
      return answer;
    });
  }
  json example_request() const override { return Spec::example(); }

  std::size_t case_size() const override { return Spec::size; }
  std::vector<std::string> families() const override { return kFamilies; }
  std::vector<std::string> tags() const override {
    return {std::string(tags::sign_flip.id), std::string(tags::false_zero.id), std::string(tags::false_nonzero.id),
            std::string(tags::non_finite.id)};
  }
  void generate(std::size_t family, Rng& rng, double* out) const override { Spec::generate(family_of(family), rng, out); }

  void differential(const KernelSpec& kernel, const double* cases, std::size_t n, std::uint32_t* masks) const override {
    const bool against_exact = kernel.reference().family == KernelFamily::exact;
    with_kernel(kernel, [&](const auto& k) {
      if (against_exact) compare(k, ExactKernel{}, cases, n, masks);
      else compare(k, FilteredKernel{}, cases, n, masks);
    });
  }
  json case_request(const double* c) const override {
    json r = Spec::request(c);
    r["op"] = Spec::name;
    return r;
  }
  std::string picture(const double* c, const KernelSpec& kernel, int w, int h) const override {
    Verdict v{Spec::run(FilteredKernel{}, c), std::nullopt, kernel.name()};
    try {
      v.answer = with_kernel(kernel, [&](const auto& k) { return Spec::run(k, c); });
    } catch (const Error&) {
    }
    return Spec::picture(c, v, w, h);
  }

  std::uint32_t judge_answer(const double*, const json& answer, const json& exact) const override {
    auto sign_of = [](const json& a) {
      if (!a.is_object() || !a.contains("sign") || !a["sign"].is_number_integer()) throw Error(ErrorCode::bad_argument, "answer: missing \"sign\"");
      const int s = a["sign"].get<int>();
      if (s < -1 || s > 1) throw Error(ErrorCode::bad_argument, "answer: \"sign\" must be -1, 0 or 1");
      return static_cast<Sign>(s);
    };
    if (answer.contains("error")) return kNonFinite;
    return compare_signs(sign_of(answer), sign_of(exact));
  }

 private:
  template <class K, class R>
  static void compare(const K& k, const R& reference, const double* cases, std::size_t n, std::uint32_t* masks) {
    for (std::size_t i = 0; i < n; ++i) {
      const double* c = cases + i * Spec::size;
      const Sign exact = Spec::run(reference, c);
      try {
        masks[i] = compare_signs(Spec::run(k, c), exact);
      } catch (const Error&) {
        masks[i] = kNonFinite;  // the kernel had no answer (overflow, or the input does not fit its type)
      }
    }
  }
};

}  // namespace

void add_predicate_ops(std::vector<OpPtr>& ops) {
  ops.push_back(std::make_unique<SignOp<Orient2dSpec>>());
  ops.push_back(std::make_unique<SignOp<Orient3dSpec>>());
  ops.push_back(std::make_unique<SignOp<SideOfPlaneSpec>>());
  ops.push_back(std::make_unique<SignOp<DotSignSpec>>());
  ops.push_back(std::make_unique<SignOp<CompareSquaredDistanceSpec>>());
}

}  // namespace sightline
