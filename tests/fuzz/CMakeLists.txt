sightline_add_test(generators_test SOURCES generators_test.cpp rapidcheck_test.cpp meshes_test.cpp safe_offset_test.cpp float_grid_test.cpp)
sightline_add_test(engine_test SOURCES engine/eval_test.cpp engine/spec_op_test.cpp engine/json_io_test.cpp engine/campaign_test.cpp engine/shrink_test.cpp engine/stats_test.cpp engine/scene_io_test.cpp engine/subject_test.cpp
  LIBS sightline_engine)
target_compile_definitions(engine_test PRIVATE SIGHTLINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Indoor scene files, read with tinyobjloader: a test of its own, so that only what reads
# the format links it.
if(TARGET sightline_indoor_io)
  sightline_add_test(indoor_scene_test SOURCES engine/indoor_scene_test.cpp LIBS sightline_indoor_io)
  target_compile_definitions(indoor_scene_test PRIVATE SIGHTLINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
sightline_add_test(counterexamples_test SOURCES counterexamples_test.cpp LIBS sightline_engine)
target_compile_definitions(counterexamples_test PRIVATE SIGHTLINE_COUNTEREXAMPLES="${CMAKE_CURRENT_SOURCE_DIR}/data/counterexamples.jsonl")
sightline_add_test(clip_ops_test SOURCES ops/clip_ops_test.cpp LIBS sightline_engine)
sightline_add_test(ray_ops_test SOURCES ops/ray_ops_test.cpp LIBS sightline_engine)
sightline_add_test(bsp_ops_test SOURCES ops/bsp_ops_test.cpp LIBS sightline_engine)
sightline_add_test(portal_ops_test SOURCES ops/portal_ops_test.cpp LIBS sightline_engine)
target_compile_definitions(portal_ops_test PRIVATE SIGHTLINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
sightline_add_test(visibility_oracle_test SOURCES visibility_oracle_test.cpp)
sightline_add_test(depth_ops_test SOURCES ops/depth_ops_test.cpp LIBS sightline_engine)
sightline_add_test(raster_ops_test SOURCES ops/raster_ops_test.cpp LIBS sightline_engine)
sightline_add_test(occlusion_query_ops_test SOURCES ops/occlusion_query_ops_test.cpp LIBS sightline_engine)
target_compile_definitions(occlusion_query_ops_test PRIVATE SIGHTLINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The raster model against a real depth buffer: Mesa's software rasterizer through OSMesa
# (Debian libosmesa6-dev, which .ci/install-deps.sh installs, so CI always runs it).
pkg_check_modules(SL_OSMESA IMPORTED_TARGET osmesa)
if(SL_OSMESA_FOUND)
  # Mesa keeps a few context allocations until exit: LeakSanitizer is told to ignore them
  # (only libOSMesa's; a leak of sightline's own still fails the test).
  sightline_add_test(raster_mesa_test SOURCES ops/raster_mesa_test.cpp LIBS sightline_engine PkgConfig::SL_OSMESA
                     ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/osmesa.lsan.supp")
else()
  message(STATUS "OSMesa not found (Debian libosmesa6-dev): the raster op's comparison with Mesa is not built")
endif()
