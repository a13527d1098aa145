#include <sightline/fuzz/engine/request.hpp>

#include <algorithm>
#include <optional>
#include <set>
#include <system_error>

#include <sightline/predicates/error.hpp>

using nlohmann::json;

namespace sightline::io {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void bad(const std::string& what, const std::string& why) { throw Error(ErrorCode::bad_argument, what + ": " + why); }

// `p` is `dir` or inside it (both absolute and normalized).
bool inside(const fs::path& p, const fs::path& dir) {
  auto d = dir.begin(), q = p.begin();
  for (; d != dir.end(); ++d, ++q) {
    if (d->empty()) continue;  // a trailing separator
    if (q == p.end() || *q != *d) return false;
  }
  return true;
}

fs::path resolved(const fs::path& p) {
  std::error_code ec;
  fs::path r = fs::weakly_canonical(fs::absolute(p, ec), ec);
  if (ec) return {};
  return r.lexically_normal();
}

}  // namespace

void FileAccess::check(const std::string& path, std::string_view what) const {
  if (unrestricted) return;
  const fs::path file = resolved(path);
  std::vector<fs::path> dirs = allowed;
  if (dirs.empty()) dirs.push_back(fs::current_path());
  for (const auto& d : dirs) {
    const fs::path dir = resolved(d);
    if (!file.empty() && !dir.empty() && inside(file, dir)) return;
  }
  bad(std::string(what), "\"" + path +
                             "\" is not inside a directory eval may read (the current directory, or one given with "
                             "sightline eval --allow-files DIR)");
}

Args::Args(const json& object, std::string path, const FileAccess* files) : object_(object), path_(std::move(path)), files_(files) {
  if (!object_.is_object()) bad(path_.empty() ? "request" : path_, std::string("expected an object, got ") + object_.type_name());
}

std::string Args::name(std::string_view key) const { return path_.empty() ? std::string(key) : path_ + "." + std::string(key); }

const FileAccess& Args::files() const {
  static const FileAccess current_directory;
  return files_ ? *files_ : current_directory;
}

void Args::mark(std::string_view key) {
  if (std::find(read_.begin(), read_.end(), key) == read_.end()) read_.emplace_back(key);
}

void Args::consume(std::string_view key) { mark(key); }

bool Args::has(std::string_view key) const {
  const auto it = object_.find(key);
  return it != object_.end() && !it->is_null();
}

const json& Args::input(std::string_view key) {
  mark(key);
  const auto it = object_.find(key);
  if (it == object_.end()) bad(name(key), "missing argument");
  return *it;
}

const json* Args::optional_input(std::string_view key) {
  mark(key);
  const auto it = object_.find(key);
  if (it == object_.end() || it->is_null()) return nullptr;
  return &*it;
}

const json& Args::param(std::string_view key) {
  const json& v = input(key);
  used_[std::string(key)] = v;
  return v;
}

json Args::param(std::string_view key, const json& fallback) {
  const json* v = optional_input(key);
  json r = v ? *v : fallback;
  used_[std::string(key)] = r;
  return r;
}

std::string Args::choice(std::string_view key, std::string_view fallback, std::initializer_list<std::string_view> choices) {
  const json v = param(key, std::string(fallback));
  std::string list;
  for (auto c : choices) list += (list.empty() ? "" : ", ") + std::string(c);
  if (!v.is_string()) bad(name(key), "expected one of " + list);
  const std::string s = v.get<std::string>();
  if (std::find(choices.begin(), choices.end(), s) == choices.end()) bad(name(key), "\"" + s + "\" is not one of " + list);
  return s;
}

bool Args::flag(std::string_view key, bool fallback) {
  const json v = param(key, fallback);
  if (!v.is_boolean()) bad(name(key), "expected true or false");
  return v.get<bool>();
}

long long Args::integer(std::string_view key, long long fallback, long long lo, long long hi, bool hi_is_limit) {
  const json v = param(key, fallback);
  const std::string range = "an integer in " + std::to_string(lo) + ".." + std::to_string(hi);
  if (v.is_number_unsigned()) {
    if (v.get<unsigned long long>() > static_cast<unsigned long long>(hi)) {
      if (hi_is_limit) throw Error(ErrorCode::limit_exceeded, name(key) + ": at most " + std::to_string(hi));
      bad(name(key), "expected " + range);
    }
    return static_cast<long long>(v.get<unsigned long long>());
  }
  if (!v.is_number_integer()) bad(name(key), "expected " + range);
  const long long x = v.get<long long>();
  if (x < lo) bad(name(key), "expected " + range);
  if (x > hi) {
    if (hi_is_limit) throw Error(ErrorCode::limit_exceeded, name(key) + ": at most " + std::to_string(hi));
    bad(name(key), "expected " + range);
  }
  return x;
}

void Args::echo(std::string_view key, json value) { used_[std::string(key)] = std::move(value); }

Args& Args::object(std::string_view key) {
  for (auto& [k, child] : children_)
    if (k == key) return child;
  const json& v = input(key);
  if (!v.is_object()) bad(name(key), std::string("expected an object, got ") + v.type_name());
  children_.emplace_back(std::piecewise_construct, std::forward_as_tuple(key), std::forward_as_tuple(v, name(key), files_));
  return children_.back().second;
}

void Args::finish() const {
  for (const auto& [key, value] : object_.items()) {
    (void)value;
    if (std::find(read_.begin(), read_.end(), key) != read_.end()) continue;
    std::string known;
    for (const auto& k : read_) known += (known.empty() ? "" : ", ") + k;
    bad(name(key), "unknown key" + (known.empty() ? std::string() : " (this op reads " + known + ")"));
  }
  for (const auto& [key, child] : children_) {
    (void)key;
    child.finish();
  }
}

json Args::params() const {
  json p = used_;
  for (const auto& [key, child] : children_) {
    json c = child.params();
    if (!c.empty()) p[key] = std::move(c);
  }
  return p;
}

json parse_strict(std::string_view line) {
  std::vector<std::set<std::string>> keys;
  std::optional<std::string> duplicate;
  json::parser_callback_t cb = [&](int, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start: keys.emplace_back(); break;
      case json::parse_event_t::object_end:
        if (!keys.empty()) keys.pop_back();
        break;
      case json::parse_event_t::key:
        if (!keys.empty() && parsed.is_string() && !keys.back().insert(parsed.get<std::string>()).second && !duplicate)
          duplicate = parsed.get<std::string>();
        break;
      default: break;
    }
    return true;
  };
  json r = json::parse(line, cb);
  if (duplicate) bad(*duplicate, "duplicate key (a key may appear once in an object)");
  return r;
}

}  // namespace sightline::io
