// docs/api.md, "Build a BSP and get a back-to-front order": two interpenetrating triangles,
// which no order of whole polygons paints correctly; the BSP splits one of them.
#include <sightline/geom/depth_sort/paint_order.hpp>
#include <sightline/geom/kernel/kernels.hpp>

#include <cstdio>

int main() {
  using namespace sightline;
  const ExactKernel k;
  using P = Point3<mpq_class>;
  Scene<mpq_class> scene;
  scene.polygons.push_back({P{-2, -1, 0}, P{2, -1, 0}, P{0, 2, 0}});   // in the plane z = 0
  scene.polygons.push_back({P{-1, 0, -1}, P{1, 0, -1}, P{0, 0, 1}});   // in the plane y = 0, crossing it
  const auto eye = Viewpoint<mpq_class>::from_eye(P{0, -5, 10});
  const PaintOrder<mpq_class> order = paint_order(k, scene, eye);  // method bsp by default
  std::printf("%zu fragments after %zu split(s), back to front:", order.fragments.size(), order.splits);
  for (const auto& f : order.fragments) std::printf(" [polygon %zu]", f.source);
  std::printf("\n");
  // One triangle must be cut in two by the other's plane: three fragments, one split.
  return order.fragments.size() == 3 && order.splits == 1 ? 0 : 1;
}
