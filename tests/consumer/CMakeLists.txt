# A separate project that uses the installed package, as a user's project would.
cmake_minimum_required(VERSION 3.25)
project(sightline_consumer LANGUAGES CXX)
find_package(sightline CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE sightline::sightline)
