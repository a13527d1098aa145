// What a kernel provides. Algorithms in geom/ take the kernel object first (then their
// inputs, then an options struct) and decide only through these predicates; a kernel that misses one fails to compile at
// the algorithm that needs it, naming the missing requirement.
#pragma once

#include <concepts>
#include <cstddef>
#include <string>
#include <type_traits>
#include <vector>

#include <gmpxx.h>

#include <sightline/geom/plane.hpp>
#include <sightline/geom/point.hpp>
#include <sightline/predicates/sign.hpp>

namespace sightline {

// The number type of kernel K (an alias, so that requirements can name FT(expression)).
template <class K>
using FieldOf = typename K::FT;

template <class K>
concept Kernel = requires(const K& k, const typename K::FT& a, const Point2<typename K::FT>& p2,
                          const Point3<typename K::FT>& p3, const Vector2<typename K::FT>& v2,
                          const Vector3<typename K::FT>& v3, const Plane3<typename K::FT>& plane,
                          const PlaneThroughPoints<typename K::FT>& plane3, double x, const mpq_class& q,
                          bool* inexact, int axis) {
  typename K::FT;
  // Identity: the name used by eval and the CLI ("double", "mpfr:100"), and how far its
  // predicates can be trusted.
  { k.name() } -> std::convertible_to<std::string>;
  { K::predicate_tag } -> std::convertible_to<PrecisionTag>;
  { K::exact_constructions } -> std::convertible_to<bool>;
  // Input conversion: every kernel receives the same coordinates, rounds them to nearest
  // and says when that was inexact; non-finite or unrepresentable input throws an Error.
  { k.number(x, inexact) } -> std::same_as<typename K::FT>;
  { k.number(q, inexact) } -> std::same_as<typename K::FT>;
  { k.to_double(a) } -> std::same_as<double>;
  { k.to_rational(a) } -> std::same_as<mpq_class>;
  // Constants of FT's own precision (an mpfr:N zero needs its N): 0, 1, and the unit
  // roundoff u of the constructions (the largest power of two with fl(1 + u) == 1: 2^-24
  // for float, 2^-53 for double, 2^-N for mpfr:N; 0 when constructions are exact).
  { k.zero() } -> std::same_as<typename K::FT>;
  { k.one() } -> std::same_as<typename K::FT>;
  { k.unit_roundoff() } -> std::same_as<typename K::FT>;
  // Constructions: the field operations of FT, rounded to nearest in FT (float, double,
  // filtered, mpfr:N, cgal-epick) or exact (exact, cgal-epeck). geom/point.hpp composes
  // them into vector constructions; algorithms never decide on their results except
  // through the predicates below.
  { FieldOf<K>(a + a) } -> std::same_as<typename K::FT>;
  { FieldOf<K>(a - a) } -> std::same_as<typename K::FT>;
  { FieldOf<K>(a * a) } -> std::same_as<typename K::FT>;
  { FieldOf<K>(a / a) } -> std::same_as<typename K::FT>;
  { FieldOf<K>(-a) } -> std::same_as<typename K::FT>;
  // Decisions on constructed numbers: the sign of a, and of a - b, exact for the values
  // as stored (so as good as the construction that produced them, no better).
  { k.abs(a) } -> std::same_as<typename K::FT>;
  { k.max(a, a) } -> std::same_as<typename K::FT>;
  { k.sign(a) } -> std::same_as<Sign>;
  { k.compare(a, a) } -> std::same_as<Sign>;
  // The sign of ax by - ay bx on four constructed numbers as stored, Exact in every kernel
  // (the watertight ray test's edge functions on its rounded sheared coordinates).
  { k.det2_sign(a, a, a, a) } -> std::same_as<Sign>;
  // orient3d's sign, Exact in every kernel (the exact ray/triangle method's decisions).
  { k.orient3d_exact(p3, p3, p3, p3) } -> std::same_as<Sign>;
  // Predicates on input geometry.
  { k.orient2d(p2, p2, p2) } -> std::same_as<Sign>;
  { k.orient3d(p3, p3, p3, p3) } -> std::same_as<Sign>;
  { k.side_of_plane(plane, p3) } -> std::same_as<Sign>;
  { k.side_of_plane(plane3, p3) } -> std::same_as<Sign>;
  { k.dot_sign(v2, v2) } -> std::same_as<Sign>;
  { k.dot_sign(v3, v3) } -> std::same_as<Sign>;
  { k.compare_coordinate(p2, p2, axis) } -> std::same_as<Sign>;
  { k.compare_coordinate(p3, p3, axis) } -> std::same_as<Sign>;
  { k.compare_squared_distance(p2, p2, p2) } -> std::same_as<Sign>;
  { k.compare_squared_distance(p3, p3, p3) } -> std::same_as<Sign>;
};

// ---------------------------------------------------------------------------------------
// Constructed points. An algorithm that splits or clips stores its constructed vertices as
// the kernel's point type, and builds them only through geom/split.hpp's cut_fragment_edge
// (which calls the kernel's cut construction). A kernel that represents points by
// coordinates (every kernel above) uses Point3<FT>: its cut points are the canonical cuts
// of geom/cut.hpp, computed from the coordinates, bit for bit as before. A kernel with
// implicit points (geom/kernel/implicit_kernel.hpp) declares
//   using Point3Type = ...;   // its 3D vertex: an input point or a construction on inputs
//   using EdgeLabel = ...;    // what a fragment edge lies on (an input edge, a cut plane)
// and provides the constructions and predicates on them (see that header). The algorithms
// that support such kernels build their vertices through split_fragment (today BspTree's
// build and orders), through clip_near's cut_at_z (geom/clip/near_plane.hpp) or, in 2D,
// through clip2d's cut_at_line (geom/clip/sutherland_hodgman.hpp). The others still compile with such a kernel, since it is a Kernel with
// FT = double, but they would construct rounded coordinates: the ops refuse it for them
// (fuzz/engine/with_kernel.hpp), and docs/kernels.md says which bodies support it.

// No edge labels: the per-edge data of a kernel whose points are coordinates. Every
// operation is a no-op, so algorithms carry labels generically at no cost.
struct NoEdgeLabel {};
struct NoEdgeLabels {
  void clear() {}
  void reserve(std::size_t) {}
  void push_back(NoEdgeLabel) {}
  NoEdgeLabel operator[](std::size_t) const { return {}; }
};

// Whether kernel K represents constructed points implicitly (by the input that defines them).
template <class K>
concept ImplicitPoints = Kernel<K> && requires { typename K::Point3Type; typename K::EdgeLabel; };

namespace detail {
template <class K>
struct KernelPoints {
  using P3 = Point3<typename K::FT>;
  using Label = NoEdgeLabel;
  using Labels = NoEdgeLabels;
};
template <ImplicitPoints K>
struct KernelPoints<K> {
  using P3 = typename K::Point3Type;
  using Label = typename K::EdgeLabel;
  using Labels = std::vector<typename K::EdgeLabel>;
};
}  // namespace detail

// Whether kernel K represents 2D constructed points implicitly (clip2d's cuts: the
// intersection of two lines through input points). Such a kernel declares
//   using Point2Type = ...;   // its 2D vertex: an input point or a line-line intersection
//   using LineLabel = ...;    // the line a clipped polygon's edge lies on
//   using Attribute = ...;    // the number type of interpolated vertex attributes
template <class K>
concept ImplicitPoints2 = Kernel<K> && requires { typename K::Point2Type; typename K::LineLabel; typename K::Attribute; };

namespace detail {
template <class K>
struct KernelPoints2 {
  using P2 = Point2<typename K::FT>;
  using Label = NoEdgeLabel;
  using Attribute = typename K::FT;
};
template <ImplicitPoints2 K>
struct KernelPoints2<K> {
  using P2 = typename K::Point2Type;
  using Label = typename K::LineLabel;
  using Attribute = typename K::Attribute;
};
}  // namespace detail

// The kernel's 2D vertex type, the label of a clipped polygon's edge and the attribute
// number type (Point2<FT>, no label and FT for every coordinate kernel).
template <class K>
using PointOf2 = typename detail::KernelPoints2<K>::P2;
template <class K>
using LineLabelOf = typename detail::KernelPoints2<K>::Label;
template <class K>
using AttributeOf = typename detail::KernelPoints2<K>::Attribute;

// Whether kernel K represents clip-space (4D homogeneous) constructed points implicitly
// (clip_frustum's cuts). Such a kernel declares
//   using Point4Type = ...;   // its clip-space vertex: an input point or a cut of input points
//   using Line4Label = ...;   // the line a clipped polygon's edge lies on
// besides the 2D declarations (its Attribute type is shared).
template <class K>
concept ImplicitPoints4 = ImplicitPoints2<K> && requires { typename K::Point4Type; typename K::Line4Label; };

namespace detail {
template <class K>
struct KernelPoints4 {
  using P4 = Point4<typename K::FT>;
  using Label = NoEdgeLabel;
};
template <ImplicitPoints4 K>
struct KernelPoints4<K> {
  using P4 = typename K::Point4Type;
  using Label = typename K::Line4Label;
};
}  // namespace detail

// The kernel's clip-space vertex type and the label of a clipped polygon's edge (Point4<FT>
// and no label for every coordinate kernel).
template <class K>
using PointOf4 = typename detail::KernelPoints4<K>::P4;
template <class K>
using Line4LabelOf = typename detail::KernelPoints4<K>::Label;

// ---------------------------------------------------------------------------------------
// Decisions on constructed values. A few algorithms construct a number only to take its
// sign (backface's Newell sum over a mixed fan, the sphere-plane test of frustum culling).
// They evaluate it in DecisionOf<K>: FT for every kernel that does not declare
//   using DecisionFT = ...;   // exact on the kernel's inputs
// (so the sign is as good as FT's construction, bit for bit as before), and K::DecisionFT
// where the kernel declares one (implicit: mpq_class, exact from its double inputs).
// decision_value(k, x) converts an FT number, point, vector or plane to it: a reference to
// x itself when the types agree, so the coordinate kernels pay nothing.
template <class K>
concept ExactDecisions = Kernel<K> && requires { typename K::DecisionFT; };

namespace detail {
template <class K>
struct KernelDecision {
  using D = typename K::FT;
};
template <ExactDecisions K>
struct KernelDecision<K> {
  using D = typename K::DecisionFT;
};
}  // namespace detail

template <class K>
using DecisionOf = typename detail::KernelDecision<K>::D;

// The kernel whose FT is DecisionOf<K>, for a construction made wholly in decision values
// (the view a depth sort derives from the scene): K itself, or K::DecisionKernel.
namespace detail {
template <class K>
struct KernelDecisionKernel {
  using type = K;
};
template <class K>
  requires requires { typename K::DecisionKernel; }
struct KernelDecisionKernel<K> {
  using type = typename K::DecisionKernel;
};
}  // namespace detail
template <class K>
using DecisionKernelOf = typename detail::KernelDecisionKernel<K>::type;
template <Kernel K>
DecisionKernelOf<K> decision_kernel(const K& k) {
  if constexpr (std::is_same_v<DecisionKernelOf<K>, K>) return k;
  else return DecisionKernelOf<K>{};
}

template <Kernel K>
const typename K::FT& decision_value(const K&, const typename K::FT& x) requires(!ExactDecisions<K>) {
  return x;
}
template <Kernel K>
const Point3<typename K::FT>& decision_value(const K&, const Point3<typename K::FT>& p) requires(!ExactDecisions<K>) {
  return p;
}
template <Kernel K>
const Plane3<typename K::FT>& decision_value(const K&, const Plane3<typename K::FT>& h) requires(!ExactDecisions<K>) {
  return h;
}
template <ExactDecisions K>
DecisionOf<K> decision_value(const K&, const typename K::FT& x) {
  return DecisionOf<K>(x);
}
template <ExactDecisions K>
Point3<DecisionOf<K>> decision_value(const K& k, const Point3<typename K::FT>& p) {
  return {decision_value(k, p.x), decision_value(k, p.y), decision_value(k, p.z)};
}
template <ExactDecisions K>
Plane3<DecisionOf<K>> decision_value(const K& k, const Plane3<typename K::FT>& h) {
  return {{decision_value(k, h.normal.x), decision_value(k, h.normal.y), decision_value(k, h.normal.z)}, decision_value(k, h.offset)};
}

// The kernel's 3D vertex type (Point3<FT> for every coordinate kernel).
template <class K>
using PointOf3 = typename detail::KernelPoints<K>::P3;
// The per-edge labels a fragment of kernel K carries (NoEdgeLabels for coordinate kernels).
template <class K>
using EdgeLabelOf = typename detail::KernelPoints<K>::Label;
template <class K>
using EdgeLabelsOf = typename detail::KernelPoints<K>::Labels;

// A kernel's 3D vertex (PointOf3<K>) as numbers, where a consumer needs them (a picture, the
// exact regions of one). vertex_to_double: each coordinate of the point as the kernel holds
// it, rounded to nearest double (k.to_double of each coordinate for the coordinate kernels;
// for a kernel with implicit points its to_double of the vertex, the exact point rounded
// once per coordinate, so that a vertex shared by two fragments rounds identically).
// vertex_to_rational: that point exactly (k.to_rational likewise).
template <Kernel K>
Point3<double> vertex_to_double(const K& k, const PointOf3<K>& p) {
  if constexpr (ImplicitPoints<K>) return k.to_double(p);
  else return {k.to_double(p.x), k.to_double(p.y), k.to_double(p.z)};
}
template <Kernel K>
Point3<mpq_class> vertex_to_rational(const K& k, const PointOf3<K>& p) {
  if constexpr (ImplicitPoints<K>) return k.to_rational(p);
  else return {k.to_rational(p.x), k.to_rational(p.y), k.to_rational(p.z)};
}

}  // namespace sightline
