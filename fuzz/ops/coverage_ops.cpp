// Partial coverage as ops of the differential oracle (issue 18), each a spec
// (fuzz/engine/spec_op.hpp). pixel_coverage answers
// the area of a simple polygon inside the pixel [x, x + 1] × [y, y + 1]; its differential
// compares a kernel's coverage with the exact one (docs/coverage.md).
#include <sightline/fuzz/ops/coverage_ops.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <optional>
#include <string>
#include <utility>

#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/mpq_class.h>

#include <sightline/fuzz/engine/json_io.hpp>
#include <sightline/fuzz/engine/limits.hpp>
#include <sightline/fuzz/engine/spec_op.hpp>
#include <sightline/fuzz/engine/with_kernel.hpp>
#include <sightline/fuzz/tags.hpp>
#include <sightline/fuzz/generators.hpp>
#include <sightline/geom/coverage/abuffer.hpp>
#include <sightline/geom/coverage/composite.hpp>
#include <sightline/geom/coverage/csaa.hpp>
#include <sightline/geom/coverage/pixel_coverage.hpp>
#include <sightline/geom/coverage/sample_coverage.hpp>

using nlohmann::json;

namespace sightline {
namespace {

using Rat = mpq_class;
using RatPoints = std::vector<std::vector<Rat>>;

// The coverage error above which a kernel's answer is tagged coverage-error: 2^-16 of the
// pixel's area, one level of a 16-bit channel (docs/coverage.md, "Tags").
const Rat kCoverageTolerance(1, 65536);

// Exact validation of an input polygon (rationals): all vertices collinear is degenerate
// (it has no area), a polygon that is not simple (two edges cross or overlap, a vertex
// repeats) is bad_argument: its clipped shoelace would be a winding-number integral, not
// the covered area (geom/coverage/pixel_coverage.hpp). CGAL's is_simple_2 sweeps the edges
// with exact rational predicates.
void check_simple(const RatPoints& poly) {
  bool collinear = true;
  for (std::size_t i = 2; i < poly.size() && collinear; ++i)
    collinear = sgn((poly[1][0] - poly[0][0]) * (poly[i][1] - poly[0][1]) - (poly[1][1] - poly[0][1]) * (poly[i][0] - poly[0][0])) == 0;
  if (collinear) throw Error(ErrorCode::degenerate, "polygon: all vertices are collinear (it has no area)");
  using CK = CGAL::Simple_cartesian<Rat>;
  std::vector<CK::Point_2> pts;
  pts.reserve(poly.size());
  for (const auto& p : poly) pts.emplace_back(p[0], p[1]);
  if (!CGAL::is_simple_2(pts.begin(), pts.end(), CK()))
    throw Error(ErrorCode::bad_argument,
                "polygon: not simple (two edges cross or overlap, or a vertex repeats); pixel_coverage needs a simple polygon (docs/eval.md)");
}

RatPoints parse_polygon(const json& v) {
  if (!v.is_array()) throw Error(ErrorCode::bad_argument, "polygon: expected an array of points");
  limits::check(v.size(), limits::polygon_vertices, "polygon", "vertices");
  if (v.size() < 3) throw Error(ErrorCode::wrong_arity, "polygon: expected at least 3 points, got " + std::to_string(v.size()));
  RatPoints r;
  r.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) r.push_back(io::parse_coordinates(v[i], 2, "polygon[" + std::to_string(i) + "]"));
  return r;
}

std::vector<Rat> parse_pixel(const json& v) {
  auto p = io::parse_coordinates(v, 2, "pixel");
  for (const auto& q : p)
    if (q.get_den() != 1) throw Error(ErrorCode::bad_argument, "pixel: coordinates must be integers (pixel [x, y] is the square [x, x + 1] x [y, y + 1])");
  return p;
}

// The kernel's coverage of a polygon (rationals converted by the kernel), as a rational.
template <class K>
Rat coverage_of(const K& k, const RatPoints& poly, const std::vector<Rat>& pixel, bool* inexact = nullptr) {
  io::Converter<K> conv{k};
  std::vector<Point2<typename K::FT>> pts;
  pts.reserve(poly.size());
  for (const auto& p : poly) pts.push_back(conv.point2(p));
  const auto corner = conv.point2(pixel);
  const auto r = pixel_coverage(k, pts, corner, {limits::polygon_vertices});
  if (inexact) *inexact = conv.inexact;
  return k.to_rational(r.coverage);
}

// ---- the differential case ----------------------------------------------------------------
// Case: the pixel's corner (2, integers) and five vertices (10), float-representable.
constexpr std::size_t kVertices = 5;

double to_float(double x) { return static_cast<double>(static_cast<float>(x)); }

// Orders the vertices by angle around (cx, cy): a star-shaped, hence simple, polygon when
// the angles are distinct (checked exactly by the reference; a case that is not simple is
// skipped).
void star_order(double* v, double cx, double cy) {
  std::array<std::pair<double, std::array<double, 2>>, kVertices> a;
  for (std::size_t i = 0; i < kVertices; ++i) a[i] = {std::atan2(v[2 * i + 1] - cy, v[2 * i] - cx), {v[2 * i], v[2 * i + 1]}};
  std::sort(a.begin(), a.end(), [](const auto& p, const auto& q) { return p.first < q.first; });
  for (std::size_t i = 0; i < kVertices; ++i) v[2 * i] = a[i].second[0], v[2 * i + 1] = a[i].second[1];
}

void reverse_vertices(double* v) {
  for (std::size_t i = 0, j = kVertices - 1; i < j; ++i, --j) std::swap(v[2 * i], v[2 * j]), std::swap(v[2 * i + 1], v[2 * j + 1]);
}

// The coverage an answer states ({"coverage": c}), for parse_answer.
Rat answer_coverage(const json& answer, const char* key) { return io::parse_number(spec::answer_member(answer, key), std::string("answer.") + key); }

struct PixelCoverageSpec {
  using Answer = Rat;
  static constexpr std::size_t case_size = 2 + 2 * kVertices;
  static constexpr auto tags = spec::tag_table(tags::coverage_error, tags::non_finite);

