# The sightline command: eval, fuzz, fuzz merge, report, render, pvs.
add_library(sightline_cli_support STATIC png.cpp report.cpp heat_map.cpp fuzz_command.cpp table.cpp render.cpp antialias.cpp visible_regions.cpp hidden_lines.cpp progress.cpp usage.cpp depth_command.cpp coverage_tables.cpp zbuffer_image.cpp pvs_command.cpp indoor_input.cpp portal_picture.cpp)
target_include_directories(sightline_cli_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The peer subjects' manifest (peers/CMakeLists.txt): the report's Libraries section.
if(SIGHTLINE_BUILD_PEERS)
  target_compile_definitions(sightline_cli_support PRIVATE SIGHTLINE_PEERS_MANIFEST="${PROJECT_BINARY_DIR}/peers/peers.txt")
endif()
# cairo (Debian libcairo2-dev) writes render's .png and .pdf; SVG is sightline's own writer.
pkg_check_modules(SL_CAIRO REQUIRED IMPORTED_TARGET cairo)
target_link_libraries(sightline_cli_support PUBLIC sightline_indoor_io sightline_engine PNG::PNG CLI11::CLI11 PkgConfig::SL_CAIRO)

add_executable(sightline_cli main.cpp)
set_target_properties(sightline_cli PROPERTIES OUTPUT_NAME sightline)
target_link_libraries(sightline_cli PRIVATE sightline_cli_support CLI11::CLI11)
target_compile_definitions(sightline_cli PRIVATE SIGHTLINE_VERSION="${PROJECT_VERSION}")
install(TARGETS sightline_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
