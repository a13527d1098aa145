cmake_minimum_required(VERSION 3.25)
project(sightline VERSION 0.1.0 DESCRIPTION "Visibility determination that is honest about numbers" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SIGHTLINE_BUILD_CLI "Build the sightline command" ON)
option(SIGHTLINE_BUILD_TESTS "Build the tests" ON)
option(SIGHTLINE_BUILD_BENCH "Build the benchmarks" ON)
option(SIGHTLINE_BUILD_EXAMPLES "Build the examples" ON)
option(SIGHTLINE_BUILD_PEERS "Build the peer subjects: widely used libraries as fuzz subjects (docs/peers.md)" ON)
option(SIGHTLINE_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SIGHTLINE_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)
option(SIGHTLINE_FILTER_STATS "Count every filtered predicate call, not only the fallbacks" OFF)

include(GNUInstallDirs)
include(cmake/SightlineDependencies.cmake)

if(SIGHTLINE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_options(-Wall -Wextra)

# --- The header-only library -------------------------------------------------------------
# Consumers write #include <sightline/...>. In the tree, build/include/sightline/<layer> are
# links to the layer folders at the top of the repository; installed, they are copies.
set(SIGHTLINE_LAYERS predicates geom fuzz)
set(SIGHTLINE_BUILD_INCLUDE ${CMAKE_BINARY_DIR}/include)
file(MAKE_DIRECTORY ${SIGHTLINE_BUILD_INCLUDE}/sightline)
foreach(layer IN LISTS SIGHTLINE_LAYERS)
  if(NOT EXISTS ${SIGHTLINE_BUILD_INCLUDE}/sightline/${layer})
    file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${layer} ${SIGHTLINE_BUILD_INCLUDE}/sightline/${layer} SYMBOLIC)
  endif()
endforeach()

add_library(sightline INTERFACE)
add_library(sightline::sightline ALIAS sightline)
target_include_directories(sightline INTERFACE
  $<BUILD_INTERFACE:${SIGHTLINE_BUILD_INCLUDE}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(sightline INTERFACE cxx_std_20)
# The filters' error bounds assume no silent a*b+c -> fma contraction (GCC contracts by default).
target_compile_options(sightline INTERFACE $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>)
# No flag works around GCC 12.2's SLP-vectorizer miscompilation of inline double -> float ->
# double round trips: the code that rounds meshes and cases to floats calls the out-of-line
# to_float_grid (fuzz/float_grid.hpp); tests/fuzz/meshes_test.cpp fails on a build that
# drops conversions.
target_link_libraries(sightline INTERFACE PkgConfig::SL_GMPXX PkgConfig::SL_GMP PkgConfig::SL_MPFR)
if(SIGHTLINE_FILTER_STATS)
  target_compile_definitions(sightline INTERFACE SIGHTLINE_FILTER_STATS)
endif()

# --- Parts ---------------------------------------------------------------------------------
if(SIGHTLINE_BUILD_CLI OR SIGHTLINE_BUILD_TESTS OR SIGHTLINE_BUILD_BENCH OR SIGHTLINE_FUZZERS)
  add_subdirectory(fuzz)  # the differential engine
endif()
if(SIGHTLINE_BUILD_CLI OR SIGHTLINE_BUILD_TESTS OR SIGHTLINE_BUILD_BENCH)
  add_subdirectory(cli)  # render_bench runs the render command's pipeline
endif()
if(SIGHTLINE_BUILD_PEERS)
  add_subdirectory(peers)  # before tests: the peer tests run the peer programs
endif()
if(SIGHTLINE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SIGHTLINE_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(SIGHTLINE_BUILD_BENCH)
  add_subdirectory(bench)  # after examples: the subject throughput bench runs an example program
endif()

# --- Install and package -------------------------------------------------------------------
install(TARGETS sightline EXPORT sightlineTargets)
foreach(layer IN LISTS SIGHTLINE_LAYERS)
  install(DIRECTORY ${layer}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sightline/${layer}
          FILES_MATCHING PATTERN "*.hpp"
          # The differential engine is internal to the build (it needs nlohmann-json and CGAL),
          # and so is the occlusion oracle, which reads the engine's scenes.
          PATTERN "engine" EXCLUDE PATTERN "ops" EXCLUDE PATTERN "targets" EXCLUDE PATTERN "corpus" EXCLUDE
          PATTERN "occlusion_oracle.hpp" EXCLUDE)
endforeach()
install(EXPORT sightlineTargets NAMESPACE sightline:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sightline)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/sightlineConfig.cmake.in ${CMAKE_BINARY_DIR}/sightlineConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sightline)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/sightlineConfigVersion.cmake COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_BINARY_DIR}/sightlineConfig.cmake ${CMAKE_BINARY_DIR}/sightlineConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sightline)