  std::string name() const { return "pixel_coverage"; }
  std::string summary() const {
    return "exact analytic coverage: the area of a simple polygon (either orientation, convex or not) inside the pixel [x, x+1] x [y, y+1]";
  }
  spec::Metadata metadata() const {
    spec::Metadata m;
    m.section = "Coverage";
    return m;
  }
  json example() const { return {{"polygon", {{0, 0}, {2, 0}, {0, 2}}}, {"pixel", {0, 0}}}; }
  json eval(io::Args& req, const KernelSpec& kernel) const {
    const auto poly = parse_polygon(req.input("polygon"));
    const auto pixel = parse_pixel(req.input("pixel"));
    check_simple(poly);
    return with_kernel(kernel, [&](const auto& k) {
      bool inexact = false;
      json answer = answer_json(coverage_of(k, poly, pixel, &inexact));
      if (inexact) answer["inexact_input"] = true;
      return answer;
    });
  }
  std::vector<std::string> families() const { return {"random", "corners", "along-edges", "slivers"}; }
  void generate(std::size_t family, Rng& rng, double* c) const {
    // The pixel: an integer corner anywhere from the origin out to 2^20.
    const double reach = std::ldexp(1.0, static_cast<int>(rng.uniform_int(0, 20)));
    c[0] = std::round(rng.uniform(-reach, reach)), c[1] = std::round(rng.uniform(-reach, reach));
    double* v = c + 2;
    const double cx = c[0] + 0.5, cy = c[1] + 0.5;
    switch (family) {
      case 0:  // random vertices around the pixel, within 3 pixels of its centre
        for (std::size_t i = 0; i < 2 * kVertices; ++i) v[i] = to_float((i % 2 ? cy : cx) + rng.uniform(-3, 3));
        star_order(v, cx, cy);
        break;
      case 1:  // integer vertices (pixel corners of this pixel and its neighbours): edges through corners
        for (std::size_t i = 0; i < 2 * kVertices; ++i) v[i] = c[i % 2] + double(rng.uniform_int(-2, 3));
        star_order(v, cx, cy);
        break;
      case 2:  // one coordinate of every vertex on a pixel edge line: edges along pixel edges
        for (std::size_t i = 0; i < kVertices; ++i) {
          const bool on_x = rng.coin();
          const double edge = double(rng.uniform_int(0, 1)), other = rng.uniform(-2, 3);
          v[2 * i] = to_float(c[0] + (on_x ? edge : other));
          v[2 * i + 1] = to_float(c[1] + (on_x ? other : edge));
        }
        star_order(v, cx, cy);
        break;
      default: {  // a sliver: a long thin pentagon through the pixel, its far ends 2^4 to 2^24 away
        const double len = std::ldexp(1.0, static_cast<int>(rng.uniform_int(4, 24)));
        const double a = rng.uniform(0, 6.283185307179586), dx = std::cos(a), dy = std::sin(a);
        const double w = std::ldexp(1.0, -static_cast<int>(rng.uniform_int(1, 12)));
        const double ox = cx + rng.uniform(-0.5, 0.5), oy = cy + rng.uniform(-0.5, 0.5);
        const double pts[kVertices][2] = {{ox - len * dx, oy - len * dy},
                                          {ox + len * dx, oy + len * dy},
                                          {ox + len * dx - w * dy, oy + len * dy + w * dx},
                                          {ox - w * dy / 2, oy + w * dx / 2},
                                          {ox - len * dx - w * dy, oy - len * dy + w * dx}};
        for (std::size_t i = 0; i < kVertices; ++i) v[2 * i] = to_float(pts[i][0]), v[2 * i + 1] = to_float(pts[i][1]);
        break;
      }
    }
    if (rng.coin()) reverse_vertices(v);
  }
  json request(const double* c) const { return {{"polygon", spec::hex_points(c + 2, kVertices, 2)}, {"pixel", spec::hex_point(c, 2)}}; }

