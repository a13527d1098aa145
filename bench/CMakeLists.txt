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

# BSP trees and depth sorts: fragments per polygon per heuristic, speed per kernel
# (bench/run_bsp.sh).
add_executable(bsp_bench bsp_bench.cpp)
target_link_libraries(bsp_bench PRIVATE sightline::sightline benchmark::benchmark)
