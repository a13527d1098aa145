# Tests for geom/clip/ and geom/polygon.hpp (issue 5: clipping and culling).
sightline_add_test(geom_clip_sutherland_hodgman_test SOURCES sutherland_hodgman_test.cpp)
sightline_add_test(geom_clip_near_plane_test SOURCES near_plane_test.cpp)
sightline_add_test(geom_clip_frustum_clip_test SOURCES frustum_clip_test.cpp)
sightline_add_test(geom_clip_frustum_cull_test SOURCES frustum_cull_test.cpp)
sightline_add_test(geom_clip_backface_test SOURCES backface_test.cpp)
sightline_add_test(geom_clip_backface_cull_test SOURCES backface_cull_test.cpp)
