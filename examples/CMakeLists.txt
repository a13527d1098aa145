# Examples: small programs, each teaching one failure mode next to its exact twin. They use
# only the public headers (#include <sightline/...>) and sightline::sightline.
if(NOT TARGET PNG::PNG)
  find_package(PNG REQUIRED)
endif()

# orientation_map [out.png]: Kettner et al.'s orientation map for float, double and filtered.
add_executable(example_orientation_map orientation_map.cpp)
set_target_properties(example_orientation_map PROPERTIES OUTPUT_NAME orientation_map)
target_link_libraries(example_orientation_map PRIVATE sightline::sightline PNG::PNG)

# surprising_orientation: one triangle, three answers from double; exact from filtered.
add_executable(example_surprising_orientation surprising_orientation.cpp)
set_target_properties(example_surprising_orientation PROPERTIES OUTPUT_NAME surprising_orientation)
target_link_libraries(example_surprising_orientation PRIVATE sightline::sightline)

# Both exit non-zero if the filtered kernel ever disagrees with the exact one.
add_test(NAME example.orientation_map
         COMMAND example_orientation_map ${CMAKE_CURRENT_BINARY_DIR}/orientation-map.png)
add_test(NAME example.surprising_orientation COMMAND example_surprising_orientation)

# property_test: RapidCheck with sightline's generators against your own predicate.
if(TARGET rapidcheck OR SIGHTLINE_BUILD_TESTS)
  if(NOT TARGET rapidcheck)
    find_package(rapidcheck REQUIRED)
  endif()
  add_executable(example_property_test property_test.cpp)
  set_target_properties(example_property_test PROPERTIES OUTPUT_NAME property_test)
  target_link_libraries(example_property_test PRIVATE sightline::sightline rapidcheck)
  add_test(NAME example.property_test COMMAND example_property_test)
endif()

# shadow_acne [out.png]: a sphere on a plane, shadow rays under each bumping policy, float
# and double side by side (docs/shadow-acne.png).
add_executable(example_shadow_acne shadow_acne.cpp)
set_target_properties(example_shadow_acne PROPERTIES OUTPUT_NAME shadow_acne)
target_link_libraries(example_shadow_acne PRIVATE sightline::sightline PNG::PNG)

# The programs of docs/api.md: each runs as a test and exits non-zero when its exact result
# is wrong; example.api.doc checks that the page quotes every one of them verbatim.
set(SIGHTLINE_API_EXAMPLES clip_polygon paint_order watertight_ray)
set(api_sources)
foreach(name IN LISTS SIGHTLINE_API_EXAMPLES)
  add_executable(example_api_${name} api/${name}.cpp)
  target_link_libraries(example_api_${name} PRIVATE sightline::sightline)
  add_test(NAME example.api.${name} COMMAND example_api_${name})
  list(APPEND api_sources ${CMAKE_CURRENT_SOURCE_DIR}/api/${name}.cpp)
endforeach()
if(TARGET GTest::gtest_main)
  add_executable(example_api_predicate_campaign_test api/predicate_campaign_test.cpp)
  target_link_libraries(example_api_predicate_campaign_test PRIVATE sightline::sightline GTest::gtest_main)
  add_test(NAME example.api.predicate_campaign_test COMMAND example_api_predicate_campaign_test)
  list(APPEND api_sources ${CMAKE_CURRENT_SOURCE_DIR}/api/predicate_campaign_test.cpp)
endif()
add_test(NAME example.api.doc
         COMMAND ${CMAKE_COMMAND} -DDOC=${PROJECT_SOURCE_DIR}/docs/api.md "-DSOURCES=${api_sources}"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/api/check_doc.cmake)

# Subjects (docs/subjects.md): a C++ program that answers orient2d eval lines, and a unit test
# that fuzzes an implementation with sightline::fuzz::check. Both need the in-tree engine.
if(TARGET sightline_engine)
  add_executable(example_orient2d_subject subjects/orient2d_subject.cpp)
  set_target_properties(example_orient2d_subject PROPERTIES OUTPUT_NAME orient2d_subject)
  target_link_libraries(example_orient2d_subject PRIVATE nlohmann_json::nlohmann_json)
  if(TARGET GTest::gtest_main)
    add_executable(example_check_test subjects/check_test.cpp)
    target_link_libraries(example_check_test PRIVATE sightline_engine GTest::gtest_main)
    add_test(NAME example.check_test COMMAND example_check_test)
  endif()
endif()
