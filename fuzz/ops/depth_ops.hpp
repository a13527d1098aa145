// The depth buffer's storage as ops of the differential oracle (docs/depth.md): depth_encode,
// depth_resolve and depth_precision, and the model they share with `sightline depth`.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <gmpxx.h>

#include <sightline/fuzz/engine/kernel_spec.hpp>
#include <sightline/fuzz/engine/op.hpp>
#include <sightline/fuzz/engine/request.hpp>
#include <sightline/geom/depth/encoding.hpp>
#include <sightline/predicates/depth_format.hpp>

namespace sightline {

void add_depth_ops(std::vector<OpPtr>& ops);

namespace depth {

// How the window depth is computed before it is stored: exactly (then one correct rounding
// into the format), or as a GPU does in binary32 (the projection row rounded to binary32,
// the product, sum and divide in binary32, then the conversion), or the same in binary64;
// for rasterization only, `llvmpipe`: binary32 in the operation order of Mesa's llvmpipe
// (geom/depth/llvmpipe_depth.hpp), which differs from float32 in the clipping, the divide
// and where the plane is evaluated from.
enum class Compute { exact, float32, double_, llvmpipe };
inline constexpr std::string_view compute_names[] = {"exact", "float32", "double", "llvmpipe"};
Compute parse_compute(std::string_view name);  // Error(bad_argument) naming the valid ones
std::string_view to_string(Compute c);
// The path a kernel stands for when a request names none: float -> float32, double ->
// double, every other kernel -> exact.
Compute default_compute(const KernelSpec& kernel);

struct Setup {
  DepthEncoding encoding = DepthEncoding::hyperbolic;
  DepthFormat format = DepthFormat::float32;
  Compute compute = Compute::exact;
  mpq_class near_, far_;  // far_ unused by the infinite encodings
};

// The setup an eval request names: "encoding", "format" (both required), "compute"
// (default: the kernel's path), "near", and "far" (refused by the infinite encodings);
// validated. `llvmpipe` is a compute path only when `rasterizer` (the raster op).
Setup read_setup(io::Args& request, const KernelSpec& kernel, bool rasterizer = false);

// Throws Error(bad_argument) unless near > 0, far > near (finite encodings), and the
// format can hold the encoding (`w` stores D itself: not in a unorm format).
void validate(const Setup& s);
// Throws Error(out_of_range) unless near <= distance (<= far for the finite encodings).
void check_distance(const Setup& s, const mpq_class& distance, std::string_view what);

// The stored depth of a surface at `distance` (validated by the caller).
StoredDepth store(const Setup& s, const mpq_class& distance);
// The window depth before storage (the value the format rounds), exactly as computed.
mpq_class window(const Setup& s, const mpq_class& distance);

// What the encoding's depth test decides between surfaces at distances a and b:
// -1 a is nearer, 1 b is nearer, 0 tie (equal stored values).
int resolve(const Setup& s, const mpq_class& a, const mpq_class& b);

// The resolvable step at `distance`: the infimum of the greater distances in the depth
// range whose stored value differs, minus `distance`; none when no greater distance in the
// range is stored differently. Exact for the exact path; for the rounded paths every
// representable distance is tried for the first 4096 after `distance`, then a galloping
// search assumes the stored value is monotone (docs/depth.md, "Precision").
std::optional<mpq_class> step(const Setup& s, const mpq_class& distance);

}  // namespace depth
}  // namespace sightline
