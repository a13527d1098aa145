#include "depth_command.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>

#include <sightline/fuzz/engine/json_io.hpp>
#include <sightline/fuzz/engine/stats.hpp>
#include <sightline/fuzz/engine/svg.hpp>
#include <sightline/fuzz/ops/depth_ops.hpp>
#include <sightline/geom/kernel/exact_kernel.hpp>
#include <sightline/predicates/error.hpp>

namespace sightline {
namespace {

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == ',') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

mpq_class number(const std::string& text, const std::string& what) { return io::parse_number_text(text, what); }

// The width of the depth cell just above `d`: a pair of surfaces there separated by more
// than this is always stored differently. The cell starts at the first edge above d,
// d + step(d); a point a hair past that edge is inside it, and its own step reaches the
// cell's far edge.
std::optional<double> cell_width(const depth::Setup& s, const mpq_class& d, const mpq_class& range_end) {
  if (s.format == DepthFormat::exact) return 0.0;  // every separation is resolved
  const auto s1 = depth::step(s, d);
  if (!s1) return std::nullopt;
  mpq_class tiny = sgn(*s1) > 0 ? mpq_class(*s1 / mpq_class(mpz_class(1) << 30)) : mpq_class(d / mpq_class(mpz_class(1) << 60));
  const mpq_class e = d + *s1 + tiny;
  if (e > range_end) return std::nullopt;
  const auto s2 = depth::step(s, e);
  if (!s2) return std::nullopt;
  return mpq_class(*s2 + tiny).get_d();
}

struct Curve {
  depth::Setup setup;
  std::string label;
};

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

const char* kColours[] = {"#1f6feb", "#d1242f", "#1a7f37", "#8250df", "#bf8700", "#0a7f8f", "#cf222e", "#57606a"};
const char* kDashes[] = {"", "8 4", "2 3", "", "6 2 2 2", "1 2", ""};

// Figure 36.14: step against distance, log-log.
std::string plot_svg(const std::vector<Curve>& curves, const mpq_class& near_, const mpq_class& far_) {
  const int W = 960, H = 640, L = 80, R = 250, T = 40, B = 60;
  const double x0 = std::log10(near_.get_d()), x1 = std::log10(far_.get_d());
  constexpr int kSamples = 48;
  std::vector<std::vector<std::pair<double, double>>> pts(curves.size());
  double ymin = INFINITY, ymax = -INFINITY;
  for (std::size_t c = 0; c < curves.size(); ++c)
    for (int i = 0; i < kSamples; ++i) {
      const double lx = x0 + (x1 - x0) * (i + 0.5) / kSamples;
      const mpq_class d(std::pow(10.0, lx));
      if (d < near_ || d > far_) continue;
      std::optional<double> w;
      try {
        w = cell_width(curves[c].setup, d, far_);
      } catch (const Error&) {
        continue;
      }
      if (!w || !(*w > 0)) continue;
      pts[c].push_back({lx, std::log10(*w)});
      ymin = std::min(ymin, std::log10(*w)), ymax = std::max(ymax, std::log10(*w));
    }
  if (!(ymin <= ymax)) ymin = -1, ymax = 1;
  ymin = std::floor(ymin), ymax = std::ceil(ymax);
  if (ymax == ymin) ymax += 1;
  auto X = [&](double lx) { return L + (lx - x0) / (x1 - x0) * (W - L - R); };
  auto Y = [&](double ly) { return H - B - (ly - ymin) / (ymax - ymin) * (H - T - B); };
  std::string s = svg::open(W, H) + svg::rect(0, 0, W, H, "#ffffff", "#ddd");
  s += svg::text(L, 22, "resolvable step (width of the depth cell) against distance; near " + fmt(near_.get_d()) + ", far " + fmt(far_.get_d()), 13);
  for (int e = static_cast<int>(std::ceil(x0)); e <= static_cast<int>(std::floor(x1)); ++e) {
    s += svg::line(X(e), T, X(e), H - B, "#eee", 1);
    s += svg::text(X(e), H - B + 16, "1e" + std::to_string(e), 10, "#555", "middle");
  }
  for (int e = static_cast<int>(ymin); e <= static_cast<int>(ymax); ++e) {
    s += svg::line(L, Y(e), W - R, Y(e), "#eee", 1);
    s += svg::text(L - 6, Y(e) + 4, "1e" + std::to_string(e), 10, "#555", "end");
  }
  s += svg::text((L + W - R) / 2.0, H - 18, "distance D (log)", 12, "#222", "middle");
  s += svg::text(14, (T + H - B) / 2.0, "step (log)", 12, "#222");
  for (std::size_t c = 0; c < curves.size(); ++c) {
    if (pts[c].empty()) continue;
    std::string p;
    for (const auto& [lx, ly] : pts[c]) p += svg::num(X(lx)) + "," + svg::num(Y(ly)) + " ";
    const auto enc = static_cast<std::size_t>(curves[c].setup.encoding), form = static_cast<std::size_t>(curves[c].setup.format);
    const std::string dash = kDashes[form % 7];
    s += "<polyline points=\"" + p + "\" fill=\"none\" stroke=\"" + kColours[enc % 8] + "\" stroke-width=\"1.5\"" +
         (dash.empty() ? std::string() : " stroke-dasharray=\"" + dash + "\"") + "><title>" + svg::escape(curves[c].label) +
         "</title></polyline>";
    const double ly = T + 14.0 * static_cast<double>(c);
    s += svg::line(W - R + 10, ly, W - R + 40, ly, kColours[enc % 8], 2) + svg::text(W - R + 46, ly + 4, curves[c].label, 10);
  }
  return s + svg::close();
}

// Figure 36.13: where the representable depths sit along the distance axis, for a 4-bit
// unorm (15 steps) and a toy float (3 significand bits, exponents down to 2^-8), so that
// the crowding can be seen.
std::string points_svg(const std::vector<DepthEncoding>& encodings, const mpq_class& near_, const mpq_class& far_) {
  const ExactKernel k;
  std::vector<std::pair<std::string, std::vector<double>>> rows;
  std::vector<mpq_class> unorm, toy;
  for (int i = 0; i <= 15; ++i) unorm.push_back(mpq_class(i, 15));
  toy.push_back(0);
  for (int e = -8; e < 0; ++e)
    for (int m = 4; m < 8; ++m) toy.push_back(mpq_class(m) / mpq_class(mpz_class(1) << (2 - e)));
  toy.push_back(1);
  for (auto e : encodings) {
    if (e == DepthEncoding::w) continue;
    for (int kind = 0; kind < 2; ++kind) {
      std::vector<double> ds;
      for (const auto& v : kind == 0 ? unorm : toy) {
        const auto d = distance_at(k, e, near_, far_, v);
        if (d && *d >= near_ && *d <= far_) ds.push_back(d->get_d());
      }
      rows.push_back({std::string(to_string(e)) + (kind == 0 ? ", unorm4" : ", toy float"), ds});
    }
  }
  const int W = 960, L = 200, R = 20, rowh = 26;
  const int H = 60 + rowh * static_cast<int>(rows.size());
  const double n = near_.get_d(), f = far_.get_d();
  auto X = [&](double d) { return L + (d - n) / (f - n) * (W - L - R); };
  std::string s = svg::open(W, H) + svg::rect(0, 0, W, H, "#ffffff", "#ddd");
  s += svg::text(10, 20, "representable depths along the distance axis (linear), near " + fmt(n) + " to far " + fmt(f), 13);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const double y = 44 + rowh * static_cast<double>(r);
    s += svg::text(10, y + 4, rows[r].first, 11);
    s += svg::line(L, y, W - R, y, "#bbb", 1);
    for (double d : rows[r].second) s += svg::line(X(d), y - 8, X(d), y + 8, kColours[r / 2 % 8], 1.5);
  }
  return s + svg::close();
}

