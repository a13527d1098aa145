#include "heat_map.hpp"

#include <algorithm>
#include <cmath>

#include <sightline/fuzz/engine/svg.hpp>

#include "table.hpp"

namespace sightline {

namespace {

// Rates are shown on a log scale from 10^-kDecades to 1 (rates below the scale take its
// lightest colour, and their label tells them apart).
constexpr int kDecades = 5;
constexpr const char* kZeroFill = "#d9f0d3";
constexpr const char* kNotRunFill = "#ffffff";

struct Rgb {
  double r, g, b;
};

// A sequential ramp, light yellow (rare failures) to dark red (every case fails).
std::string ramp(double t) {
  static const Rgb stops[] = {{255, 237, 160}, {254, 178, 76}, {240, 59, 32}, {128, 0, 38}};
  t = std::clamp(t, 0.0, 1.0) * 3;
  const int i = std::min(2, static_cast<int>(t));
  const double u = t - i;
  const Rgb& a = stops[i];
  const Rgb& b = stops[i + 1];
  char s[8];
  std::snprintf(s, sizeof s, "#%02x%02x%02x", static_cast<int>(std::lround(a.r + (b.r - a.r) * u)),
                static_cast<int>(std::lround(a.g + (b.g - a.g) * u)), static_cast<int>(std::lround(a.b + (b.b - a.b) * u)));
  return s;
}

double scale_position(double rate) { return std::clamp((std::log10(rate) + kDecades) / kDecades, 0.0, 1.0); }

struct Cell {
  std::uint64_t cases = 0, failing = 0;
};

Cell cell_of(const CampaignResult& r, const std::string& kernel) {
  Cell c;
  const auto it = std::find(r.kernel_names.begin(), r.kernel_names.end(), kernel);
  if (it == r.kernel_names.end()) return c;
  for (const auto& f : r.counts[static_cast<std::size_t>(it - r.kernel_names.begin())]) c.cases += f.cases, c.failing += f.failing;
  return c;
}

std::string legend(double x, double y, double height) {
  std::string s = svg::text(x, y - 8, "failing cases", 11, "#222");
  const int steps = 50;
  const double w = 14;
  for (int i = 0; i < steps; ++i) {
    const double t = 1 - (i + 0.5) / steps;
    s += svg::rect(x, y + height * i / steps, w, height / steps + 0.5, ramp(t));
  }
  s += svg::rect(x, y, w, height, "none", "#888");
  for (int d = 0; d <= kDecades; ++d) {
    const double ty = y + height * d / kDecades;
    s += svg::line(x + w, ty, x + w + 4, ty, "#444", 1);
    s += svg::text(x + w + 7, ty + 3.5, percent(std::pow(10.0, -d)) + (d == kDecades ? " or less" : ""), 10, "#444");
  }
  const double sy = y + height + 18;
  s += svg::rect(x, sy, w, 12, kZeroFill, "#888") + svg::text(x + w + 7, sy + 10, "0: no case failed", 10, "#444");
  s += svg::rect(x, sy + 20, w, 12, "url(#sl-not-run)", "#888") + svg::text(x + w + 7, sy + 30, "not run", 10, "#444");
  s += svg::rect(x, sy + 40, w, 12, "#fff", "#ccc") + svg::text(x + w + 7, sy + 50, "n/a: the op does not take the kernel", 10, "#444");
  return s;
}

}  // namespace

std::string failure_heat_map(const std::vector<const CampaignResult*>& results) {
  std::vector<std::string> kernels;
  std::size_t longest = 8;
  for (const CampaignResult* r : results) {
    longest = std::max(longest, r->op.size());
    for (const auto& k : r->kernel_names)
      if (std::find(kernels.begin(), kernels.end(), k) == kernels.end()) kernels.push_back(k);
  }
  const double cell_w = 66, cell_h = 17, top = 34, left = 14 + 6.6 * static_cast<double>(longest);
  const double grid_w = cell_w * static_cast<double>(kernels.size()), grid_h = cell_h * static_cast<double>(results.size());
  const double legend_x = left + grid_w + 24;
  const int w = static_cast<int>(legend_x + 230);
  const int h = static_cast<int>(top + std::max(grid_h, 215.0) + 16);

  std::string s = svg::open(w, h);
  s += "<defs><pattern id=\"sl-not-run\" width=\"6\" height=\"6\" patternUnits=\"userSpaceOnUse\" patternTransform=\"rotate(45)\">"
       "<rect width=\"6\" height=\"6\" fill=\"" +
       std::string(kNotRunFill) + "\"/><line x1=\"0\" y1=\"0\" x2=\"0\" y2=\"6\" stroke=\"#c8c8c8\" stroke-width=\"2\"/></pattern></defs>";
  s += svg::rect(0, 0, w, h, "#fff");
  for (std::size_t k = 0; k < kernels.size(); ++k)
    s += svg::text(left + cell_w * (static_cast<double>(k) + 0.5), top - 8, kernels[k], 11, "#222", "middle");
  for (std::size_t i = 0; i < results.size(); ++i) {
    const CampaignResult& r = *results[i];
    const double y = top + cell_h * static_cast<double>(i);
    s += svg::text(left - 6, y + cell_h - 5, r.op, 11, "#222", "end");
    for (std::size_t k = 0; k < kernels.size(); ++k) {
      const double x = left + cell_w * static_cast<double>(k);
      if (std::find(r.kernel_names.begin(), r.kernel_names.end(), kernels[k]) == r.kernel_names.end()) {
        // Not in the op's campaign: the op does not take the kernel (implicit, on the ops
        // that refuse it), which is not a cell left unrun.
        s += "<g data-op=\"" + svg::escape(r.op) + "\" data-kernel=\"" + svg::escape(kernels[k]) + "\" data-unsupported=\"true\"><title>" +
             svg::escape(r.op) + " does not take " + svg::escape(kernels[k]) + "</title>";
        s += svg::rect(x, y, cell_w, cell_h, "#fff", "#eee");
        s += svg::text(x + cell_w / 2, y + cell_h - 5, "n/a", 10, "#999", "middle") + "</g>";
        continue;
      }
      const Cell c = cell_of(r, kernels[k]);
      std::string fill, label, ink = "#222", title;
      if (c.cases == 0) {
        fill = "url(#sl-not-run)", label = "not run", ink = "#777", title = "not run";
      } else {
        const double rate = static_cast<double>(c.failing) / static_cast<double>(c.cases);
        const double t = c.failing == 0 ? 0 : scale_position(rate);
        fill = c.failing == 0 ? kZeroFill : ramp(t);
        label = percent(rate);
        ink = t > 0.55 ? "#fff" : "#222";
        title = std::to_string(c.failing) + " of " + std::to_string(c.cases) + " cases failed";
      }
      s += "<g data-op=\"" + svg::escape(r.op) + "\" data-kernel=\"" + svg::escape(kernels[k]) + "\" data-cases=\"" +
           std::to_string(c.cases) + "\" data-failing=\"" + std::to_string(c.failing) + "\"><title>" + svg::escape(r.op) + " under " +
           svg::escape(kernels[k]) + ": " + title + "</title>";
      s += svg::rect(x, y, cell_w, cell_h, fill, "#fff");
      s += svg::text(x + cell_w / 2, y + cell_h - 5, label, 10, ink, "middle") + "</g>";
    }
  }
  s += legend(legend_x, top + 6, 120);
  return s + svg::close();
}

}  // namespace sightline
