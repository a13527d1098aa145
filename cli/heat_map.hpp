// The picture the report opens with: the rate of failing cases (any tag, all input
// families) of every op under every kernel, as an inline SVG heat map with a legend.
#pragma once

#include <string>
#include <vector>

#include <sightline/fuzz/engine/campaign.hpp>

namespace sightline {

// One row per result (an op), one column per kernel named by any of them, in order of first
// appearance. Each cell is labelled with its rate; 0 (no failing case) and "not run" (no
// case, or the kernel was not measured for that op) have their own colours and labels.
// Every cell carries data-op, data-kernel, data-cases and data-failing attributes.
std::string failure_heat_map(const std::vector<const CampaignResult*>& results);

}  // namespace sightline