// The z-fighting rate of a curve: pairs of surfaces at a and a (1 + separation), a at
// 1000 log-spaced distances over [near, far / (1 + separation)], each pair drawn in both
// orders; a pair fights when the depth test does not keep the nearer surface.
std::string zfight_cell(const depth::Setup& s, const mpq_class& separation, const mpq_class& far_) {
  constexpr int kPairs = 1000;
  const mpq_class top = far_ / (1 + separation);
  const double l0 = std::log(s.near_.get_d()), l1 = std::log(top.get_d());
  std::uint64_t fights = 0, n = 0;
  for (int i = 0; i < kPairs; ++i) {
    mpq_class a(std::exp(l0 + (l1 - l0) * (i + 0.5) / kPairs));
    if (a < s.near_) a = s.near_;
    if (a > top) a = top;
    const mpq_class b = a * (1 + separation);
    try {
      fights += depth::resolve(s, a, b) != -1;
      fights += depth::resolve(s, b, a) != 1;
      n += 2;
    } catch (const Error&) {
    }
  }
  const Interval r = wilson95(fights, n);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g%% [%.3g, %.3g]", 100 * r.rate, 100 * r.low, 100 * r.high);
  return buf;
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  if (!f || !(f << text)) throw Error(ErrorCode::io_error, "cannot write " + path);
}

}  // namespace

