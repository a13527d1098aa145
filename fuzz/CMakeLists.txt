# The differential engine (ops, campaigns, eval protocol), used by the sightline command,
# the tests and the libFuzzer targets. The generator headers beside it are header-only
# public API; this library is internal to the build.
add_library(sightline_engine STATIC
  engine/campaign.cpp
  engine/check.cpp
  engine/eval.cpp
  engine/face_triangulation.cpp
  engine/json_io.cpp
  engine/kernel_spec.cpp
  engine/mesh_io.cpp
  engine/op.cpp
  engine/request.cpp
  engine/scene_io.cpp
  engine/shrink.cpp
  engine/subject.cpp
  ops/predicate_ops.cpp
  ops/clip_ops.cpp
  ops/ray_ops.cpp
  ops/bsp_ops.cpp
  ops/depth_ops.cpp
  ops/coverage_ops.cpp
  ops/raster_ops.cpp
  ops/portal_ops.cpp
  ops/registry.cpp)
target_link_libraries(sightline_engine PUBLIC sightline::sightline nlohmann_json::nlohmann_json CGAL::CGAL Threads::Threads)

# Indoor scene files (engine/indoor_scene.hpp): the engine and tinyobjloader, for the
# sightline command and its tests only (tinyobjloader names the groups; the coordinates
# are CGAL's, so its float build is enough).
if(TARGET tinyobjloader::tinyobjloader)
  add_library(sightline_indoor_io STATIC engine/indoor_scene.cpp)
  target_link_libraries(sightline_indoor_io PUBLIC sightline_engine PRIVATE tinyobjloader::tinyobjloader)
endif()

if(SIGHTLINE_FUZZERS)
  add_subdirectory(targets)
endif()
