// The indoor scenes `sightline pvs` and `sightline render --portals` read: an OBJ file whose
// groups name walls, mirrors and detail objects (fuzz/engine/indoor_scene.hpp), or a JSON
// file holding the portal ops' keys ("scene", and optionally "bounds", "mirrors",
// "details"; an "op" key is ignored, so a saved eval request will do).
#pragma once

#include <array>
#include <string>
#include <vector>

#include <gmpxx.h>

#include <sightline/fuzz/engine/indoor_scene.hpp>
#include <sightline/fuzz/engine/json_io.hpp>
#include <sightline/geom/portal/sectors.hpp>

namespace sightline {

struct IndoorInput {
  io::IndoorScene scene;
  std::array<std::vector<mpq_class>, 2> bounds;  // as given, or the box of the walls
};

// Throws what read_indoor_scene throws for OBJ files; for JSON files Error(io_error) when
// unreadable or not JSON, and the ops' typed errors for bad keys (a mirror index that is
// not a wall's is bad_argument). Any other extension is io_error.
IndoorInput read_indoor_input(const std::string& path);

// The sectors of the walls (mirrors among them) in the bounds, under kernel k.
template <class K>
Sectors<K> indoor_sectors(const K& k, const IndoorInput& in) {
  io::Converter<K> conv{k};
  const Box3<typename K::FT> box{conv.point3(in.bounds[0]), conv.point3(in.bounds[1])};
  return Sectors<K>(k, io::to_kernel(conv, in.scene.walls), box);
}

}  // namespace sightline
