// A tiny SVG writer for the report's pictures (fragments to inline in HTML).
#pragma once

#include <cstdio>
#include <string>

namespace sightline::svg {

inline std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

inline std::string escape(const std::string& s) {
  std::string r;
  for (char c : s) {
    switch (c) {
      case '<': r += "&lt;"; break;
      case '>': r += "&gt;"; break;
      case '&': r += "&amp;"; break;
      case '"': r += "&quot;"; break;
      default: r += c;
    }
  }
  return r;
}

inline std::string open(int w, int h) {
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(w) + "\" height=\"" + std::to_string(h) +
         "\" viewBox=\"0 0 " + std::to_string(w) + " " + std::to_string(h) + "\">";
}
inline std::string close() { return "</svg>"; }

inline std::string line(double x1, double y1, double x2, double y2, const std::string& stroke, double width = 1.5,
                        const std::string& extra = "") {
  return "<line x1=\"" + num(x1) + "\" y1=\"" + num(y1) + "\" x2=\"" + num(x2) + "\" y2=\"" + num(y2) + "\" stroke=\"" + stroke +
         "\" stroke-width=\"" + num(width) + "\" " + extra + "/>";
}
inline std::string circle(double x, double y, double r, const std::string& fill, const std::string& stroke = "none") {
  return "<circle cx=\"" + num(x) + "\" cy=\"" + num(y) + "\" r=\"" + num(r) + "\" fill=\"" + fill + "\" stroke=\"" + stroke + "\"/>";
}
inline std::string text(double x, double y, const std::string& s, int size = 12, const std::string& fill = "#222",
                        const std::string& anchor = "start") {
  return "<text x=\"" + num(x) + "\" y=\"" + num(y) + "\" font-size=\"" + std::to_string(size) +
         "\" font-family=\"sans-serif\" fill=\"" + fill + "\" text-anchor=\"" + anchor + "\">" + escape(s) + "</text>";
}
inline std::string rect(double x, double y, double w, double h, const std::string& fill, const std::string& stroke = "none") {
  return "<rect x=\"" + num(x) + "\" y=\"" + num(y) + "\" width=\"" + num(w) + "\" height=\"" + num(h) + "\" fill=\"" + fill +
         "\" stroke=\"" + stroke + "\"/>";
}
inline std::string polyline(const std::string& points, const std::string& stroke, double width = 1.5) {
  return "<polyline points=\"" + points + "\" fill=\"none\" stroke=\"" + stroke + "\" stroke-width=\"" + num(width) + "\"/>";
}
inline std::string polygon(const std::string& points, const std::string& fill, const std::string& stroke = "none") {
  return "<polygon points=\"" + points + "\" fill=\"" + fill + "\" stroke=\"" + stroke + "\"/>";
}

}  // namespace sightline::svg
