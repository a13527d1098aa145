// The generators' scenes (fuzz/bsp_scenes.hpp) as exact scenes, for the depth-sort tests.
#pragma once

#include <gmpxx.h>

#include <sightline/fuzz/bsp_scenes.hpp>
#include <sightline/geom/scene.hpp>

namespace sightline::test {

inline Scene<mpq_class> to_scene(const gen::ScenePoints& s) {
  Scene<mpq_class> out;
  for (const auto& poly : s) {
    Polygon3<mpq_class> p;
    for (const auto& v : poly) p.push_back({mpq_class(v[0]), mpq_class(v[1]), mpq_class(v[2])});
    out.polygons.push_back(p);
  }
  return out;
}

}  // namespace sightline::test