int run_depth(const DepthCommandOptions& o, std::string& out) {
  if (o.near_.empty()) throw Error(ErrorCode::bad_argument, "depth needs --near");
  if (o.far_.empty()) throw Error(ErrorCode::bad_argument, "depth needs --far (the range plotted; the infinite encodings ignore it)");
  const mpq_class near_ = number(o.near_, "--near"), far_ = number(o.far_, "--far");
  if (sgn(near_) <= 0) throw Error(ErrorCode::bad_argument, "--near: the near distance must be positive");
  if (far_ <= near_) throw Error(ErrorCode::bad_argument, "--far: the far distance must exceed --near");
  if (o.points < 2 || o.points > 64) throw Error(ErrorCode::bad_argument, "--points: from 2 to 64");
  const depth::Compute compute = depth::parse_compute(o.compute);
  std::vector<DepthEncoding> encodings;
  std::vector<DepthFormat> formats;
  if (o.encodings.empty())
    for (std::size_t i = 0; i < depth_encoding_names.size(); ++i) encodings.push_back(static_cast<DepthEncoding>(i));
  for (const auto& n : split(o.encodings)) encodings.push_back(parse_depth_encoding(n));
  if (o.formats.empty())
    for (std::size_t i = 0; i + 1 < depth_format_names.size(); ++i) formats.push_back(static_cast<DepthFormat>(i));
  for (const auto& n : split(o.formats)) formats.push_back(parse_depth_format(n));

  std::vector<mpq_class> distances;
  if (o.at.empty()) {
    const double l0 = std::log(near_.get_d()), l1 = std::log(far_.get_d());
    for (int i = 0; i < o.points; ++i) {
      mpq_class d(static_cast<double>(static_cast<float>(std::exp(l0 + (l1 - l0) * i / (o.points - 1)))));
      distances.push_back(i == 0 ? near_ : (i + 1 == o.points ? mpq_class(far_ * mpq_class(1023, 1024)) : d));
    }
  } else {
    for (const auto& t : split(o.at)) {
      const mpq_class d = number(t, "--at");
      if (d < near_ || d > far_) throw Error(ErrorCode::out_of_range, "--at: " + t + " is outside [--near, --far]");
      distances.push_back(d);
    }
  }
  std::optional<mpq_class> need;
  if (!o.step.empty()) {
    need = number(o.step, "--step");
    if (sgn(*need) <= 0) throw Error(ErrorCode::bad_argument, "--step: the separation must be positive");
  }

  std::optional<mpq_class> zfight;
  if (!o.zfight.empty()) {
    zfight = number(o.zfight, "--zfight");
    if (sgn(*zfight) <= 0) throw Error(ErrorCode::bad_argument, "--zfight: the relative separation must be positive");
  }

  std::vector<Curve> curves;
  for (auto e : encodings)
    for (auto f : formats) {
      depth::Setup s{e, f, compute, near_, far_};
      if (e == DepthEncoding::w && is_unorm(f)) continue;  // w stores D itself: float formats only
      curves.push_back({s, std::string(to_string(e)) + " " + std::string(to_string(f))});
    }

  std::ostringstream t;
  t << "resolvable step (width of the depth cell just above each distance; - : none in range) with compute " << depth::to_string(compute)
    << ", near " << fmt(near_.get_d()) << ", far " << fmt(far_.get_d()) << "\n";
  t << "encoding              format  ";
  for (const auto& d : distances) t << " " << std::string(std::max(0, 9 - static_cast<int>(fmt(d.get_d()).size())), ' ') << fmt(d.get_d());
  if (need) t << "   near needed for " << fmt(need->get_d()) << " at " << fmt(distances.back().get_d());
  if (zfight) t << "   z-fighting at separation " << fmt(zfight->get_d()) << " x distance (95% interval)";
  t << "\n";
  for (const auto& c : curves) {
    std::string name = std::string(to_string(c.setup.encoding));
    name.resize(std::max<std::size_t>(name.size(), 22), ' ');
    std::string form = std::string(to_string(c.setup.format));
    form.resize(8, ' ');
    t << name << form;
    for (const auto& d : distances) {
      std::string cell = "-";
      try {
        if (const auto w = cell_width(c.setup, d, far_)) cell = fmt(*w);
      } catch (const Error& e) {
        cell = "err";
      }
      t << " " << std::string(std::max(0, 9 - static_cast<int>(cell.size())), ' ') << cell;
    }
    if (need) {
      // The smallest near plane (bisection in log scale) whose cell width at the last
      // distance is at most the separation; the width shrinks as the near plane moves out.
      const mpq_class at = distances.back();
      auto ok = [&](double n) {
        depth::Setup s = c.setup;
        s.near_ = mpq_class(n);
        if (s.near_ > at) return false;
        try {
          const auto w = cell_width(s, at, far_);
          return w && *w <= need->get_d();
        } catch (const Error&) {
          return false;
        }
      };
      const double hi0 = at.get_d();
      double lo = hi0 * 0x1p-40, hi = hi0;
      std::string answer;
      if (ok(lo)) {
        answer = "any (" + fmt(lo) + ", the smallest tried, suffices)";
      } else if (!ok(hi)) {
        answer = "none";
      } else {
        for (int i = 0; i < 40; ++i) {
          const double mid = std::sqrt(lo * hi);
          (ok(mid) ? hi : lo) = mid;
        }
        answer = ">= " + fmt(hi);
      }
      t << "   " << answer;
    }
    if (zfight) t << "   " << zfight_cell(c.setup, *zfight, far_);
    t << "\n";
  }
  if (!o.out.empty()) {
    write_file(o.out, plot_svg(curves, near_, far_));
    const auto dot = o.out.find_last_of('.');
    const std::string points = (dot == std::string::npos ? o.out : o.out.substr(0, dot)) + "-points.svg";
    write_file(points, points_svg(encodings, near_, far_));
    t << "wrote " << o.out << " (step against distance) and " << points << " (representable depths)\n";
  }
  out = t.str();
  return 0;
}

}  // namespace sightline
