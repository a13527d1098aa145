# The peer subjects (peers/) on bounded campaigns: each runs through `sightline fuzz`'s engine
# on a few hundred clip2d cases, and a known counterexample per library is judged wrong and
# checked wrong independently. Only the peers that were built are tested.
set(peer_defs "")
foreach(target IN LISTS SIGHTLINE_PEER_TARGETS)
  string(TOUPPER ${target} macro)
  list(APPEND peer_defs "SIGHTLINE_${macro}=\"$<TARGET_FILE:${target}>\"")
endforeach()
if(peer_defs)
  sightline_add_test(clip2d_peers_test SOURCES clip2d/clip2d_peers_test.cpp LIBS sightline_engine)
  target_compile_definitions(clip2d_peers_test PRIVATE ${peer_defs})
  add_dependencies(clip2d_peers_test ${SIGHTLINE_PEER_TARGETS})
endif()
if(TARGET peer_embree OR TARGET peer_cgal_visible)
  sightline_add_test(ray_peers_test SOURCES ray/ray_peers_test.cpp LIBS sightline_engine)
  target_compile_definitions(ray_peers_test PRIVATE ${peer_defs})
  add_dependencies(ray_peers_test ${SIGHTLINE_PEER_TARGETS})
endif()
