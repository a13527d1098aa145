// Mesh files through CGAL's polygon-soup reader (OFF, OBJ, STL, PLY). The only
// translation unit of the engine that includes CGAL's IO headers.
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Simple_cartesian.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <filesystem>
#include <sstream>

#include <sightline/fuzz/engine/scene_io.hpp>
#include <sightline/predicates/error.hpp>

namespace sightline::io {

namespace {

// The text formats checked before CGAL reads them, only to say what is wrong and where:
// a file that passes still goes to CGAL's reader, which alone builds the soup.
std::vector<std::string> tokens(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line.substr(0, line.find('#')));
  for (std::string t; in >> t;) out.push_back(t);
  return out;
}

bool is_number(const std::string& t) {
  char* end = nullptr;
  std::strtod(t.c_str(), &end);
  return !t.empty() && end == t.c_str() + t.size();
}

bool is_integer(const std::string& t, long long& v) {
  char* end = nullptr;
  errno = 0;
  v = std::strtoll(t.c_str(), &end, 10);
  return !t.empty() && errno == 0 && end == t.c_str() + t.size();
}

// A malformed file is io_error; a face with fewer than three vertices is wrong_arity in
// every format, as a polygon with fewer than three points is in a JSON scene.
[[noreturn]] void fail_at(const std::string& path, std::size_t line, const std::string& what, ErrorCode code = ErrorCode::io_error) {
  throw Error(code, "mesh \"" + path + "\": line " + std::to_string(line) + ": " + what);
}

// Plain ASCII OFF ("OFF", counts, vertices, faces), read as CGAL's scanner reads it: one
// vertex or face a line (what follows its coordinates or indices, colours, is skipped),
// the header's tokens by themselves. Other OFF variants (COFF, NOFF, 4OFF, binary) are
// left to CGAL.
class OffTokens {
 public:
  explicit OffTokens(const std::string& path) : in_(path) {}
  bool next(std::string& t) {
    while (pos_ >= line_tokens_.size()) {
      std::string line;
      if (!std::getline(in_, line)) return false;
      ++line_;
      line_tokens_ = tokens(line);
      pos_ = 0;
    }
    t = line_tokens_[pos_++];
    return true;
  }
  bool next_on_line(std::string& t) {
    if (pos_ >= line_tokens_.size()) return false;
    t = line_tokens_[pos_++];
    return true;
  }
  void skip_line() { pos_ = line_tokens_.size(); }
  std::size_t line() const { return line_; }

 private:
  std::ifstream in_;
  std::vector<std::string> line_tokens_;
  std::size_t pos_ = 0, line_ = 0;
};

void check_off(const std::string& path) {
  OffTokens in(path);
  std::string t;
  if (!in.next(t) || t != "OFF") return;
  long long nv = 0, nf = 0, ne = 0;
  auto count = [&](long long& v, const char* what) {
    if (!in.next(t)) fail_at(path, in.line(), std::string("the file ends before the number of ") + what);
    if (!is_integer(t, v) || v < 0) fail_at(path, in.line(), std::string("expected the number of ") + what + ", got \"" + t + "\"");
  };
  count(nv, "vertices");
  count(nf, "faces");
  count(ne, "edges");
  in.skip_line();
  for (long long v = 0; v < nv; ++v) {
    for (int c = 0; c < 3; ++c) {
      if (c == 0 && !in.next(t))
        fail_at(path, in.line(), "the file ends after " + std::to_string(v) + " of its " + std::to_string(nv) + " vertices");
      if (c > 0 && !in.next_on_line(t))
        fail_at(path, in.line(), "vertex " + std::to_string(v) + ": expected 3 coordinates, got " + std::to_string(c));
      if (!is_number(t)) fail_at(path, in.line(), "vertex " + std::to_string(v) + ": coordinate \"" + t + "\" is not a number (expected 3 coordinates)");
    }
    in.skip_line();
  }
  for (long long f = 0; f < nf; ++f) {
    if (!in.next(t)) fail_at(path, in.line(), "the file ends after " + std::to_string(f) + " of its " + std::to_string(nf) + " faces");
    long long k = 0;
    if (!is_integer(t, k) || k < 0) fail_at(path, in.line(), "face " + std::to_string(f) + ": expected its vertex count, got \"" + t + "\"");
    if (k < 3) fail_at(path, in.line(), "face " + std::to_string(f) + " has " + std::to_string(k) + " vertices (at least 3)", ErrorCode::wrong_arity);
    for (long long i = 0; i < k; ++i) {
      long long idx = 0;
      if (!in.next_on_line(t))
        fail_at(path, in.line(), "face " + std::to_string(f) + ": expected " + std::to_string(k) + " vertex indices, got " + std::to_string(i));
      if (!is_integer(t, idx)) fail_at(path, in.line(), "face " + std::to_string(f) + ": index \"" + t + "\" is not a whole number");
      if (idx < 0 || idx >= nv)
        fail_at(path, in.line(), "face index " + t + " out of range (" + std::to_string(nv) + " vertices, indexed from 0)");
    }
    in.skip_line();
  }
}

}  // namespace

