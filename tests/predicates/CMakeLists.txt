# Tests for predicates/ (see tests/CMakeLists.txt for sightline_add_test).
sightline_add_test(predicates_filtered_test SOURCES filtered_test.cpp)
sightline_add_test(predicates_expansion_test SOURCES expansion_test.cpp)
sightline_add_test(predicates_rounding_test SOURCES rounding_test.cpp)
sightline_add_test(predicates_indirect_test SOURCES indirect_test.cpp)
sightline_add_test(predicates_box_filter_test SOURCES box_filter_test.cpp)
