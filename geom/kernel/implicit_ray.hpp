// The implicit kernel's ray hits (RayScene::first_hit; geom/ray/ray_hits.hpp says what the
// generic body asks of a kernel). A ray is o + t d, o and d input doubles; its hit on a
// triangle of input points is kept as that ray and triangle: t = N / D (the ray/plane
// parameter, predicates/ray_plane.hpp) is never rounded. Every decision is the exact
// kernel's watertight decision with FT = mpq_class, as a sign of a polynomial in the input
// (derivations in predicates/ray_plane.hpp):
//   edge signs        sign det[P - o; Q - o; d]     (the exact sheared edge functions' signs)
//   top-left rule     sign of Q' - P' per sheared axis, exact
//   t > 0             sign N = s, s the edge functions' common sign (= sign D)
//   nearest           sign(N1 D2 - N2 D1) s1 s2, ties to the lower index (the body's rule)
// in the same frame (kx, ky, kz) as the exact kernel: watertight_shear's axes of the input
// direction, compared exactly. Only the answer is constructed: t and the point o + t d as
// rationals (to_double rounds each once to nearest).
// Segment rays (a direction that would be the rounded q - p) and the other ray methods are
// refused with bad_argument: their decisions here would not be the exact kernel's.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>

#include <gmpxx.h>

#include <sightline/geom/kernel/filtered_kernel.hpp>
#include <sightline/geom/point.hpp>
#include <sightline/geom/ray/ray.hpp>
#include <sightline/geom/scene.hpp>
#include <sightline/predicates/error.hpp>
#include <sightline/predicates/ray_plane.hpp>
#include <sightline/predicates/sign.hpp>

