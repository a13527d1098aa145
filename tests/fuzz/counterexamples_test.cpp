// Replays the minimal counterexamples kept in tests/fuzz/data/counterexamples.jsonl (written
// by `sightline fuzz --out`, minimal.jsonl): bit for bit, each inexact kernel still gives the
// recorded wrong answer, and every exact kernel gives the exact one.
#include <gtest/gtest.h>

#include <fstream>

#include <sightline/fuzz/engine/eval.hpp>

namespace sightline {
namespace {

using nlohmann::json;

std::vector<json> load() {
  std::ifstream f(SIGHTLINE_COUNTEREXAMPLES);
  std::vector<json> v;
  std::string line;
  while (std::getline(f, line))
    if (!line.empty()) v.push_back(json::parse(line));
  return v;
}

json answer(json request, const std::string& kernel) {
  request["kernel"] = kernel;
  json a = eval_line(request.dump());
  a.erase("kernel");
  a.erase("ok");
  a.erase("inexact_input");
  a.erase("params");
  if (a.contains("error")) return json{{"error", a["error"]["code"]}};
  return a;
}

TEST(Counterexamples, ReplayBitForBit) {
  const auto all = load();
  ASSERT_GE(all.size(), 20u);
  for (const auto& c : all) {
    const std::string kernel = c["kernel"];
    EXPECT_EQ(answer(c["input"], kernel), c["outcome"]) << c.dump();
    EXPECT_NE(c["outcome"], c["exact_outcome"]) << c.dump();
    for (const char* exact : {"exact", "filtered", "cgal-epeck", "cgal-epick"})
      EXPECT_EQ(answer(c["input"], exact), c["exact_outcome"]) << exact << " on " << c.dump();
  }
}

}  // namespace
}  // namespace sightline
