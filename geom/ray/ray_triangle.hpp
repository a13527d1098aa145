// One entry point for the three ray/triangle methods, and the hit point with its error
// bound. Each method's header says what it guarantees; this one only dispatches.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/ray/exact_ray_triangle.hpp>
#include <sightline/geom/ray/moller_trumbore.hpp>
#include <sightline/geom/ray/ray.hpp>
#include <sightline/geom/ray/watertight.hpp>
#include <sightline/predicates/error.hpp>

namespace sightline {

inline std::string_view to_string(RayMethod m) noexcept {
  switch (m) {
    case RayMethod::moller_trumbore: return "moller-trumbore";
    case RayMethod::watertight: return "watertight";
    case RayMethod::exact: return "exact";
  }
  return "?";
}

// Parses "moller-trumbore", "watertight" or "exact"; throws Error(bad_argument).
inline RayMethod parse_ray_method(std::string_view s) {
  if (s == "moller-trumbore") return RayMethod::moller_trumbore;
  if (s == "watertight") return RayMethod::watertight;
  if (s == "exact") return RayMethod::exact;
  throw Error(ErrorCode::bad_argument,
              "method: \"" + std::string(s) + "\" is not one of moller-trumbore, watertight, exact");
}

// How a ray/triangle test decides (moller-trumbore: the baseline; watertight: no leaks
// on shared edges; exact: exact decisions on the input line).
struct RayTriangleOptions {
  RayMethod method = RayMethod::watertight;
};

// A ray prepared once for many triangle tests (the watertight shear, the exact method's
// second point).
template <class FT>
struct PreparedRay {
  Ray3<FT> ray;
  RayMethod method;
  std::optional<WatertightShear<FT>> shear;
  std::optional<Point3<FT>> line_point;
};

// Throws Error(degenerate) for a zero direction (every method needs a line).
template <Kernel K, class FT = typename K::FT>
PreparedRay<FT> prepare_ray(const K& k, const Ray3<FT>& ray, const RayTriangleOptions& options = {}) {
  const RayMethod m = options.method;
  PreparedRay<FT> p{ray, m, std::nullopt, std::nullopt};
  const WatertightShear<FT> sh = watertight_shear(k, ray.direction);  // also rejects d = 0
  if (m == RayMethod::watertight) p.shear = sh;
  if (m == RayMethod::exact) p.line_point = exact_line_point(k, ray);
  return p;
}

// The one ray/triangle entry point: the ray (or open segment) against a closed triangle,
// by options.method, on a ray prepared by prepare_ray or on a plain ray.
// Inlined, with the watertight miss path, into the callers' loops over triangles.
template <Kernel K, class FT = typename K::FT>
[[gnu::always_inline]] inline TriangleHit<FT> ray_triangle(const K& k, const PreparedRay<FT>& r, const Triangle3<FT>& tri) {
  switch (r.method) {
    case RayMethod::moller_trumbore: return moller_trumbore(k, r.ray, tri);
    case RayMethod::watertight: return watertight(k, r.ray, *r.shear, tri);
    case RayMethod::exact: return exact_ray_triangle(k, r.ray, *r.line_point, tri);
  }
  return no_hit(k);
}

template <Kernel K, class FT = typename K::FT>
TriangleHit<FT> ray_triangle(const K& k, const Ray3<FT>& ray, const Triangle3<FT>& tri, const RayTriangleOptions& options = {}) {
  return ray_triangle(k, prepare_ray(k, ray, options), tri);
}

// The hit point b0 a + b1 b + b2 c and a bound on its error per coordinate, pbrt's
// gamma(7) (|b0 a| + |b1 b| + |b2 c|) (Pharr, Jakob, Humphreys, section 6.8.4; zero under
// exact constructions), with u the kernel's unit roundoff (k.unit_roundoff()).
template <class FT>
struct HitPoint {
  Point3<FT> point;
  Vector3<FT> error;
};

template <Kernel K, class FT = typename K::FT>
HitPoint<FT> hit_point(const K& k, const TriangleHit<FT>& h, const Triangle3<FT>& tri) {
  auto mix = [&](const FT& a, const FT& b, const FT& c) { return FT(FT(h.b0 * a) + FT(h.b1 * b) + FT(h.b2 * c)); };
  HitPoint<FT> out{{mix(tri.a.x, tri.b.x, tri.c.x), mix(tri.a.y, tri.b.y, tri.c.y), mix(tri.a.z, tri.b.z, tri.c.z)},
                   {k.zero(), k.zero(), k.zero()}};
  if constexpr (!K::exact_constructions) {
    const FT g = gamma_bound(k, k.unit_roundoff(), 7);
    auto err = [&](const FT& a, const FT& b, const FT& c) {
      return FT(g * FT(FT(k.abs(FT(h.b0 * a)) + k.abs(FT(h.b1 * b))) + k.abs(FT(h.b2 * c))));
    };
    out.error = {err(tri.a.x, tri.b.x, tri.c.x), err(tri.a.y, tri.b.y, tri.c.y), err(tri.a.z, tri.b.z, tri.c.z)};
  }
  return out;
}

}  // namespace sightline
