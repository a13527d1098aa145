// render --lines: the feature edges of a mesh and the exact visibility of their pieces.
//
// Feature edges are those of all faces, back faces included: boundary edges (one face; an
// edge of three or more faces counts as one too), creases (two faces whose normals, as the
// faces are oriented, differ by more than the crease angle) and silhouettes (one face
// towards the eye, the other not). Each feature edge is split at every point where it
// crosses, as seen from the eye, the line of an edge of a face whose picture box meets its
// own, so that no face's outline crosses a piece; a piece is hidden iff its midpoint is
// strictly covered by a face strictly in front of it: the ray from the eye to the point
// passes strictly inside the face (every edge plane through the eye strictly on one side)
// and the point and the eye are strictly on opposite sides of the face's plane. A point on
// a face's own boundary or plane is therefore never hidden by that face. Consecutive
// pieces of one visibility are merged.
//
// Every decision is exact, in rationals (GMP) on the double input points and the double
// eye taken as rationals; the crease angle is compared in double (which edges are
// features is a drawing choice, not a visibility decision). Candidate faces are found by
// picture boxes (cli/box_grid.hpp) of the exactly projected points, rounded outwards (a
// filter only). It lives in cli/ beside the command: it uses no kernel and no CGAL.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include <gmpxx.h>

namespace sightline {

// A convex planar polygon of the mesh, its mesh vertex ids (equal positions, one id).
struct LineFace {
  std::vector<std::array<double, 3>> points;
  std::vector<std::size_t> vertices;
};

// The view: perspective from `eye`, or orthographic along `forward`; right/up/forward
// (doubles) place the picture boxes.
struct LineView {
  std::array<double, 3> eye, forward, right, up;
  bool ortho = false;
};

struct HiddenLinesOptions {
  double crease_degrees = 30;
};

enum class EdgeKind { boundary, crease, silhouette };

struct FeatureEdge {
  std::size_t a, b;  // mesh vertex ids
  std::array<double, 3> pa, pb;
  EdgeKind kind;
};

// A piece of feature edge `edge`: the points pa + t (pb - pa), t from t0 to t1.
struct EdgePiece {
  std::size_t edge;
  mpq_class t0, t1;
  bool visible;
};

struct HiddenLinesResult {
  std::vector<FeatureEdge> edges;
  std::vector<EdgePiece> pieces;  // by edge, in order along it
  std::size_t boundary = 0, creases = 0, silhouettes = 0;
};

HiddenLinesResult hidden_lines(const std::vector<LineFace>& faces, const LineView& view, const HiddenLinesOptions& options);

}  // namespace sightline
