# The sightline command run as a user runs it: a process, standard input and output, files.
sightline_add_test(cli_test SOURCES cli_test.cpp)
target_compile_definitions(cli_test PRIVATE SIGHTLINE_CLI="$<TARGET_FILE:sightline_cli>" SIGHTLINE_VERSION="${PROJECT_VERSION}")
add_dependencies(cli_test sightline_cli)
# The report's pieces, in process.
sightline_add_test(heat_map_test SOURCES heat_map_test.cpp LIBS sightline_cli_support)
# The indoor scenes of sightline pvs and render --portals, in process.
sightline_add_test(indoor_input_test SOURCES indoor_input_test.cpp LIBS sightline_cli_support)
target_compile_definitions(indoor_input_test PRIVATE SIGHTLINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# render --visible-only's exact regions, judged by the test's own exact slab reference.
sightline_add_test(visible_regions_test SOURCES visible_regions_test.cpp LIBS sightline_cli_support)
find_program(CHROMIUM NAMES chromium chromium-browser)
if(CHROMIUM)
  add_executable(report_browser_test report_browser_test.cpp)
  target_link_libraries(report_browser_test PRIVATE GTest::gtest_main)
  target_compile_definitions(report_browser_test PRIVATE SIGHTLINE_CLI="$<TARGET_FILE:sightline_cli>" CHROMIUM="${CHROMIUM}")
  add_dependencies(report_browser_test sightline_cli)
  gtest_discover_tests(report_browser_test TEST_PREFIX browser. DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endif()
# sightline render: the SVG parsed with tinyxml2, rasterized with rsvg-convert, its pixels
# checked against exact ray casts.
if(SL_TINYXML2_FOUND)
  find_program(RSVG_CONVERT rsvg-convert)
  sightline_add_test(render_test SOURCES render_test.cpp LIBS PkgConfig::SL_TINYXML2 PNG::PNG)
  target_compile_definitions(render_test PRIVATE SIGHTLINE_CLI="$<TARGET_FILE:sightline_cli>"
    SIGHTLINE_SCENES="${PROJECT_SOURCE_DIR}/docs/bsp" RSVG_CONVERT="${RSVG_CONVERT}")
  add_dependencies(render_test sightline_cli)
  # render --aa: seams counted, blends judged by the test's own clipping, schemes measured.
  sightline_add_test(antialias_test SOURCES antialias_test.cpp LIBS PkgConfig::SL_TINYXML2 PNG::PNG)
  target_compile_definitions(antialias_test PRIVATE SIGHTLINE_CLI="$<TARGET_FILE:sightline_cli>")
  add_dependencies(antialias_test sightline_cli)
  # sightline pvs: the printed set against the exact pvs op, the top view parsed.
  sightline_add_test(pvs_command_test SOURCES pvs_command_test.cpp LIBS PkgConfig::SL_TINYXML2 nlohmann_json::nlohmann_json)
  target_compile_definitions(pvs_command_test PRIVATE SIGHTLINE_CLI="$<TARGET_FILE:sightline_cli>" SIGHTLINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(pvs_command_test sightline_cli)
  # render --portals: every pixel centre judged by the exact ray oracle.
  sightline_add_test(portal_picture_test SOURCES portal_picture_test.cpp LIBS PkgConfig::SL_TINYXML2 sightline_engine)
  target_compile_definitions(portal_picture_test PRIVATE SIGHTLINE_CLI="$<TARGET_FILE:sightline_cli>" SIGHTLINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(portal_picture_test sightline_cli)
  # render --lines: every segment's midpoint judged by an exact ray cast.
  sightline_add_test(hidden_lines_test SOURCES hidden_lines_test.cpp LIBS PkgConfig::SL_TINYXML2)
  target_compile_definitions(hidden_lines_test PRIVATE SIGHTLINE_CLI="$<TARGET_FILE:sightline_cli>")
  add_dependencies(hidden_lines_test sightline_cli)
endif()
# The report's Libraries section, measured with one peer subject (peers/) when it is built.
if(TARGET peer_geos)
  target_compile_definitions(cli_test PRIVATE SIGHTLINE_TEST_PEER="$<TARGET_FILE:peer_geos>")
  add_dependencies(cli_test peer_geos)
endif()