// OBJ: "v x y z" and "f i j k ..." lines (i, i/t, i//n, i/t/n; negative: relative).
void check_obj_text(const std::string& path) {
  std::size_t total = 0;
  {
    std::ifstream in(path);
    for (std::string line; std::getline(in, line);) {
      const auto t = tokens(line);
      if (!t.empty() && t[0] == "v") ++total;
    }
  }
  std::ifstream in(path);
  std::size_t no = 0, seen = 0;
  for (std::string line; std::getline(in, line);) {
    ++no;
    const auto t = tokens(line);
    if (t.empty()) continue;
    if (t[0] == "v") {
      ++seen;
      if (t.size() < 4) fail_at(path, no, "expected 3 coordinates, got " + std::to_string(t.size() - 1));
      for (int c = 1; c <= 3; ++c) {
        if (!is_number(t[c])) fail_at(path, no, "coordinate \"" + t[c] + "\" is not a number");
        // CGAL's reader refuses nan and inf without saying why, and 1e999 overflows.
        if (!std::isfinite(std::strtod(t[c].c_str(), nullptr)))
          fail_at(path, no, "coordinate \"" + t[c] + "\" is not finite", ErrorCode::non_finite);
      }
    } else if (t[0] == "f") {
      if (t.size() < 4) fail_at(path, no, "a face needs at least 3 vertices, got " + std::to_string(t.size() - 1), ErrorCode::wrong_arity);
      for (std::size_t i = 1; i < t.size(); ++i) {
        const std::string head = t[i].substr(0, t[i].find('/'));
        long long idx = 0;
        if (!is_integer(head, idx)) fail_at(path, no, "face vertex \"" + t[i] + "\" is not a vertex index");
        if (idx == 0) fail_at(path, no, "face index 0 (OBJ indices start at 1)");
        if (idx > 0 && static_cast<std::size_t>(idx) > total)
          fail_at(path, no, "face index " + head + " out of range (" + std::to_string(total) + " vertices)");
        if (idx < 0 && static_cast<std::size_t>(-idx) > seen)
          fail_at(path, no, "face index " + head + " out of range (" + std::to_string(seen) + " vertices before this line)");
      }
    }
  }
}

PolygonSoup read_polygon_soup_file(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw Error(ErrorCode::io_error, "mesh \"" + path + "\": is a directory, not a mesh file");
  if (!fs::exists(path, ec)) throw Error(ErrorCode::io_error, "mesh \"" + path + "\": no such file");
  if (!fs::is_regular_file(path, ec)) throw Error(ErrorCode::io_error, "mesh \"" + path + "\": not a regular file");
  if (!std::ifstream(path)) throw Error(ErrorCode::io_error, "mesh \"" + path + "\": cannot be opened for reading");
  const std::string ext = fs::path(path).extension().string();
  std::string lower;
  for (char c : ext) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower != ".off" && lower != ".obj" && lower != ".stl" && lower != ".ply")
    throw Error(ErrorCode::io_error, "mesh \"" + path + "\": unknown format \"" + ext + "\" (OFF, OBJ, STL or PLY)");

  if (lower == ".off") check_off(path);
  if (lower == ".obj") check_obj_text(path);

  using Point = CGAL::Simple_cartesian<double>::Point_3;
  std::vector<Point> points;
  std::vector<std::vector<std::size_t>> faces;
  // CGAL's readers report problems on std::cerr; keep them out of our output.
  std::ostringstream sink;
  auto* old = std::cerr.rdbuf(sink.rdbuf());
  bool ok = false;
  try {
    ok = CGAL::IO::read_polygon_soup(path, points, faces, CGAL::parameters::verbose(false));
  } catch (const std::exception& e) {
    std::cerr.rdbuf(old);
    throw Error(ErrorCode::io_error, "mesh \"" + path + "\": " + e.what());
  }
  std::cerr.rdbuf(old);
  if (!ok) throw Error(ErrorCode::io_error, "mesh \"" + path + "\": CGAL could not parse it as " + ext.substr(1));
  if (faces.empty()) throw Error(ErrorCode::degenerate, "mesh \"" + path + "\": it has no faces");

  PolygonSoup soup;
  soup.points.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Point& p = points[i];
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
      throw Error(ErrorCode::non_finite, "mesh \"" + path + "\": vertex " + std::to_string(i) + " is not finite");
    soup.points.push_back({p.x(), p.y(), p.z()});
  }
  for (std::size_t f = 0; f < faces.size(); ++f) {
    if (faces[f].size() < 3)
      throw Error(ErrorCode::wrong_arity, "mesh \"" + path + "\": face " + std::to_string(f) + " has fewer than three vertices (" +
                                                std::to_string(faces[f].size()) + ")");
    for (std::size_t i : faces[f])
      if (i >= points.size())
        throw Error(ErrorCode::bad_argument, "mesh \"" + path + "\": face " + std::to_string(f) + " refers to vertex " +
                                                 std::to_string(i) + " of " + std::to_string(points.size()));
  }
  soup.faces = std::move(faces);
  return soup;
}

}  // namespace sightline::io
