#include <sightline/geom/portal/pvs.hpp>
#include <gtest/gtest.h>
TEST(Pvs, Placeholder) {}
