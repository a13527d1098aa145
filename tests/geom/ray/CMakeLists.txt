# Tests for geom/ray/: the ray/triangle methods, scene queries (array scan and BVH) and
# bumping policies.
sightline_add_test(geom_ray_triangle_test SOURCES ray_triangle_test.cpp)
sightline_add_test(geom_ray_scene_queries_test SOURCES scene_queries_test.cpp)
sightline_add_test(geom_ray_bump_test SOURCES bump_test.cpp)
sightline_add_test(geom_ray_bvh_test SOURCES bvh_test.cpp)