  static RatPoints polygon_of(const double* c) {
    RatPoints r;
    for (std::size_t i = 0; i < kVertices; ++i) r.push_back({Rat(c[2 + 2 * i]), Rat(c[3 + 2 * i])});
    return r;
  }
  template <Kernel K>
  Rat run(const K& k, const double* c) const { return coverage_of(k, polygon_of(c), {Rat(c[0]), Rat(c[1])}); }
  // The exact coverage; a case that is not valid input (not simple, no area, a pixel that
  // is not an integer: shrinking can make any of these) is not judged.
  Rat reference(const double* c) const {
    const auto poly = polygon_of(c);
    const std::vector<Rat> pixel{Rat(c[0]), Rat(c[1])};
    if (pixel[0].get_den() != 1 || pixel[1].get_den() != 1) throw Error(ErrorCode::bad_argument, "pixel: coordinates must be integers");
    check_simple(poly);
    return coverage_of(ExactKernel{}, poly, pixel);
  }
  json answer_json(const Rat& coverage) const { return {{"coverage", io::coordinate(coverage)}}; }
  Rat parse_answer(const json& a) const { return answer_coverage(a, "coverage"); }
  std::uint32_t judge(const double*, const Rat& got, const Rat& exact) const {
    return abs(got - exact) > kCoverageTolerance ? tags.bit(tags::coverage_error) : 0u;
  }
  // A kernel that throws (an overflow, or input its numbers cannot hold): non-finite, the
  // default error_mask.
};


// ---- conflation_over, conflation_msaa, conflation_abuffer, conflation_csaa -----------------
// A fan of triangles (centre, ring[i], ring[i + 1]) tiling the ring polygon, all meeting at
// the centre: shared edges and a shared vertex. Each scheme resolves the pixel's coverage
// from the triangles' fragments; the union (the ring) resolved by the same scheme is what a
// seam-free picture shows. conflation: the fan's coverage is below the union's exact one.

enum class Scheme { over, msaa, abuffer, csaa };

constexpr std::size_t kRing = 6;

// The fan's validity, exactly: the ring is simple and every triangle turns the way the
// ring does (so the centre sees the whole ring and the triangles tile it).
void check_fan(const std::vector<Rat>& centre, const RatPoints& ring) {
  check_simple(ring);
  Rat twice = 0;
  for (std::size_t i = 0, n = ring.size(); i < n; ++i) twice += ring[i][0] * ring[(i + 1) % n][1] - ring[(i + 1) % n][0] * ring[i][1];
  for (std::size_t i = 0, n = ring.size(); i < n; ++i) {
    const auto& a = ring[i];
    const auto& b = ring[(i + 1) % n];
    const Rat o = (a[0] - centre[0]) * (b[1] - centre[1]) - (a[1] - centre[1]) * (b[0] - centre[0]);
    if (sgn(o) != sgn(twice))
      throw Error(ErrorCode::bad_argument, "centre, ring: the fan does not tile the ring (triangle " + std::to_string(i) +
                                               " is degenerate or turns against the ring)");
  }
}

struct FanCoverage {
  Rat coverage, union_coverage;
};

struct ConflationSpec {
  using Answer = FanCoverage;
  static constexpr std::size_t case_size = 4 + 2 * kRing;
  static constexpr auto tags = spec::tag_table(tags::conflation, tags::non_finite);
  Scheme scheme = Scheme::over;

