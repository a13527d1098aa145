// The eval protocol (docs/eval.md): one JSON request per line in, one JSON answer per line
// out. Never throws: every problem becomes {"ok": false, "error": {"code", "message"}}.
#pragma once

#include <iosfwd>
#include <string_view>

#include <nlohmann/json.hpp>

namespace sightline {

// Answers one request line.
nlohmann::json eval_line(std::string_view line);

// Answers every line of `in` on `out`, in order, flushing after each. Returns 0.
int eval_stream(std::istream& in, std::ostream& out);

}  // namespace sightline
