# Peer subjects (docs/peers.md): programs that answer eval requests with a widely used
# library, so that `sightline fuzz --subject` and `sightline report` judge the library on
# the same cases as the built-in kernels. Each peer is built only when its Debian package is
# present (.ci/install-deps.sh installs them all); SIGHTLINE_PEERS lists the ones built, as
# `name|op,op|program` entries, for the report and the tests.
set(SIGHTLINE_PEERS "")
set(SIGHTLINE_PEER_TARGETS "")

function(sightline_peer target name ops source)
  add_executable(${target} ${source})
  target_link_libraries(${target} PRIVATE nlohmann_json::nlohmann_json ${ARGN})
  # Each library is measured as its users ship it, a release build, in every tree: without
  # this the sanitized (non-NDEBUG) tree would enable CGAL's and Boost's debug-only
  # precondition checks and measure a different program.
  target_compile_definitions(${target} PRIVATE NDEBUG CGAL_NDEBUG)
  set_property(DIRECTORY ${PROJECT_SOURCE_DIR} APPEND PROPERTY SIGHTLINE_PEER_LIST "${name}|${ops}|$<TARGET_FILE:${target}>")
  set_property(DIRECTORY ${PROJECT_SOURCE_DIR} APPEND PROPERTY SIGHTLINE_PEER_TARGET_LIST ${target})
endfunction()

# clip2d: Clipper 1 (libpolyclipping-dev), Boost.Geometry (libboost-dev), GEOS's C API
# (libgeos-dev), CGAL's 2D Booleans (libcgal-dev).
pkg_check_modules(SL_POLYCLIPPING IMPORTED_TARGET polyclipping)
if(SL_POLYCLIPPING_FOUND)
  sightline_peer(peer_clipper clipper clip2d clip2d/clipper_subject.cpp PkgConfig::SL_POLYCLIPPING)
endif()
find_package(Boost 1.74 QUIET)
if(Boost_FOUND)
  sightline_peer(peer_boost_geometry boost-geometry clip2d clip2d/boost_geometry_subject.cpp Boost::headers)
endif()
find_package(GEOS 3.11 CONFIG QUIET)
if(GEOS_FOUND)
  sightline_peer(peer_geos geos clip2d clip2d/geos_subject.cpp GEOS::geos_c)
endif()
if(CGAL_FOUND)
  sightline_peer(peer_cgal_booleans cgal-booleans clip2d clip2d/cgal_subject.cpp CGAL::CGAL)
endif()

# The ray ops: Embree 3 (libembree-dev) for ray_triangle, first_hit and the crossing counts;
# CGAL's segment-triangle tests for visible.
find_package(embree 3 CONFIG QUIET)
if(embree_FOUND)
  sightline_peer(peer_embree embree ray_triangle,first_hit,depth_complexity,leak_moller_trumbore,leak_watertight,leak_exact ray/embree_subject.cpp embree)
endif()
if(CGAL_FOUND)
  sightline_peer(peer_cgal_visible cgal-segment-triangle visible ray/cgal_visible_subject.cpp CGAL::CGAL)
endif()

# painter: matplotlib's mplot3d sort (python3-matplotlib), a Python program run as it is,
# by the Debian interpreter its shebang names.
execute_process(COMMAND /usr/bin/python3 -c "import mpl_toolkits.mplot3d" RESULT_VARIABLE mplot3d_missing OUTPUT_QUIET ERROR_QUIET)
if(mplot3d_missing EQUAL 0)
  set_property(DIRECTORY ${PROJECT_SOURCE_DIR} APPEND PROPERTY SIGHTLINE_PEER_LIST "mplot3d|painter|${CMAKE_CURRENT_SOURCE_DIR}/painter/mplot3d_subject.py")
  set(SIGHTLINE_MPLOT3D_PEER ${CMAKE_CURRENT_SOURCE_DIR}/painter/mplot3d_subject.py PARENT_SCOPE)
endif()

get_property(peers DIRECTORY ${PROJECT_SOURCE_DIR} PROPERTY SIGHTLINE_PEER_LIST)
get_property(peer_targets DIRECTORY ${PROJECT_SOURCE_DIR} PROPERTY SIGHTLINE_PEER_TARGET_LIST)
set(SIGHTLINE_PEERS "${peers}" PARENT_SCOPE)
set(SIGHTLINE_PEER_TARGETS "${peer_targets}" PARENT_SCOPE)
message(STATUS "sightline peers: ${peer_targets}")
# The manifest `sightline report` reads (its Libraries section): one `name|ops|program` a line.
string(REPLACE ";" "\n" manifest "${peers}")
file(GENERATE OUTPUT ${PROJECT_BINARY_DIR}/peers/peers.txt CONTENT "${manifest}\n")
