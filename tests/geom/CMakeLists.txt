# Tests for geom/ (see tests/CMakeLists.txt for sightline_add_test).
add_subdirectory(kernel)
sightline_add_test(geom_point_test SOURCES point_test.cpp)
sightline_add_test(geom_cut_test SOURCES cut_test.cpp)
add_subdirectory(clip)
add_subdirectory(ray)
sightline_add_test(geom_bsp_tree_test SOURCES bsp/bsp_tree_test.cpp)
sightline_add_test(geom_segment_bsp_test SOURCES bsp/segment_bsp_test.cpp)
sightline_add_test(geom_depth_sort_test SOURCES depth_sort/newell_test.cpp depth_sort/paint_order_test.cpp)
