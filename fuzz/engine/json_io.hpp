// Reading and writing the numbers and points of the eval protocol (docs/eval.md).
//
// A number is a JSON number (read as the nearest double), a hex-float string ("0x1.8p-1"),
// a rational string ("1/3") or a decimal string ("0.1", read exactly). All are held as
// exact rationals until a kernel converts them (rounding to nearest, reporting whether that
// was inexact). NaN and infinities are rejected by name.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include <gmpxx.h>
#include <nlohmann/json.hpp>

#include <sightline/geom/plane.hpp>
#include <sightline/geom/point.hpp>
#include <sightline/predicates/error.hpp>

namespace sightline::io {


mpq_class parse_number(const nlohmann::json& v, std::string_view what);
mpq_class parse_number_text(std::string_view text, std::string_view what);

// A point with exactly `dim` coordinates.
std::vector<mpq_class> parse_coordinates(const nlohmann::json& v, std::size_t dim, std::string_view what);

// A required member of an object.
const nlohmann::json& member(const nlohmann::json& object, std::string_view key);

// An array of exactly `count` points of dimension `dim`.
std::vector<std::vector<mpq_class>> parse_points(const nlohmann::json& v, std::size_t count, std::size_t dim, std::string_view what);

// A coordinate as the protocol writes it: a JSON number when it is exactly a double,
// a rational string otherwise.
nlohmann::json coordinate(const mpq_class& q);

// Converts parsed coordinates into a kernel's points, recording inexact conversions.
template <class K>
struct Converter {
  const K& k;
  bool inexact = false;
  typename K::FT operator()(const mpq_class& q) {
    bool i = false;
    auto v = k.number(q, &i);
    inexact = inexact || i;
    return v;
  }
  Point2<typename K::FT> point2(const std::vector<mpq_class>& c) { return {(*this)(c[0]), (*this)(c[1])}; }
  Point3<typename K::FT> point3(const std::vector<mpq_class>& c) { return {(*this)(c[0]), (*this)(c[1]), (*this)(c[2])}; }
  Vector2<typename K::FT> vector2(const std::vector<mpq_class>& c) { return {(*this)(c[0]), (*this)(c[1])}; }
  Vector3<typename K::FT> vector3(const std::vector<mpq_class>& c) { return {(*this)(c[0]), (*this)(c[1]), (*this)(c[2])}; }
};

}  // namespace sightline::io