  ConflationSpec() = default;
  explicit ConflationSpec(Scheme s) : scheme(s) {}
  std::string name() const { return "conflation_" + scheme_name(); }
  std::string summary() const {
    switch (scheme) {
      case Scheme::over: return "a fan of triangles sharing edges and a vertex, exact analytic coverage composited with OVER: the seam (conflation) of vector rasterizers";
      case Scheme::msaa: return "a fan of triangles sharing edges and a vertex resolved by MSAA (standard 2/4/8/16-sample patterns, the fill rule at shared edges)";
      case Scheme::abuffer: return "a fan of triangles sharing edges and a vertex resolved by Carpenter's A-buffer (4x8 masks, front to back)";
      case Scheme::csaa: return "a fan of triangles sharing edges and a vertex resolved by CSAA (16 coverage samples, 4 colour slots, least-coverage replacement)";
    }
    return {};
  }
  spec::Metadata metadata() const {
    spec::Metadata m;
    m.section = "Coverage";
    m.exact_under_exact_kernels = exact_under_exact_kernels();
    // The sampling schemes conflate only when a rounded predicate loses a sample at a
    // shared edge; whether float does on these families is measured, not required.
    m.float_fails_on_its_families = !exact_under_exact_kernels();
    return m;
  }
  json example() const {
    json r = {{"centre", {0.5, 0.5}}, {"ring", {{-2, -2}, {3, -2}, {3, 3}, {-2, 3}}}, {"pixel", {0, 0}}};
    if (scheme == Scheme::msaa) r["samples"] = 4;
    return r;
  }
  json eval(io::Args& req, const KernelSpec& kernel) const {
    const auto centre = io::parse_coordinates(req.input("centre"), 2, "centre");
    const auto ring = parse_ring(req.input("ring"));
    const auto pixel = parse_pixel(req.input("pixel"));
    const int samples = scheme == Scheme::msaa ? parse_samples(req) : 0;
    check_fan(centre, ring);
    return with_kernel(kernel, [&](const auto& k) {
      bool inexact = false;
      json answer = answer_json(fan_coverage(k, centre, ring, pixel, samples, &inexact));
      if (inexact) answer["inexact_input"] = true;
      return answer;
    });
  }

