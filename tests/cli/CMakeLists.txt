# Tests for cli/ (see tests/CMakeLists.txt for sightline_add_test).
