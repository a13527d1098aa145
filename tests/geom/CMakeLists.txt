# Tests for geom/ (see tests/CMakeLists.txt for sightline_add_test).
add_subdirectory(kernel)