  std::vector<std::string> families() const { return {"fan", "fan-on-samples", "near-samples"}; }
  void generate(std::size_t family, Rng& rng, double* c) const {
    const double reach = std::ldexp(1.0, static_cast<int>(rng.uniform_int(0, 16)));
    c[0] = std::round(rng.uniform(-reach, reach)), c[1] = std::round(rng.uniform(-reach, reach));
    double* ring = c + 4;
    if (family == 0) {
      c[2] = to_float(c[0] + rng.uniform(0, 1)), c[3] = to_float(c[1] + rng.uniform(0, 1));
      for (std::size_t i = 0; i < kRing; ++i) {
        const double a = 6.283185307179586 * (double(i) + rng.uniform(-0.4, 0.4)) / kRing, r = rng.uniform(1.5, 4);
        ring[2 * i] = to_float(c[0] + 0.5 + r * std::cos(a)), ring[2 * i + 1] = to_float(c[1] + 0.5 + r * std::sin(a));
      }
    } else {
      // The centre on a sample of the 16-sample pattern or a pixel corner; every spoke
      // through another one, extended 32 times its length (exact in float for these pixels).
      const auto pattern = sample_patterns::standard(16);
      auto point = [&](std::size_t j, double* out) {
        if (j < 16) {
          out[0] = c[0] + pattern.positions[j][0] / 16.0, out[1] = c[1] + pattern.positions[j][1] / 16.0;
        } else {
          out[0] = c[0] + double((j - 16) % 2), out[1] = c[1] + double((j - 16) / 2);
        }
      };
      std::array<std::size_t, 20> order{};
      for (std::size_t j = 0; j < order.size(); ++j) order[j] = j;
      for (std::size_t j = order.size() - 1; j > 0; --j) std::swap(order[j], order[static_cast<std::size_t>(rng.uniform_int(0, static_cast<std::int64_t>(j)))]);
      point(order[0], c + 2);
      std::array<std::pair<double, std::array<double, 2>>, kRing> spokes;
      for (std::size_t i = 0; i < kRing; ++i) {
        double s[2];
        point(order[1 + i], s);
        const double x = c[2] + 32 * (s[0] - c[2]), y = c[3] + 32 * (s[1] - c[3]);
        spokes[i] = {std::atan2(y - c[3], x - c[2]), {x, y}};
      }
      std::sort(spokes.begin(), spokes.end(), [](const auto& p, const auto& q) { return p.first < q.first; });
      for (std::size_t i = 0; i < kRing; ++i) ring[2 * i] = spokes[i].second[0], ring[2 * i + 1] = spokes[i].second[1];
      if (family == 2) gen::nudge(rng, c + 2, 2 + 2 * kRing);
    }
    if (rng.coin())
      for (std::size_t i = 0, j = kRing - 1; i < j; ++i, --j) std::swap(ring[2 * i], ring[2 * j]), std::swap(ring[2 * i + 1], ring[2 * j + 1]);
  }
  json request(const double* c) const {
    json r = {{"centre", spec::hex_point(c + 2, 2)}, {"ring", spec::hex_points(c + 4, kRing, 2)}, {"pixel", spec::hex_point(c, 2)}};
    if (scheme == Scheme::msaa) r["samples"] = kCaseSamples;
    return r;
  }
  template <Kernel K>
  FanCoverage run(const K& k, const double* c) const {
    return fan_coverage(k, {Rat(c[2]), Rat(c[3])}, ring_of(c), {Rat(c[0]), Rat(c[1])}, kCaseSamples);
  }
  // The exact coverages; a case that is not a valid fan (shrinking can make one) is not judged.
  FanCoverage reference(const double* c) const {
    const std::vector<Rat> centre{Rat(c[2]), Rat(c[3])}, pixel{Rat(c[0]), Rat(c[1])};
    const RatPoints ring = ring_of(c);
    if (pixel[0].get_den() != 1 || pixel[1].get_den() != 1) throw Error(ErrorCode::bad_argument, "pixel: coordinates must be integers");
    check_fan(centre, ring);
    return fan_coverage(ExactKernel{}, centre, ring, pixel, kCaseSamples);
  }
  json answer_json(const FanCoverage& r) const {
    return {{"coverage", io::coordinate(r.coverage)}, {"union_coverage", io::coordinate(r.union_coverage)}, {"conflation", r.coverage < r.union_coverage}};
  }
  FanCoverage parse_answer(const json& a) const { return {answer_coverage(a, "coverage"), answer_coverage(a, "union_coverage")}; }
  // Conflation: the fan's coverage is below the union's exact one (a seam shows through).
  std::uint32_t judge(const double*, const FanCoverage& got, const FanCoverage& exact) const {
    return got.coverage < exact.union_coverage ? tags.bit(tags::conflation) : 0u;
  }
  bool exact_under_exact_kernels() const { return scheme == Scheme::msaa || scheme == Scheme::abuffer; }

