// sightline::fuzz::check: a differential campaign against your own implementation of an op,
// inside a unit test and without processes (docs/subjects.md). The callable receives each
// case's eval request (the op's arguments, coordinates as hex-float strings) and returns
// its answer ({"ok": true, <the op's result keys>} or {"ok": false, "error": {"code": ...}});
// the op's own judge compares it with the exact answer.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <sightline/fuzz/engine/campaign.hpp>

namespace sightline::fuzz {

struct CheckOptions {
  std::uint64_t cases = 100000;
  std::uint64_t seed = 1;
  std::vector<std::string> families;  // the op's input families; empty: all
  bool shrink = true;
  std::size_t keep = 10;  // failure records kept per tag
  std::string name = "subject";
};

struct Counterexample {
  std::string tag;
  nlohmann::json request;  // what the callable was given
  nlohmann::json answer;   // what it answered (null when it threw)
  nlohmann::json exact;    // the exact answer
  std::string detail;      // the exception's message, when it threw
};

struct CheckResult {
  std::uint64_t cases = 0, failing = 0;
  std::map<std::string, std::uint64_t> tags;  // the tags seen, with their counts
  std::vector<Counterexample> minimal;        // one per tag, shrunk unless options.shrink is false
  CampaignResult campaign;                    // everything, as `sightline fuzz` would write it
  bool passed() const { return failing == 0; }
};

using Implementation = std::function<nlohmann::json(const nlohmann::json& request)>;

// Throws Error(unknown_op) for an op that does not exist and Error(bad_argument) for an
// unknown family or a zero case count.
CheckResult check(const std::string& op, const Implementation& implementation, const CheckOptions& options = {});

}  // namespace sightline::fuzz
