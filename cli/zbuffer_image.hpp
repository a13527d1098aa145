// Polygons drawn through the depth buffer model (geom/depth/raster.hpp) as a GPU draws them:
// coverage in a chosen kernel, depth by the float32 compute path (or exactly), stored in a format and
// compared by the encoding's test; optionally the exact picture beside it (exact coverage,
// depth and storage: the polygon the exact ray through each pixel centre meets first).
// Shared by `sightline render --zbuffer` and the report's z-fighting pictures.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include <gmpxx.h>

#include <sightline/fuzz/engine/kernel_spec.hpp>
#include <sightline/fuzz/ops/raster_ops.hpp>
#include <sightline/geom/depth/encoding.hpp>
#include <sightline/predicates/depth_format.hpp>

namespace sightline {

struct ZbufferPicture {
  std::vector<long> ids;                  // row-major from the top row: the winning polygon, -1 for none
  std::optional<std::vector<long>> exact; // the exact winners, when asked for
};

// near_ > 0 and, for the finite encodings, far_ > near_ (validated by the caller); the
// infinite encodings ignore far_. exact_depth: the depth computed exactly before the format
// rounds it (storage error alone) instead of by the float32 path. Throws
// Error(limit_exceeded) beyond 2^32 sample tests.
ZbufferPicture zbuffer_picture(const std::vector<std::vector<std::array<double, 3>>>& polygons, const raster_camera::Frame& frame,
                               DepthEncoding encoding, DepthFormat format, const mpq_class& near_, const mpq_class& far_,
                               const KernelSpec& coverage, bool exact_depth, bool with_exact);

}  // namespace sightline