  // The fan's and the union's coverage of the pixel under kernel k and this scheme.
  template <class K>
  FanCoverage fan_coverage(const K& k, const std::vector<Rat>& centre, const RatPoints& ring, const std::vector<Rat>& pixel, int samples,
                           bool* inexact = nullptr) const {
    using FT = typename K::FT;
    using P = Point2<FT>;
    io::Converter<K> conv{k};
    const P o = conv.point2(centre), corner = conv.point2(pixel);
    std::vector<P> union_polygon;
    for (const auto& p : ring) union_polygon.push_back(conv.point2(p));
    std::vector<std::vector<P>> fan;
    for (std::size_t i = 0, n = union_polygon.size(); i < n; ++i) fan.push_back({o, union_polygon[i], union_polygon[(i + 1) % n]});
    if (inexact) *inexact = conv.inexact;
    FanCoverage r;
    if (scheme == Scheme::over) {
      std::vector<FT> a;
      for (const auto& t : fan) a.push_back(pixel_coverage(k, t, corner).coverage);
      r.coverage = k.to_rational(composite_over(k, a).alpha);
      r.union_coverage = k.to_rational(pixel_coverage(k, union_polygon, corner).coverage);
      return r;
    }
    const SamplePattern pattern = scheme == Scheme::msaa ? sample_patterns::standard(samples)
                                  : scheme == Scheme::abuffer ? sample_patterns::abuffer()
                                                               : sample_patterns::standard(16);
    auto bits = [&](const std::vector<P>& poly) {
      const auto m = sample_coverage(k, poly, corner, pattern).mask;
      std::uint32_t b = 0;
      for (std::size_t s = 0; s < m.size(); ++s) b |= m[s] ? (1u << s) : 0u;
      return b;
    };
    const Rat n(static_cast<long>(pattern.size()));
    r.union_coverage = Rat(std::popcount(bits(union_polygon))) / n;
    std::vector<std::uint32_t> masks;
    for (const auto& t : fan) masks.push_back(bits(t));
    if (scheme == Scheme::msaa) {
      std::uint32_t all = 0;
      for (auto m : masks) all |= m;  // each sample shows the last fragment that covered it
      r.coverage = Rat(std::popcount(all)) / n;
    } else if (scheme == Scheme::abuffer) {
      std::vector<AbufferFragment<FT>> frags;
      for (auto m : masks) frags.push_back({m, k.one()});
      r.coverage = k.to_rational(abuffer_resolve(k, frags).coverage);
    } else {
      std::vector<std::uint16_t> m16;
      for (auto m : masks) m16.push_back(static_cast<std::uint16_t>(m));
      r.coverage = Rat(std::popcount(csaa_resolve(m16).covered())) / n;
    }
    r.coverage.canonicalize();
    r.union_coverage.canonicalize();
    return r;
  }

  static constexpr int kCaseSamples = 4;  // conflation_msaa's campaign cases: 4x MSAA
  static RatPoints ring_of(const double* c) {
    RatPoints ring;
    for (std::size_t j = 0; j < kRing; ++j) ring.push_back({Rat(c[4 + 2 * j]), Rat(c[5 + 2 * j])});
    return ring;
  }
  std::string scheme_name() const {
    switch (scheme) {
      case Scheme::over: return "over";
      case Scheme::msaa: return "msaa";
      case Scheme::abuffer: return "abuffer";
      case Scheme::csaa: return "csaa";
    }
    return {};
  }
  static RatPoints parse_ring(const json& v) {
    if (!v.is_array()) throw Error(ErrorCode::bad_argument, "ring: expected an array of points");
    limits::check(v.size(), limits::fan_ring_vertices, "ring", "vertices");
    if (v.size() < 3) throw Error(ErrorCode::wrong_arity, "ring: expected at least 3 points, got " + std::to_string(v.size()));
    RatPoints r;
    for (std::size_t i = 0; i < v.size(); ++i) r.push_back(io::parse_coordinates(v[i], 2, "ring[" + std::to_string(i) + "]"));
    return r;
  }
  static int parse_samples(io::Args& req) {
    const long long n = req.integer("samples", 4, 1, 16);
    if (n != 1 && n != 2 && n != 4 && n != 8 && n != 16)
      throw Error(ErrorCode::bad_argument, "samples: " + std::to_string(n) + " is not one of 1, 2, 4, 8, 16 (the standard patterns)");
    return static_cast<int>(n);
  }
};

}  // namespace

void add_coverage_ops(std::vector<OpPtr>& ops) {
  ops.push_back(make_spec_op<PixelCoverageSpec>());
  for (const Scheme s : {Scheme::over, Scheme::msaa, Scheme::abuffer, Scheme::csaa}) ops.push_back(make_spec_op(ConflationSpec(s)));
}

}  // namespace sightline
