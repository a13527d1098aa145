// Text tables of campaign results: the rate of each tag per kernel and input family, with
// 95 % intervals.
#pragma once

#include <ostream>

#include <sightline/fuzz/engine/campaign.hpp>

namespace sightline {

void print_rate_table(std::ostream& out, const CampaignResult& r);
std::string percent(double rate);  // "1.23%"

// A progress bar on standard error, drawn only when it is a terminal.
class ProgressBar {
 public:
  explicit ProgressBar(std::string label);
  void update(std::uint64_t done, std::uint64_t total);
  void finish();

 private:
  std::string label_;
  bool tty_;
  bool drawn_ = false;
};

}  // namespace sightline
