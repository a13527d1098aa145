# Benchmarks (Google Benchmark). They report ratios measured in one run: every kernel
# against naive double on the same inputs, and against CGAL Epick/Epeck as peers.
#
#   predicates_bench                       plain Google Benchmark output
#   predicates_bench --sightline_table     ... then a markdown table of ratios (see
#                                          run_predicates.sh, which picks the settings)

string(TOUPPER "${CMAKE_BUILD_TYPE}" _sl_bench_build_type)
set(_sl_bench_flags "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_sl_bench_build_type}}")
string(STRIP "${_sl_bench_flags}" _sl_bench_flags)

add_executable(predicates_bench predicates_bench.cpp)
target_link_libraries(predicates_bench PRIVATE sightline::sightline CGAL::CGAL benchmark::benchmark)
# So that the table can say how it was built.
target_compile_definitions(predicates_bench PRIVATE
  SIGHTLINE_BENCH_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  SIGHTLINE_BENCH_CXX_FLAGS="${_sl_bench_flags}")

# Differential-campaign throughput (orient2d cases per second per core, double against
# the exact answer, generation included). Target: >= 2 million.
add_executable(fuzz_throughput_bench fuzz_throughput_bench.cpp)
target_link_libraries(fuzz_throughput_bench PRIVATE sightline_engine benchmark::benchmark)
if(TARGET example_orient2d_subject)
  target_compile_definitions(fuzz_throughput_bench PRIVATE SIGHTLINE_ORIENT2D_SUBJECT="$<TARGET_FILE:example_orient2d_subject>")
  add_dependencies(fuzz_throughput_bench example_orient2d_subject)
endif()

# 2D clipping: sightline's Sutherland–Hodgman under every kernel against Clipper 1,
# Boost.Geometry and CGAL's exact Boolean operations (peers for the benchmark only).
pkg_check_modules(SL_POLYCLIPPING IMPORTED_TARGET polyclipping)
if(SL_POLYCLIPPING_FOUND)
  add_executable(clip_bench clip_bench.cpp)
  target_link_libraries(clip_bench PRIVATE sightline::sightline CGAL::CGAL benchmark::benchmark PkgConfig::SL_POLYCLIPPING)
  target_compile_definitions(clip_bench PRIVATE
    SIGHTLINE_BENCH_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
    SIGHTLINE_BENCH_CXX_FLAGS="${_sl_bench_flags}")
else()
  message(STATUS "polyclipping (libpolyclipping-dev) not found: clip_bench is not built")
endif()

# Rays: leak, self-hit, offset and gap counts (--sightline_measure) and costs, with Embree 3
# in robust mode as the peer when it is installed (bench only: the library does not use it).
add_executable(ray_bench ray_bench.cpp)
target_link_libraries(ray_bench PRIVATE sightline::sightline benchmark::benchmark)
find_package(embree 3 QUIET)
if(embree_FOUND)
  target_compile_definitions(ray_bench PRIVATE SIGHTLINE_HAVE_EMBREE=1)
  target_link_libraries(ray_bench PRIVATE embree)
endif()
# BSP trees and depth sorts: fragments per polygon per heuristic, speed per kernel, with
# CGAL Epeck on the same algorithm bodies (bench/run_bsp.sh).
add_executable(bsp_bench bsp_bench.cpp)
target_link_libraries(bsp_bench PRIVATE sightline::sightline CGAL::CGAL benchmark::benchmark)
# Indirect predicates on implicit points (predicates/indirect.hpp) against naive double on
# rounded constructed points and against exact GMP construction; prints a ratio table.
add_executable(indirect_bench indirect_bench.cpp)
target_link_libraries(indirect_bench PRIVATE sightline::sightline benchmark::benchmark)
# sightline render's ordering at 10^5 triangles: cull + bsp (sampled split choice) against
# cull + painter, time and peak heap, ratios in one run; and the whole command on a 20k
# terrain: --visible-only's SVG against painter's (size and time).
add_executable(render_bench render_bench.cpp)
target_link_libraries(render_bench PRIVATE sightline::sightline sightline_cli_support benchmark::benchmark)
# The depth buffer (issue 12): filtered against naive float edge functions rasterizing 10^5
# small triangles at 1024^2, and a BVH queried hierarchically against the HZB against every
# node's box tested at full resolution; the ratio table at the end (docs/depth.md, "Speed").
add_executable(depth_bench depth_bench.cpp)
target_link_libraries(depth_bench PRIVATE sightline::sightline benchmark::benchmark)

# Whole-picture coverage (issue 18): exact coverage of a 1024² picture of 10⁴ regions against
# 16× SSAA of the same picture, same kernel, same run; prints the ratio (target <= 10).
add_executable(coverage_bench coverage_bench.cpp)
target_link_libraries(coverage_bench PRIVATE sightline::sightline benchmark::benchmark)

# Sectors and the PVS of every sector of a 10 × 10 grid of rooms per kernel, against the
# brute-force exact sampling that judges the pvs op (docs/portals.md).
add_executable(portal_bench portal_bench.cpp)
target_link_libraries(portal_bench PRIVATE sightline::sightline benchmark::benchmark)
