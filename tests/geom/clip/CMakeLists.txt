# Tests for geom/clip/ and geom/polygon.hpp (issue 5: clipping and culling).
sightline_add_test(geom_clip_sutherland_hodgman_test SOURCES sutherland_hodgman_test.cpp)
