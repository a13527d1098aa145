#include "zbuffer_image.hpp"

#include <type_traits>

#include <sightline/fuzz/engine/with_kernel.hpp>
#include <sightline/geom/depth/raster.hpp>
#include <sightline/geom/kernel/exact_kernel.hpp>
#include <sightline/geom/kernel/float_kernel.hpp>

namespace sightline {

namespace {

template <Kernel K>
Scene<typename K::FT> kernel_scene(const K& k, const std::vector<std::vector<std::array<double, 3>>>& polygons) {
  Scene<typename K::FT> s;
  for (const auto& f : polygons) {
    Polygon3<typename K::FT> p;
    for (const auto& q : f) p.push_back({k.number(q[0]), k.number(q[1]), k.number(q[2])});
    s.polygons.push_back(std::move(p));
  }
  return s;
}

template <Kernel K>
RasterCamera<typename K::FT> kernel_camera(const K& k, const raster_camera::Frame& f) {
  auto v = [&](const std::array<double, 3>& a) { return Vector3<typename K::FT>{k.number(a[0]), k.number(a[1]), k.number(a[2])}; };
  return {{k.number(f.eye[0]), k.number(f.eye[1]), k.number(f.eye[2])}, v(f.right), v(f.up), v(f.forward), k.number(f.tan_x), k.number(f.tan_y),
          f.width, f.height};
}

}  // namespace

ZbufferPicture zbuffer_picture(const std::vector<std::vector<std::array<double, 3>>>& polygons, const raster_camera::Frame& frame,
                               DepthEncoding encoding, DepthFormat format, const mpq_class& near_, const mpq_class& far_,
                               const KernelSpec& coverage, bool exact_depth, bool with_exact) {
  RasterOptions options;
  options.max_work = std::size_t(1) << 32;
  // The infinite encodings have no far plane: the range's far is then unused.
  const mpq_class far_used = is_infinite(encoding) ? mpq_class(2 * near_) : far_;
  ZbufferPicture out;
  auto draw = [&](const auto& c) {
    using C = std::decay_t<decltype(c)>;
    const auto scene_c = kernel_scene(c, polygons);
    const auto cam_c = kernel_camera(c, frame);
    const RasterDepth<typename C::FT> range{encoding, c.number(near_.get_d()), c.number(far_used.get_d())};
    return with_kernel(coverage, [&](const auto& k) {
      const auto scene = kernel_scene(k, polygons);
      const auto near_k = k.number(near_.get_d());
      if (format == DepthFormat::exact)
        return raster(k, c, scene, scene_c, kernel_camera(k, frame), cam_c, range, near_k, UnroundedDepthStorage<C>{c}, options).ids;
      return raster(k, c, scene, scene_c, kernel_camera(k, frame), cam_c, range, near_k, FormatDepthStorage<C>{c, format}, options).ids;
    });
  };
  out.ids = exact_depth ? draw(ExactKernel{}) : draw(FloatKernel{});
  if (with_exact) {
    const ExactKernel x;
    const auto scene = kernel_scene(x, polygons);
    const auto cam = kernel_camera(x, frame);
    out.exact = raster(x, x, scene, scene, cam, cam, RasterDepth<mpq_class>{encoding, near_, far_used}, near_, UnroundedDepthStorage<ExactKernel>{x}, options).ids;
  }
  return out;
}

}  // namespace sightline
