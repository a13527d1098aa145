// Mesh files through CGAL's polygon-soup reader (OFF, OBJ, STL, PLY). The only
// translation unit of the engine that includes CGAL's IO headers.
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Simple_cartesian.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include <sightline/fuzz/engine/scene_io.hpp>
#include <sightline/predicates/error.hpp>

namespace sightline::io {

PolygonSoup read_polygon_soup_file(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw Error(ErrorCode::io_error, "mesh \"" + path + "\": no such file");
  const std::string ext = fs::path(path).extension().string();
  std::string lower;
  for (char c : ext) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower != ".off" && lower != ".obj" && lower != ".stl" && lower != ".ply")
    throw Error(ErrorCode::io_error, "mesh \"" + path + "\": unknown format \"" + ext + "\" (OFF, OBJ, STL or PLY)");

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
      throw Error(ErrorCode::bad_argument, "mesh \"" + path + "\": face " + std::to_string(f) + " has fewer than three vertices");
    for (std::size_t i : faces[f])
      if (i >= points.size())
        throw Error(ErrorCode::bad_argument, "mesh \"" + path + "\": face " + std::to_string(f) + " refers to vertex " +
                                                 std::to_string(i) + " of " + std::to_string(points.size()));
  }
  soup.faces = std::move(faces);
  return soup;
}

}  // namespace sightline::io
