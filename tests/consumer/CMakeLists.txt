# A separate project that uses the installed package, as a user's project would: a small
# program, and every installed header included in one translation unit.
cmake_minimum_required(VERSION 3.25)
project(sightline_consumer LANGUAGES CXX)
find_package(sightline CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE sightline::sightline)
include(${CMAKE_CURRENT_LIST_DIR}/../../cmake/SightlineAllHeaders.cmake)
get_target_property(_sl_include sightline::sightline INTERFACE_INCLUDE_DIRECTORIES)
list(GET _sl_include 0 _sl_include)
sightline_all_headers(consumer_all_headers ${_sl_include})
