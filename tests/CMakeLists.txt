# Tests mirror the source tree: tests/predicates/X_test.cpp tests predicates/X.hpp, and so on.
# sightline_add_test(name SOURCES a.cpp ... [CGAL] [LIBS ...]) builds one GoogleTest program
# and registers its tests with CTest (gtest_discover_tests).
include(GoogleTest)

function(sightline_add_test name)
  cmake_parse_arguments(ARG "CGAL" "ENVIRONMENT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE sightline::sightline GTest::gtest_main rapidcheck rapidcheck_gtest ${ARG_LIBS})
  if(ARG_CGAL)
    target_link_libraries(${name} PRIVATE CGAL::CGAL)
  endif()
  if(ARG_ENVIRONMENT)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ENVIRONMENT "${ARG_ENVIRONMENT}")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endif()
endfunction()

add_subdirectory(predicates)
add_subdirectory(geom)
add_subdirectory(fuzz)
add_subdirectory(cli)
if(SIGHTLINE_BUILD_PEERS AND TARGET sightline_engine)
  add_subdirectory(peers)
endif()

# Every header that `cmake --install` installs, in one translation unit (the consumer
# project in tests/consumer does the same against the installed copy).
include(${PROJECT_SOURCE_DIR}/cmake/SightlineAllHeaders.cmake)
sightline_all_headers(all_headers_test ${SIGHTLINE_BUILD_INCLUDE})
add_test(NAME AllHeaders.OneTranslationUnit COMMAND all_headers_test)