namespace sightline {

// A hit of the implicit kernel: whether the ray hits, and the common sign s of the edge
// functions (the facing: sign d . n). t is the ray's and the triangle's (ImplicitRayAnswer).
struct ImplicitRayHit {
  bool hit;
  Sign facing;
};

// A number of a hit's answer, kept as its definition (no GMP until a consumer asks): t, a
// coordinate of the point o + t d, or of the normal (b - a) x (c - a), of the ray o, d and
// the triangle a, b, c (`in`: o, d, a, b, c, 15 input doubles); or 0. to_rational gives it
// exactly, to_double rounded once to nearest (ImplicitKernel).
struct ImplicitHitNumber {
  enum class Kind : std::uint8_t { zero, t, point, normal };
  Kind kind = Kind::zero;
  std::uint8_t axis = 0;
  std::array<double, 15> in{};
};

// The constructed answer of a hit.
struct ImplicitRayAnswer {
  ImplicitHitNumber t;
  Point3<ImplicitHitNumber> point;
  Vector3<ImplicitHitNumber> normal;
};

namespace implicit_ray {

inline indirect::P3 arr(const Point3<double>& p) { return {p.x, p.y, p.z}; }
inline indirect::P3 arr(const Vector3<double>& v) { return {v.x, v.y, v.z}; }
inline indirect::Tri3 arr(const Triangle3<double>& t) { return {arr(t.a), arr(t.b), arr(t.c)}; }
inline Sign times(Sign a, Sign b) { return static_cast<Sign>(to_int(a) * to_int(b)); }

inline void check_ray(const Ray3<double>& ray, RayMethod method) {
  if (method != RayMethod::watertight)
    throw Error(ErrorCode::bad_argument, "ray hits: the implicit kernel takes the watertight method only (the others decide on rounded constructions there)");
  if (ray.end)
    throw Error(ErrorCode::bad_argument, "ray hits: the implicit kernel takes rays only, not segments (a segment's direction q - p would be rounded)");
}

// The top-left rule (watertight.hpp's owns_edge) on the exact sheared coordinates of P, Q.
inline bool owns_edge(const indirect::P3& d, const indirect::P3& p, const indirect::P3& q, int kx, int ky, int kz, Sign s) {
  const Sign sz = sign_of(d[static_cast<std::size_t>(kz)]);
  const int flip = to_int(s);
  const int dy = to_int(times(indirect::sheared_step_sign(d, p, q, ky, kz), sz)) * flip;
  if (dy != 0) return dy > 0;
  return to_int(times(indirect::sheared_step_sign(d, p, q, kx, kz), sz)) * flip < 0;
}

// The watertight test's decisions (watertight.hpp) in exact arithmetic, for the ray's frame.
inline ImplicitRayHit hit(const FilteredKernel& f, const Ray3<double>& ray, int kx, int ky, int kz, const Triangle3<double>& t) {
  const indirect::P3 o = arr(ray.origin), d = arr(ray.direction), a = arr(t.a), b = arr(t.b), c = arr(t.c);
  constexpr ImplicitRayHit miss{false, Sign::zero};
  const Sign su = indirect::ray_edge_sign(o, d, b, c), sv = indirect::ray_edge_sign(o, d, c, a);
  if (to_int(su) * to_int(sv) < 0) return miss;
  const Sign sw = indirect::ray_edge_sign(o, d, a, b);
  const int iu = to_int(su), iv = to_int(sv), iw = to_int(sw);
  const int lo = std::min({iu, iv, iw}), hi = std::max({iu, iv, iw});
  if (lo == -hi) return miss;
  const Sign s = hi > 0 ? Sign::positive : Sign::negative;
  if (su == Sign::zero && !owns_edge(d, b, c, kx, ky, kz, s)) return miss;
  if (sv == Sign::zero && !owns_edge(d, c, a, kx, ky, kz, s)) return miss;
  if (sw == Sign::zero && !owns_edge(d, a, b, kx, ky, kz, s)) return miss;
  // t > 0: sign N = s, N = n . (a - o) = -orient3d(a, b, c, o).
  if (times(f.orient3d(t.a, t.b, t.c, ray.origin), s) != Sign::negative) return miss;
  return {true, s};
}

// sign(t_a - t_b) of two hits.
inline Sign compare(const Ray3<double>& ray, const Triangle3<double>& ta, const ImplicitRayHit& ha, const Triangle3<double>& tb,
                    const ImplicitRayHit& hb) {
  return times(indirect::compare_ray_t(arr(ray.origin), arr(ray.direction), arr(ta), arr(tb)), times(ha.facing, hb.facing));
}

inline ImplicitRayAnswer answer(const Ray3<double>& ray, const Triangle3<double>& t) {
  ImplicitHitNumber n;
  const Point3<double> o = ray.origin, a = t.a, b = t.b, c = t.c;
  n.in = {o.x, o.y, o.z, ray.direction.x, ray.direction.y, ray.direction.z, a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z};
  auto with = [&](ImplicitHitNumber::Kind kind, std::uint8_t axis) {
    ImplicitHitNumber x = n;
    x.kind = kind, x.axis = axis;
    return x;
  };
  using Kind = ImplicitHitNumber::Kind;
  return {with(Kind::t, 0),
          {with(Kind::point, 0), with(Kind::point, 1), with(Kind::point, 2)},
          {with(Kind::normal, 0), with(Kind::normal, 1), with(Kind::normal, 2)}};
}

// The number exactly.
inline mpq_class rational(const ImplicitHitNumber& x) {
  using Kind = ImplicitHitNumber::Kind;
  const auto& v = x.in;
  const indirect::P3 o{v[0], v[1], v[2]}, d{v[3], v[4], v[5]};
  const indirect::Tri3 tri{indirect::P3{v[6], v[7], v[8]}, indirect::P3{v[9], v[10], v[11]}, indirect::P3{v[12], v[13], v[14]}};
  switch (x.kind) {
    case Kind::zero: return mpq_class(0);
    case Kind::t: return indirect::ray_t(o, d, tri);
    case Kind::point: return mpq_class(mpq_class(o[x.axis]) + indirect::ray_t(o, d, tri) * d[x.axis]);
    case Kind::normal: {
      const std::size_t i = (x.axis + 1u) % 3u, j = (x.axis + 2u) % 3u;
      const mpq_class ui = mpq_class(tri[1][i]) - tri[0][i], uj = mpq_class(tri[1][j]) - tri[0][j];
      const mpq_class vi = mpq_class(tri[2][i]) - tri[0][i], vj = mpq_class(tri[2][j]) - tri[0][j];
      return mpq_class(ui * vj - uj * vi);
    }
  }
  return mpq_class(0);
}

}  // namespace implicit_ray
}  // namespace sightline
