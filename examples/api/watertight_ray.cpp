// docs/api.md, "Cast a ray with the watertight test": rays through the shared diagonal of a
// quad made of two triangles. Under `filtered` the watertight test reports exactly one hit
// per ray: the edge neither leaks nor is hit twice.
#include <sightline/geom/kernel/kernels.hpp>
#include <sightline/geom/ray/ray_triangle.hpp>

#include <cstdio>

int main() {
  using namespace sightline;
  const FilteredKernel k;
  using P = Point3<double>;
  const Triangle3<double> left{P{0, 0, 0}, P{1, 0.3, 0}, P{0.2, 1, 0}}, right{P{1, 0.3, 0}, P{1.1, 1.2, 0}, P{0.2, 1, 0}};
  const RayTriangleOptions watertight{RayMethod::watertight}, moller{RayMethod::moller_trumbore};
  int leaks = 0, double_hits = 0, mt_leaks = 0, mt_double_hits = 0;
  const int rays = 10000;
  for (int i = 1; i < rays; ++i) {
    const double s = double(i) / rays;  // a point on the shared edge (1, 0.3) -> (0.2, 1), rounded
    const P target{1 - 0.8 * s, 0.3 + 0.7 * s, 0};
    const Ray3<double> ray{P{0.31, 0.17, 5}, target - P{0.31, 0.17, 5}, std::nullopt};
    const int hits = ray_triangle(k, ray, left, watertight).hit + ray_triangle(k, ray, right, watertight).hit;
    const int mt = ray_triangle(k, ray, left, moller).hit + ray_triangle(k, ray, right, moller).hit;
    leaks += hits == 0, double_hits += hits == 2;
    mt_leaks += mt == 0, mt_double_hits += mt == 2;
  }
  std::printf("watertight: %d leaks, %d double hits; Moller-Trumbore: %d leaks, %d double hits (of %d rays)\n", leaks,
              double_hits, mt_leaks, mt_double_hits, rays - 1);
  return leaks == 0 && double_hits == 0 ? 0 : 1;
}
