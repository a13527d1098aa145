# Tests for geom/coverage/ (issue 18: partial coverage).
sightline_add_test(geom_coverage_pixel_coverage_test SOURCES pixel_coverage_test.cpp)
sightline_add_test(geom_coverage_sample_coverage_test SOURCES sample_coverage_test.cpp)
sightline_add_test(geom_coverage_resolve_test SOURCES composite_test.cpp resolve_test.cpp)
