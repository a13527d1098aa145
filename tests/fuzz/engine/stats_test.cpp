// fuzz/engine/stats.hpp: Wilson 95 % intervals.
#include <gtest/gtest.h>

#include <sightline/fuzz/engine/stats.hpp>

namespace sightline {
namespace {

TEST(Wilson, KnownValuesAndEdges) {
  const Interval a = wilson95(10, 100);  // reference values: 0.0552, 0.1744
  EXPECT_NEAR(a.rate, 0.1, 1e-12);
  EXPECT_NEAR(a.low, 0.05523, 1e-4);
  EXPECT_NEAR(a.high, 0.17437, 1e-4);
  const Interval z = wilson95(0, 1000000);
  EXPECT_EQ(z.low, 0.0);
  EXPECT_NEAR(z.high, 3.84e-6, 1e-7);  // about z^2 / n
  EXPECT_EQ(wilson95(7, 7).high, 1.0);
  EXPECT_EQ(wilson95(0, 0).high, 1.0);  // nothing measured: anything is possible
}

}  // namespace
}  // namespace sightline
