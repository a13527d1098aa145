// render --lines (hidden_lines.hpp): feature edges and the exact visibility of their pieces.
#include "hidden_lines.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <utility>

#include "box_grid.hpp"

namespace sightline {
namespace {

using Q3 = std::array<mpq_class, 3>;
using D3 = std::array<double, 3>;

Q3 exact(const D3& p) { return {mpq_class(p[0]), mpq_class(p[1]), mpq_class(p[2])}; }
Q3 sub(const Q3& a, const Q3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
mpq_class dot(const Q3& a, const Q3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Q3 cross(const Q3& a, const Q3& b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }

// One face, prepared: for each edge a plane through the eye (or along the view direction)
// o(p) = c . (p - q), and the face's own plane.
struct Prepared {
  std::vector<std::pair<Q3, Q3>> edge_planes;  // (c, q)
  Q3 normal, origin;
  int eye_side = 0;  // the sign of the eye (or of -forward) against the face's plane
  screen::Box box;
};

int sign(const mpq_class& x) { return sgn(x) > 0 ? 1 : sgn(x) < 0 ? -1 : 0; }

class Visibility {
 public:
  Visibility(const std::vector<LineFace>& faces, const LineView& v) : view_(v), eye_(exact(v.eye)), fwd_(exact(v.forward)) {
    right_ = exact(v.right), up_ = exact(v.up);
    screen::Box all;
    for (const auto& f : faces) {
      Prepared p;
      std::vector<Q3> pts;
      for (const auto& x : f.points) pts.push_back(exact(x));
      for (std::size_t i = 0; i < pts.size(); ++i) {
        const Q3 &a = pts[i], &b = pts[(i + 1) % pts.size()];
        if (v.ortho)
          p.edge_planes.push_back({cross(sub(b, a), fwd_), a});
        else
          p.edge_planes.push_back({cross(sub(a, eye_), sub(b, eye_)), eye_});
        add_to_box(p.box, a);
      }
      p.origin = pts[0];
      p.normal = {0, 0, 0};
      for (std::size_t i = 2; i < pts.size() && p.normal == Q3{0, 0, 0}; ++i) p.normal = cross(sub(pts[1], pts[0]), sub(pts[i], pts[0]));
      p.eye_side = v.ortho ? -sign(dot(p.normal, fwd_)) : sign(dot(p.normal, sub(eye_, p.origin)));
      all.add(p.box);
      faces_.push_back(std::move(p));
    }
    grid_.emplace(all.empty() ? screen::Box{0, 0, 1, 1} : all, faces_.size());
    for (std::size_t i = 0; i < faces_.size(); ++i) grid_->insert(i, faces_[i].box);
  }

  // The picture position of p (exact), added to a box.
  void add_to_box(screen::Box& b, const Q3& p) const {
    const Q3 d = sub(p, eye_);
    const mpq_class x = dot(d, right_), y = dot(d, up_);
    if (view_.ortho) return b.add(x, y);
    const mpq_class z = dot(d, fwd_);
    if (sgn(z) <= 0) {  // not in front of the eye (the render's framing rejects this): every face a candidate
      b.add(mpq_class(-1e300), mpq_class(-1e300)), b.add(mpq_class(1e300), mpq_class(1e300));
      return;
    }
    b.add(x / z, y / z);
  }

  // The face's sign of the eye side (0: seen edge-on).
  int eye_side(std::size_t f) const { return faces_[f].eye_side; }

  // The parameters t in (0, 1) where a + t (b - a) crosses an edge plane of a face whose box
  // meets the edge's box.
  std::vector<mpq_class> splits(const Q3& a, const Q3& b) {
    screen::Box eb;
    add_to_box(eb, a), add_to_box(eb, b);
    std::vector<mpq_class> ts;
    for (std::size_t f : grid_->query(eb))
      for (const auto& [c, q] : faces_[f].edge_planes) {
        const mpq_class oa = dot(c, sub(a, q)), ob = dot(c, sub(b, q));
        if (sign(oa) * sign(ob) < 0) ts.push_back(oa / (oa - ob));
      }
    std::sort(ts.begin(), ts.end());
    ts.erase(std::unique(ts.begin(), ts.end()), ts.end());
    return ts;
  }

  // Whether p is strictly covered by a face strictly in front of it.
  bool hidden(const Q3& p) {
    screen::Box pb;
    add_to_box(pb, p);
    for (std::size_t f : grid_->query(pb)) {
      const Prepared& face = faces_[f];
      if (face.eye_side == 0) continue;
      const int ps = sign(dot(face.normal, sub(p, face.origin)));
      if (ps == 0 || ps == face.eye_side) continue;  // on the plane, or on the eye's side: not in front of p
      int s = 0;
      bool inside = true;
      for (const auto& [c, q] : face.edge_planes) {
        const int e = sign(dot(c, sub(p, q)));
        if (e == 0 || (s != 0 && e != s)) {
          inside = false;
          break;
        }
        s = e;
      }
      if (inside) return true;
    }
    return false;
  }

 private:
  LineView view_;
  Q3 eye_, fwd_, right_, up_;
  std::vector<Prepared> faces_;
  std::optional<screen::Grid> grid_;
};

double angle_between(const D3& n, const D3& m) {
  const double ln = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]), lm = std::sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
  if (!(ln > 0 && lm > 0)) return 0;
  const double c = std::clamp((n[0] * m[0] + n[1] * m[1] + n[2] * m[2]) / (ln * lm), -1.0, 1.0);
  return std::acos(c) * 180 / 3.14159265358979323846;
}

D3 normal_of(const LineFace& f) {
  D3 n{0, 0, 0};
  const auto& p = f.points;
  for (std::size_t i = 0; i < p.size(); ++i) {  // Newell's normal (faces are planar)
    const auto &a = p[i], &b = p[(i + 1) % p.size()];
    n[0] += (a[1] - b[1]) * (a[2] + b[2]), n[1] += (a[2] - b[2]) * (a[0] + b[0]), n[2] += (a[0] - b[0]) * (a[1] + b[1]);
  }
  return n;
}

}  // namespace

HiddenLinesResult hidden_lines(const std::vector<LineFace>& faces, const LineView& view, const HiddenLinesOptions& options) {
  HiddenLinesResult result;
  Visibility vis(faces, view);
  // The faces of each undirected edge, in the order met.
  std::map<std::pair<std::size_t, std::size_t>, std::vector<std::size_t>> edge_faces;
  std::vector<std::pair<std::size_t, std::size_t>> order;
  std::map<std::size_t, D3> position;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const auto& v = faces[f].vertices;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::size_t a = v[i], b = v[(i + 1) % v.size()];
      if (a == b) continue;
      position[a] = faces[f].points[i], position[b] = faces[f].points[(i + 1) % v.size()];
      auto& list = edge_faces[{std::min(a, b), std::max(a, b)}];
      if (list.empty()) order.push_back({std::min(a, b), std::max(a, b)});
      list.push_back(f);
    }
  }
  for (const auto& key : order) {
    const auto& list = edge_faces[key];
    EdgeKind kind;
    if (list.size() != 2) {
      kind = EdgeKind::boundary;
    } else if (vis.eye_side(list[0]) != vis.eye_side(list[1])) {
      kind = EdgeKind::silhouette;
    } else if (angle_between(normal_of(faces[list[0]]), normal_of(faces[list[1]])) > options.crease_degrees) {
      kind = EdgeKind::crease;
    } else {
      continue;
    }
    (kind == EdgeKind::boundary ? result.boundary : kind == EdgeKind::crease ? result.creases : result.silhouettes) += 1;
    const FeatureEdge e{key.first, key.second, position[key.first], position[key.second], kind};
    const Q3 a = exact(e.pa), b = exact(e.pb), d = sub(b, a);
    std::vector<mpq_class> ts{0};
    for (auto& t : vis.splits(a, b)) ts.push_back(std::move(t));
    ts.push_back(1);
    const std::size_t id = result.edges.size();
    result.edges.push_back(e);
    auto at = [&](const mpq_class& t) { return Q3{a[0] + t * d[0], a[1] + t * d[1], a[2] + t * d[2]}; };
    for (std::size_t i = 0; i + 1 < ts.size(); ++i) {
      const bool visible = !vis.hidden(at((ts[i] + ts[i + 1]) / 2));
      // Merged with the previous piece when the merged piece's midpoint has its visibility
      // too (so that every piece's midpoint is a point judged as the piece is drawn).
      EdgePiece* last = result.pieces.empty() || result.pieces.back().edge != id ? nullptr : &result.pieces.back();
      if (last && last->visible == visible && !vis.hidden(at((last->t0 + ts[i + 1]) / 2)) == visible)
        last->t1 = ts[i + 1];
      else
        result.pieces.push_back({id, ts[i], ts[i + 1], visible});
    }
  }
  return result;
}

}  // namespace sightline
