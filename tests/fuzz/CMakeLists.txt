# Tests for fuzz/ (see tests/CMakeLists.txt for sightline_add_test).
