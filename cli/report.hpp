// `sightline report`: runs every registered op across the kernels within a time budget and
// writes a self-contained HTML page (inline SVG, PNG as data: URIs) plus a summary table.
#pragma once

#include <cstdint>
#include <string>

namespace sightline {

struct ReportOptions {
  double budget_seconds = 60;
  std::string out = "sightline-report";
  unsigned jobs = 0;  // 0: all cores
  std::uint64_t seed = 1;
  std::string command_line;  // shown on the page
  std::string markdown;      // if set, also write the failure-mode catalogue (docs/failure-modes.md) here
  // The peer subjects to measure in the Libraries section: a file of `name|op,op|program`
  // lines (the build writes build/peers/peers.txt); empty or absent: no Libraries campaigns.
  std::string peers_manifest = default_peers_manifest();
  static std::string default_peers_manifest();
};

int run_report(const ReportOptions& options);

}  // namespace sightline
