// The orientation map of Kettner, Mehlhorn, Pion, Schirra and Yap ("Classroom examples of
// robustness problems in geometric computations", 2008), for three kernels side by side.
//
// For p = (0.5 + X step, 0.5 + Y step), X, Y in [0, 256), q = (12, 12) and r = (24, 24),
// each cell (X, Y) is coloured by the sign of orient2d(p, q, r). Exactly, the diagonal
// X == Y is collinear (p lies on the line y = x), the cells above it turn one way and the
// cells below it the other: a clean split. Rounded arithmetic scatters wrong signs in a
// band around the diagonal.
//
//   panel 1  float    step 2^-24 (one float ulp at 0.5)
//   panel 2  double   step 2^-53 (one double ulp at 0.5)
//   panel 3  filtered step 2^-53: the same inputs as double, exact decisions
//
// Colours: blue = positive (counter-clockwise, p left of q->r), red = negative (right of
// it), yellow = zero (collinear). A cell whose sign differs from ExactKernel's on the same
// input is drawn in a dark shade of the colour the kernel answered. Y grows upwards.
//
// Usage: orientation_map [output.png]   (default orientation-map.png)
// Prints how many cells each kernel gets wrong; exits with 1 if filtered gets any wrong.
#include <png.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include <sightline/fuzz/orientation_map.hpp>
#include <sightline/geom/kernel/kernels.hpp>

namespace {

using sightline::OrientationMap;
using sightline::Sign;

struct Rgb {
  std::uint8_t r, g, b;
};

constexpr int kCell = 2;                               // pixels per cell side
constexpr int kPanel = OrientationMap::size * kCell;  // 512
constexpr int kMargin = 16;
constexpr int kGap = 16;
constexpr int kLabel = 7 * 2 + 8;  // label band: 5x7 glyphs at 2x, plus padding
constexpr int kLegend = 7 * 2 + 8;

class Image {
 public:
  Image(int w, int h, Rgb bg) : w_(w), h_(h), px_(static_cast<std::size_t>(w) * h, bg) {}
  void set(int x, int y, Rgb c) {
    if (x >= 0 && y >= 0 && x < w_ && y < h_) px_[static_cast<std::size_t>(y) * w_ + x] = c;
  }
  void fill(int x0, int y0, int w, int h, Rgb c) {
    for (int y = y0; y < y0 + h; ++y)
      for (int x = x0; x < x0 + w; ++x) set(x, y, c);
  }
  int width() const { return w_; }
  int height() const { return h_; }

  bool write_png(const std::string& path) const {
    FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return false;
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!png || !info || setjmp(png_jmpbuf(png))) {
      png_destroy_write_struct(&png, &info);
      std::fclose(f);
      return false;
    }
    png_init_io(png, f);
    png_set_IHDR(png, info, w_, h_, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    std::vector<png_byte> row(static_cast<std::size_t>(w_) * 3);
    for (int y = 0; y < h_; ++y) {
      for (int x = 0; x < w_; ++x) {
        const Rgb c = px_[static_cast<std::size_t>(y) * w_ + x];
        row[3 * x] = c.r;
        row[3 * x + 1] = c.g;
        row[3 * x + 2] = c.b;
      }
      png_write_row(png, row.data());
    }
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    return std::fclose(f) == 0;
  }

