// The strict reader of an eval request (docs/eval.md, "Requests"). Every op fetches its
// arguments through it: inputs (geometry: points, polygons, scenes) and parameters (options
// with defaults: method, inside, heuristic, ...). It records which keys were read and the
// value each parameter had, defaults included, so that
//   - a key that no op read (a misspelling such as "kernal" or "methd") is an error naming
//     it (finish()), and
//   - every ok answer echoes the parameters it used (params()).
// A nested object (a plane, a bump, a frustum) is read by a child reader with the same
// rules; its keys are named with their path ("bump.epsilon").
#pragma once

#include <deque>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace sightline::io {

// The directories whose files a request may open ({"mesh": PATH}); see allowed().
struct FileAccess {
  std::vector<std::filesystem::path> allowed;  // empty: the current directory
  bool unrestricted = false;                    // files named on the command line, tests
  // Throws Error(bad_argument) naming `what` when `path` (after resolving "..", symlinks and
  // relative paths against the current directory) is not inside an allowed directory. The
  // message does not say whether the file exists.
  void check(const std::string& path, std::string_view what) const;
};

class Args {
 public:
  // `object` must outlive the reader. Throws Error(bad_argument) unless it is an object.
  Args(const nlohmann::json& object, std::string path = {}, const FileAccess* files = nullptr);
  Args(const Args&) = delete;
  Args& operator=(const Args&) = delete;

  // True when the key is present (and not null); does not count as reading it.
  bool has(std::string_view key) const;

  // A required input (not echoed): Error(bad_argument, "KEY: missing argument") when absent.
  const nlohmann::json& input(std::string_view key);
  // An optional input: nullptr when absent or null.
  const nlohmann::json* optional_input(std::string_view key);

  // A required parameter, echoed as given.
  const nlohmann::json& param(std::string_view key);
  // A parameter with a default; the value used is echoed.
  nlohmann::json param(std::string_view key, const nlohmann::json& fallback);
  // A string parameter that must be one of `choices` (Error(bad_argument) naming them).
  std::string choice(std::string_view key, std::string_view fallback, std::initializer_list<std::string_view> choices);
  bool flag(std::string_view key, bool fallback);
  // An integer parameter in [lo, hi] (Error(bad_argument) outside, limit_exceeded above hi
  // when `hi_is_limit`).
  long long integer(std::string_view key, long long fallback, long long lo, long long hi, bool hi_is_limit = false);

  // Marks a key as read without echoing it (e.g. "op", or a key read by another reader).
  void consume(std::string_view key);
  // Overrides what params() reports for a key (a derived default, say).
  void echo(std::string_view key, nlohmann::json value);

  // A nested object, read by a child reader (Error(bad_argument) unless an object).
  // Its parameters are echoed under `key` in params().
  Args& object(std::string_view key);

  // Throws Error(bad_argument) naming the first key, here or in a child, that was never
  // read, with the keys this reader knows of.
  void finish() const;

  // The parameters used, defaults included ({} when none).
  nlohmann::json params() const;

  // The full name of a key, with the path of this reader ("bump.epsilon").
  std::string name(std::string_view key) const;
  const FileAccess& files() const;

 private:
  void mark(std::string_view key);
  const nlohmann::json& object_;
  std::string path_;
  const FileAccess* files_;
  std::vector<std::string> read_;
  nlohmann::json used_ = nlohmann::json::object();
  std::deque<std::pair<std::string, Args>> children_;
};

// Parses a request line, rejecting duplicate keys in any object: Error(bad_argument)
// naming the key. Other parse failures are json::parse_error (invalid_json).
nlohmann::json parse_strict(std::string_view line);

}  // namespace sightline::io
