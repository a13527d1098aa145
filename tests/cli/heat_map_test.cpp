// The report's heat map: a cell per (op, kernel), labelled with its rate; no failing case,
// "not run" and "n/a" (the op does not take the kernel) drawn differently; a legend.
#include <gtest/gtest.h>

#include <regex>

#include "heat_map.hpp"

namespace sightline {
namespace {

CampaignResult result(const std::string& op, const std::vector<std::string>& kernels, const std::vector<std::pair<std::uint64_t, std::uint64_t>>& cells) {
  CampaignResult r;
  r.op = op;
  r.kernel_names = kernels;
  r.family_names = {"random"};
  r.tag_names = {"sign-flip"};
  for (const auto& [cases, failing] : cells) r.counts.push_back({TagCounts{cases, {failing}, failing}});
  return r;
}

// The cell of (op, kernel): its attributes, fill and label.
struct CellText {
  std::string cases, failing, fill, label;
};
CellText cell(const std::string& svg, const std::string& op, const std::string& kernel) {
  const std::regex re("<g data-op=\"" + op + "\" data-kernel=\"" + kernel +
                      "\" data-cases=\"([0-9]+)\" data-failing=\"([0-9]+)\"><title>[^<]*</title><rect [^>]*fill=\"([^\"]+)\"[^>]*/><text [^>]*>([^<]*)</text></g>");
  std::smatch m;
  if (!std::regex_search(svg, m, re)) return {};
  return {m[1], m[2], m[3], m[4]};
}

TEST(HeatMap, CellsCarryTheirRateAndTellZeroFromNotRunAndFromNotTaken) {
  // "a" measured double and filtered, with no failure in filtered; "b" measured double, and
  // filtered with no case (not run); "c" does not take filtered (not in its campaign).
  const CampaignResult a = result("a", {"double", "filtered"}, {{1000, 25}, {1000, 0}});
  const CampaignResult b = result("b", {"double", "filtered"}, {{400, 400}, {0, 0}});
  const CampaignResult c = result("c", {"double"}, {{10, 0}});
  const std::string svg = failure_heat_map({&a, &b, &c});
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);

  const CellText ad = cell(svg, "a", "double"), af = cell(svg, "a", "filtered"), bd = cell(svg, "b", "double"), bf = cell(svg, "b", "filtered");
  EXPECT_EQ(ad.label, "2.5%");
  EXPECT_EQ(ad.cases, "1000");
  EXPECT_EQ(ad.failing, "25");
  EXPECT_EQ(af.label, "0%");
  EXPECT_EQ(bd.label, "100%");
  EXPECT_EQ(bf.label, "not run");
  EXPECT_EQ(bf.cases, "0");
  // Three different colours: a rate, no failure, not run; and the worse rate is another colour.
  EXPECT_NE(af.fill, bf.fill);
  EXPECT_NE(ad.fill, af.fill);
  EXPECT_NE(ad.fill, bf.fill);
  EXPECT_NE(ad.fill, bd.fill);
  // An op's kernel outside its campaign is "n/a", with no case count to mistake for a run.
  EXPECT_EQ(cell(svg, "c", "filtered").label, "");
  EXPECT_NE(svg.find("<g data-op=\"c\" data-kernel=\"filtered\" data-unsupported=\"true\">"), std::string::npos);
  // The legend names the scale's ends and the three special cells.
  for (const char* needle : {"100%", "0.001% or less", "0: no case failed", "not run", "n/a: the op does not take the kernel", "failing cases"})
    EXPECT_NE(svg.find(needle), std::string::npos) << needle;
}

TEST(HeatMap, AKernelWithNoCasesIsNotRun) {
  const CampaignResult a = result("a", {"exact"}, {{0, 0}});
  EXPECT_EQ(cell(failure_heat_map({&a}), "a", "exact").label, "not run");
}

}  // namespace
}  // namespace sightline