 private:
  int w_, h_;
  std::vector<Rgb> px_;
};

// A tiny 5x7 bitmap font, only for the labels below (no font library needed).
struct Glyph {
  char c;
  std::array<const char*, 7> rows;
};
constexpr Glyph kFont[] = {
    {'a', {".....", ".....", ".###.", "....#", ".####", "#...#", ".####"}},
    {'b', {"#....", "#....", "####.", "#...#", "#...#", "#...#", "####."}},
    {'c', {".....", ".....", ".####", "#....", "#....", "#....", ".####"}},
    {'d', {"....#", "....#", ".####", "#...#", "#...#", "#...#", ".####"}},
    {'e', {".....", ".....", ".###.", "#...#", "#####", "#....", ".###."}},
    {'f', {"..##.", ".#..#", ".#...", "###..", ".#...", ".#...", ".#..."}},
    {'g', {".....", ".####", "#...#", "#...#", ".####", "....#", ".###."}},
    {'i', {"..#..", ".....", ".##..", "..#..", "..#..", "..#..", ".###."}},
    {'l', {".##..", "..#..", "..#..", "..#..", "..#..", "..#..", ".###."}},
    {'n', {".....", ".....", "#.##.", "##..#", "#...#", "#...#", "#...#"}},
    {'o', {".....", ".....", ".###.", "#...#", "#...#", "#...#", ".###."}},
    {'p', {".....", "####.", "#...#", "#...#", "####.", "#....", "#...."}},
    {'r', {".....", ".....", "#.##.", "##..#", "#....", "#....", "#...."}},
    {'s', {".....", ".....", ".####", "#....", ".###.", "....#", "####."}},
    {'t', {".#...", ".#...", "###..", ".#...", ".#...", ".#..#", "..##."}},
    {'u', {".....", ".....", "#...#", "#...#", "#...#", "#..##", ".##.#"}},
    {'v', {".....", ".....", "#...#", "#...#", "#...#", ".#.#.", "..#.."}},
    {'w', {".....", ".....", "#...#", "#...#", "#.#.#", "#.#.#", ".#.#."}},
    {'x', {".....", ".....", "#...#", ".#.#.", "..#..", ".#.#.", "#...#"}},
    {'z', {".....", ".....", "#####", "...#.", "..#..", ".#...", "#####"}},
    {'2', {".###.", "#...#", "....#", "..##.", ".#...", "#....", "#####"}},
    {'3', {"####.", "....#", "....#", ".###.", "....#", "....#", "####."}},
    {'4', {"...#.", "..##.", ".#.#.", "#..#.", "#####", "...#.", "...#."}},
    {'5', {"#####", "#....", "####.", "....#", "....#", "#...#", ".###."}},
    {'-', {".....", ".....", ".....", ".###.", ".....", ".....", "....."}},
    {'^', {"..#..", ".#.#.", "#...#", ".....", ".....", ".....", "....."}},
    {' ', {".....", ".....", ".....", ".....", ".....", ".....", "....."}},
};

// Draws text with its top-left corner at (x, y), each font pixel `s` pixels wide.
int draw_text(Image& img, int x, int y, const std::string& text, Rgb ink, int s = 2) {
  for (const char ch : text) {
    for (const Glyph& g : kFont) {
      if (g.c != ch) continue;
      for (int row = 0; row < 7; ++row)
        for (int col = 0; col < 5; ++col)
          if (g.rows[row][col] == '#') img.fill(x + col * s, y + row * s, s, s, ink);
    }
    x += 6 * s;
  }
  return x;
}

constexpr Rgb kInk{40, 40, 40};
constexpr Rgb kBackground{255, 255, 255};

Rgb colour(Sign s, bool wrong) {
  switch (s) {
    case Sign::positive: return wrong ? Rgb{10, 30, 120} : Rgb{150, 190, 240};
    case Sign::negative: return wrong ? Rgb{140, 10, 10} : Rgb{245, 160, 150};
    case Sign::zero: return wrong ? Rgb{150, 120, 0} : Rgb{250, 215, 40};
  }
  return kInk;
}

// One panel at (x0, y0): cell (X, Y) covers pixels [x0 + 2X, +2) x [y0 + 2(255 - Y), +2).
int draw_panel(Image& img, int x0, int y0, const OrientationMap& map, const OrientationMap& exact) {
  int wrong = 0;
  for (int y = 0; y < OrientationMap::size; ++y)
    for (int x = 0; x < OrientationMap::size; ++x) {
      const bool w = map.at(x, y) != exact.at(x, y);
      wrong += w;
      img.fill(x0 + x * kCell, y0 + (OrientationMap::size - 1 - y) * kCell, kCell, kCell, colour(map.at(x, y), w));
    }
  return wrong;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string out = argc > 1 ? argv[1] : "orientation-map.png";
  constexpr double float_step = 0x1p-24, double_step = 0x1p-53;

  const sightline::ExactKernel exact;
  const OrientationMap exact_float_grid = sightline::orientation_map(exact, float_step);
  const OrientationMap exact_double_grid = sightline::orientation_map(exact, double_step);

  struct Panel {
    std::string label;
    OrientationMap map;
    const OrientationMap* exact;
  };
  const std::array<Panel, 3> panels = {{
      {"float 2^-24", sightline::orientation_map(sightline::FloatKernel{}, float_step), &exact_float_grid},
      {"double 2^-53", sightline::orientation_map(sightline::DoubleKernel{}, double_step), &exact_double_grid},
      {"filtered 2^-53", sightline::orientation_map(sightline::FilteredKernel{}, double_step), &exact_double_grid},
  }};

  const int width = 2 * kMargin + 3 * kPanel + 2 * kGap;
  const int height = kMargin + kLabel + kPanel + kLegend + kMargin;
  Image img(width, height, kBackground);
  const int panel_top = kMargin + kLabel;

  std::printf("Orientation map: p = (0.5 + X step, 0.5 + Y step), q = (12, 12), r = (24, 24), %dx%d cells\n",
              OrientationMap::size, OrientationMap::size);
  std::printf("%-10s %-7s %s\n", "kernel", "step", "cells wrong versus exact");
  int filtered_wrong = 0;
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const int x0 = kMargin + static_cast<int>(i) * (kPanel + kGap);
    draw_text(img, x0, kMargin, panels[i].label, kInk);
    const int wrong = draw_panel(img, x0, panel_top, panels[i].map, *panels[i].exact);
    const std::string name = panels[i].label.substr(0, panels[i].label.find(' '));
    const std::string step = panels[i].label.substr(panels[i].label.find(' ') + 1);
    std::printf("%-10s %-7s %d of %d\n", name.c_str(), step.c_str(), wrong, OrientationMap::size * OrientationMap::size);
    if (name == "filtered") filtered_wrong = wrong;
  }

  // Legend: the three signs, right and wrong.
  int lx = kMargin;
  const int ly = panel_top + kPanel + 8;
  const std::array<std::pair<Sign, const char*>, 3> signs = {
      {{Sign::positive, "positive"}, {Sign::zero, "zero"}, {Sign::negative, "negative"}}};
  for (const auto& [s, name] : signs) {
    img.fill(lx, ly, 14, 14, colour(s, false));
    lx = draw_text(img, lx + 20, ly, name, kInk) + 24;
  }
  lx += 24;
  for (const auto& [s, name] : signs) {
    (void)name;
    img.fill(lx, ly, 14, 14, colour(s, true));
    lx += 18;
  }
  draw_text(img, lx + 6, ly, "wrong versus exact", kInk);

  if (!img.write_png(out)) {
    std::fprintf(stderr, "could not write %s\n", out.c_str());
    return 2;
  }
  std::printf("wrote %s (%dx%d pixels)\n", out.c_str(), img.width(), img.height());
  return filtered_wrong == 0 ? 0 : 1;
}
