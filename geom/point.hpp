// Points and vectors in 2D, 3D and homogeneous 4D over a kernel's number type, and the
// constructions every algorithm composes: differences, translations, scaling, dot and
// cross products. Each is the field operations of FT as written, so it is rounded to
// nearest at every step in float, double, filtered, mpfr:N and cgal-epick, and exact in
// exact and cgal-epeck (see docs/kernels.md, "Constructions"). Every result is
// materialized as FT (GMP expression templates never escape).
#pragma once

namespace sightline {

template <class FT>
struct Point2 {
  FT x, y;
};

template <class FT>
struct Point3 {
  FT x, y, z;
};

// A point in homogeneous clip space (x, y, z, w); it stands for (x/w, y/w, z/w) when w > 0.
template <class FT>
struct Point4 {
  FT x, y, z, w;
};

template <class FT>
struct Vector2 {
  FT x, y;
};

template <class FT>
struct Vector3 {
  FT x, y, z;
};

// --- constructions (rounded in FT, exact for exact number types) ---

template <class FT>
Vector2<FT> operator-(const Point2<FT>& a, const Point2<FT>& b) {
  return {FT(a.x - b.x), FT(a.y - b.y)};
}
template <class FT>
Vector3<FT> operator-(const Point3<FT>& a, const Point3<FT>& b) {
  return {FT(a.x - b.x), FT(a.y - b.y), FT(a.z - b.z)};
}
template <class FT>
Point2<FT> operator+(const Point2<FT>& a, const Vector2<FT>& v) {
  return {FT(a.x + v.x), FT(a.y + v.y)};
}
template <class FT>
Point3<FT> operator+(const Point3<FT>& a, const Vector3<FT>& v) {
  return {FT(a.x + v.x), FT(a.y + v.y), FT(a.z + v.z)};
}
template <class FT>
Point3<FT> operator-(const Point3<FT>& a, const Vector3<FT>& v) {
  return {FT(a.x - v.x), FT(a.y - v.y), FT(a.z - v.z)};
}
template <class FT>
Vector2<FT> operator*(const FT& s, const Vector2<FT>& v) {
  return {FT(s * v.x), FT(s * v.y)};
}
template <class FT>
Vector3<FT> operator*(const FT& s, const Vector3<FT>& v) {
  return {FT(s * v.x), FT(s * v.y), FT(s * v.z)};
}
template <class FT>
Vector3<FT> operator+(const Vector3<FT>& a, const Vector3<FT>& b) {
  return {FT(a.x + b.x), FT(a.y + b.y), FT(a.z + b.z)};
}
template <class FT>
Vector3<FT> operator-(const Vector3<FT>& a, const Vector3<FT>& b) {
  return {FT(a.x - b.x), FT(a.y - b.y), FT(a.z - b.z)};
}
template <class FT>
Vector3<FT> operator-(const Vector3<FT>& a) {
  return {FT(-a.x), FT(-a.y), FT(-a.z)};
}
// dot — a construction (a rounded number), not a decision: use k.dot_sign to decide.
template <class FT>
FT dot(const Vector2<FT>& a, const Vector2<FT>& b) {
  return FT(a.x * b.x + a.y * b.y);
}
template <class FT>
FT dot(const Vector3<FT>& a, const Vector3<FT>& b) {
  return FT(a.x * b.x + a.y * b.y + a.z * b.z);
}
template <class FT>
Vector3<FT> cross(const Vector3<FT>& a, const Vector3<FT>& b) {
  return {FT(a.y * b.z - a.z * b.y), FT(a.z * b.x - a.x * b.z), FT(a.x * b.y - a.y * b.x)};
}

}  // namespace sightline
