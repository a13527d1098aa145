// What every peer subject (docs/peers.md) shares: reading eval requests (coordinates as
// hex-float strings or JSON numbers), answering one line per request, typed refusals, and
// the clip2d answer shape. A peer is a program around one library call; this header is the
// protocol of docs/subjects.md, nothing geometric.
#pragma once

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <iostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace peers {

using json = nlohmann::json;
using Point2 = std::array<double, 2>;
using Point3 = std::array<double, 3>;
using Ring = std::vector<Point2>;

// A request the peer cannot answer: answered as {"ok":false,"error":{"code","message"}}.
struct Refusal : std::runtime_error {
  std::string code;
  Refusal(std::string c, const std::string& message) : std::runtime_error(message), code(std::move(c)) {}
};

// An eval number: a JSON number or a hex-float (or decimal) string, read exactly by strtod.
inline double number(const json& x, std::string_view what) {
  if (x.is_number()) return x.get<double>();
  if (!x.is_string()) throw Refusal("bad_argument", std::string(what) + ": expected a number");
  const std::string& s = x.get_ref<const std::string&>();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !std::isfinite(v)) throw Refusal("bad_argument", std::string(what) + ": not a finite number: " + s);
  return v;
}

template <std::size_t D>
std::array<double, D> point(const json& p, std::string_view what) {
  if (!p.is_array() || p.size() != D) throw Refusal("wrong_arity", std::string(what) + ": expected " + std::to_string(D) + " coordinates");
  std::array<double, D> r{};
  for (std::size_t i = 0; i < D; ++i) r[i] = number(p[i], what);
  return r;
}

template <std::size_t D>
std::vector<std::array<double, D>> points(const json& request, const char* key, std::size_t min_count) {
  const auto it = request.find(key);
  if (it == request.end() || !it->is_array()) throw Refusal("bad_argument", std::string(key) + ": expected an array of points");
  if (it->size() < min_count) throw Refusal("wrong_arity", std::string(key) + ": expected at least " + std::to_string(min_count) + " points");
  std::vector<std::array<double, D>> r;
  for (const auto& p : *it) r.push_back(point<D>(p, key));
  return r;
}

// A coordinate as eval writes it bit-exactly: a hex-float string.
inline json hex(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

// The clip2d answer {"polygon": [...]} of the pieces a library returned, each ring open (no
// repeated closing vertex) and oriented like the subject. Sutherland-Hodgman answers one
// vertex list, joining the pieces of a concave subject by zero-width bridges; so does this:
// every piece after the first is entered from the first piece's first vertex and left back to
// it, which adds the pieces' signed areas and no area of its own. No attributes: a library
// does not interpolate them, and the judge checks attributes only when an answer has them.
inline json clip2d_answer(const std::vector<Ring>& rings) {
  std::vector<const Ring*> pieces;
  for (const auto& r : rings)
    if (!r.empty()) pieces.push_back(&r);
  json polygon = json::array();
  auto put = [&](const Point2& p) { polygon.push_back(json::array({hex(p[0]), hex(p[1])})); };
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    if (i > 0) put(pieces[0]->front());
    for (const auto& p : *pieces[i]) put(p);
    if (i > 0) put(pieces[i]->front());
  }
  return {{"ok", true}, {"polygon", polygon}};
}

// The subject polygon and the boundary of a clip2d request; attributes, `inside` and
// `cleanup` are read and not used (a library's Boolean operation is regularised: it keeps
// no zero-area pieces and interpolates nothing).
struct Clip2dRequest {
  Ring subject, boundary;
};
inline Clip2dRequest clip2d_request(const json& r) {
  const auto op = r.find("op");
  if (op == r.end() || *op != "clip2d") throw Refusal("unknown_op", "this peer answers clip2d only");
  for (const auto& [key, value] : r.items())
    if (key != "op" && key != "subject" && key != "boundary" && key != "attributes" && key != "inside" && key != "cleanup")
      throw Refusal("bad_argument", "unknown key \"" + key + "\"");
  return {points<2>(r, "subject", 3), points<2>(r, "boundary", 3)};
}

// argv: --version prints `version` and exits; no other arguments.
inline bool version_only(int argc, char** argv, const std::string& version) {
  if (argc == 2 && std::string_view(argv[1]) == "--version") {
    std::cout << version << "\n";
    return true;
  }
  if (argc > 1) {
    std::cerr << "usage: " << argv[0] << " [--version]   (answers eval request lines on stdin)\n";
    std::exit(2);
  }
  return false;
}

// The loop: one answer line per request line; a Refusal (or a library exception) is an
// {"ok":false} answer naming it; output is flushed when no more input is waiting.
inline int serve(const std::function<json(const json&)>& answer) {
  std::ios::sync_with_stdio(false);
  std::string line;
  while (std::getline(std::cin, line)) {
    json out;
    try {
      const json request = json::parse(line, nullptr, false);
      if (request.is_discarded() || !request.is_object()) throw Refusal("invalid_json", "the line is not a JSON object");
      out = answer(request);
    } catch (const Refusal& e) {
      out = {{"ok", false}, {"error", {{"code", e.code}, {"message", e.what()}}}};
    } catch (const std::exception& e) {  // the library threw: it has no answer
      out = {{"ok", false}, {"error", {{"code", "internal"}, {"message", std::string("library exception: ") + e.what()}}}};
    }
    std::cout << out.dump() << "\n";
    if (std::cin.rdbuf()->in_avail() <= 0) std::cout << std::flush;
  }
  std::cout << std::flush;
  return 0;
}

}  // namespace peers
