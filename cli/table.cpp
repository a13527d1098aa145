#include "table.hpp"

#include <unistd.h>

#include <cstdio>
#include <iomanip>
#include <iostream>
#include <sstream>

#include <sightline/fuzz/engine/stats.hpp>

namespace sightline {

std::string percent(double rate) {
  char b[32];
  if (rate == 0) std::snprintf(b, sizeof b, "0%%");
  else if (rate < 0.0001) std::snprintf(b, sizeof b, "%.2g%%", rate * 100);
  else std::snprintf(b, sizeof b, "%.3g%%", rate * 100);
  return b;
}

void print_rate_table(std::ostream& out, const CampaignResult& r) {
  std::string shards;  // "2/4" for one shard, "0,1,3/4" for merged ones
  for (unsigned s : r.shards_included) {
    if (!shards.empty()) shards += ',';
    shards += std::to_string(s);
  }
  out << "op " << r.op << ": " << r.cases_run << " cases (seed " << r.seed << ", shard" << (r.shards_included.size() > 1 ? "s " : " ")
      << shards << "/" << r.shards << ", "
      << std::fixed << std::setprecision(2) << r.seconds << " s)" << (r.interrupted ? " [interrupted]" : "") << "\n";
  out << "rate of each failure tag, with its 95% interval\n";
  out << std::left << std::setw(12) << "kernel" << std::setw(17) << "family" << std::right << std::setw(10) << "cases";
  for (const auto& t : r.tag_names) out << "  " << std::left << std::setw(28) << t;
  out << std::right << "\n";
  for (std::size_t k = 0; k < r.kernel_names.size(); ++k)
    for (std::size_t f = 0; f < r.family_names.size(); ++f) {
      const auto& c = r.counts[k][f];
      if (c.cases == 0) continue;
      out << std::left << std::setw(12) << r.kernel_names[k] << std::setw(17) << r.family_names[f] << std::right << std::setw(10)
          << c.cases;
      for (std::size_t t = 0; t < r.tag_names.size(); ++t) {
        const Interval iv = wilson95(c.tags[t], c.cases);
        std::ostringstream cell;
        cell << percent(iv.rate) << " [" << percent(iv.low) << ", " << percent(iv.high) << "]";
        out << "  " << std::left << std::setw(28) << cell.str();
      }
      out << std::right << "\n";
    }
}

ProgressBar::ProgressBar(std::string label) : label_(std::move(label)), tty_(isatty(STDERR_FILENO) != 0) {}

void ProgressBar::update(std::uint64_t done, std::uint64_t total) {
  if (!tty_ || total == 0) return;
  const double f = static_cast<double>(done) / static_cast<double>(total);
  const int width = 30, filled = static_cast<int>(f * width);
  std::fprintf(stderr, "\r%-24s [%s%s] %5.1f%%", label_.substr(0, 24).c_str(), std::string(filled, '#').c_str(),
               std::string(width - filled, '.').c_str(), 100 * f);
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressBar::finish() {
  if (tty_ && drawn_) std::fprintf(stderr, "\r%*s\r", 70, "");
  drawn_ = false;
}

}  // namespace sightline
