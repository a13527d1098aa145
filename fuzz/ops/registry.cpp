// The registry of ops, beside the ops (the engine declares ops() and includes none of them).
// Each op family adds itself here, once; eval, fuzz, the libFuzzer targets and the report
// then find it without any other change.
#include <sightline/fuzz/engine/op.hpp>
#include <sightline/fuzz/ops/predicate_ops.hpp>
#include <sightline/fuzz/ops/clip_ops.hpp>
#include <sightline/fuzz/ops/ray_ops.hpp>
#include <sightline/fuzz/ops/bsp_ops.hpp>
#include <sightline/fuzz/ops/depth_ops.hpp>
#include <sightline/fuzz/ops/coverage_ops.hpp>
#include <sightline/fuzz/ops/raster_ops.hpp>
#include <sightline/fuzz/ops/portal_ops.hpp>
#include <sightline/predicates/error.hpp>

namespace sightline {

const std::vector<OpPtr>& ops() {
  static const std::vector<OpPtr> all = [] {
    std::vector<OpPtr> v;
    add_predicate_ops(v);
    add_clip_ops(v);
    add_ray_ops(v);
    add_bsp_ops(v);
    add_depth_ops(v);
    add_coverage_ops(v);
    add_raster_ops(v);
    add_portal_ops(v);
    return v;
  }();
  return all;
}

const Op& find_op(const std::string& name) {
  for (const auto& op : ops())
    if (op->name() == name) return *op;
  std::string known;
  for (const auto& op : ops()) known += (known.empty() ? "" : ", ") + op->name();
  throw Error(ErrorCode::unknown_op, "unknown op \"" + name + "\"; ops are kernels, " + known);
}

}  // namespace sightline
