# Fails unless docs/api.md quotes every example program of examples/api/ verbatim, so the
# page's code is the code CI builds and runs.
#   cmake -DDOC=docs/api.md -DSOURCES="a.cpp;b.cpp" -P check_doc.cmake
file(READ "${DOC}" doc)
foreach(source IN LISTS SOURCES)
  file(READ "${source}" code)
  string(FIND "${doc}" "```cpp\n${code}```" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${DOC} does not quote ${source} verbatim in a ```cpp block: update the page")
  endif()
endforeach()
message(STATUS "${DOC} quotes all ${SOURCES}")
