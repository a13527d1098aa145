// Picture boxes and a uniform grid of them: the candidate filter of render's exact
// visible regions and hidden lines (cli/visible_regions.cpp, cli/hidden_lines.cpp). A box
// is doubles that contain the exact values; it only narrows which exact tests are made.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include <gmpxx.h>

namespace sightline::screen {

// A box that contains the exact one: mpq's get_d rounds towards zero, one step outwards
// more bounds it.
struct Box {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  void add(const mpq_class& x, const mpq_class& y) {
    const double dx = x.get_d(), dy = y.get_d();
    x0 = std::min(x0, std::nextafter(dx, -HUGE_VAL)), x1 = std::max(x1, std::nextafter(dx, HUGE_VAL));
    y0 = std::min(y0, std::nextafter(dy, -HUGE_VAL)), y1 = std::max(y1, std::nextafter(dy, HUGE_VAL));
  }
  void add(const Box& b) { x0 = std::min(x0, b.x0), y0 = std::min(y0, b.y0), x1 = std::max(x1, b.x1), y1 = std::max(y1, b.y1); }
  bool meets(const Box& b) const { return x0 <= b.x1 && b.x0 <= x1 && y0 <= b.y1 && b.y0 <= y1; }
  bool empty() const { return !(x0 <= x1); }
};

// Items by the grid cells their boxes meet.
class Grid {
 public:
  Grid(const Box& all, std::size_t items) : all_(all) {
    const std::size_t side = std::max<std::size_t>(1, std::min<std::size_t>(2048, static_cast<std::size_t>(std::sqrt(double(items)))));
    n_ = side;
    const double w = std::max(all.x1 - all.x0, all.y1 - all.y0);
    cell_ = w > 0 ? w / double(side) : 1;
    cells_.resize(n_ * n_);
  }
  void insert(std::size_t id, const Box& b) {
    if (id >= boxes_.size()) boxes_.resize(id + 1), stamp_.resize(id + 1, 0);
    boxes_[id] = b;
    for_cells(b, [&](std::vector<std::size_t>& c) { c.push_back(id); });
  }
  // The items whose boxes meet b, each once.
  std::vector<std::size_t> query(const Box& b) {
    ++now_;
    std::vector<std::size_t> out;
    for_cells(b, [&](std::vector<std::size_t>& c) {
      for (std::size_t id : c)
        if (stamp_[id] != now_ && boxes_[id].meets(b)) stamp_[id] = now_, out.push_back(id);
    });
    std::sort(out.begin(), out.end());
    return out;
  }

 private:
  std::size_t index(double v, double lo) const {
    const double c = std::floor((v - lo) / cell_);
    return c <= 0 ? 0 : c >= double(n_ - 1) ? n_ - 1 : static_cast<std::size_t>(c);
  }
  template <class F>
  void for_cells(const Box& b, F f) {
    for (std::size_t i = index(b.x0, all_.x0); i <= index(b.x1, all_.x0); ++i)
      for (std::size_t j = index(b.y0, all_.y0); j <= index(b.y1, all_.y0); ++j) f(cells_[i * n_ + j]);
  }
  Box all_;
  std::size_t n_ = 1;
  double cell_ = 1;
  std::vector<std::vector<std::size_t>> cells_;
  std::vector<Box> boxes_;
  std::vector<unsigned> stamp_;
  unsigned now_ = 0;
};

}  // namespace sightline::screen
