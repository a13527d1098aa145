# Tests for predicates/ (see tests/CMakeLists.txt for sightline_add_test).
