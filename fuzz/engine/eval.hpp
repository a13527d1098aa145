// The eval protocol (docs/eval.md): one JSON request per line in, one JSON answer per line
// out. Never throws: every problem becomes {"ok": false, "error": {"code", "message"}}.
#pragma once

#include <cstddef>
#include <iosfwd>
#include <string_view>

#include <nlohmann/json.hpp>

#include <sightline/fuzz/engine/request.hpp>

namespace sightline {

struct EvalOptions {
  // The directories whose files requests may open (empty: the current directory);
  // `sightline eval --allow-files DIR` adds to them.
  io::FileAccess files;
};

// The longest request line eval reads (bytes); longer lines are limit_exceeded.
inline constexpr std::size_t kMaxRequestBytes = std::size_t(64) << 20;

// Answers one request line.
nlohmann::json eval_line(std::string_view line, const EvalOptions& options = {});

// Answers every line of `in` on `out`, in order, flushing after each. Returns 0.
int eval_stream(std::istream& in, std::ostream& out, const EvalOptions& options = {});

}  // namespace sightline
