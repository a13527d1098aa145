// fuzz/float_grid.hpp: to_float_grid rounds to the nearest float (ties to even), also for
// every coordinate in the loop shape GCC 12.2's SLP vectorizer miscompiled when the round
// trip was written inline (Meshes.CoordinatesAreFloats is the test that caught that in
// meshes::round_to_float), and is_float agrees with a reference through a volatile float.
#include <sightline/fuzz/float_grid.hpp>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

namespace sightline {
namespace {

double reference(double x) {
  volatile float f = static_cast<float>(x);
  return static_cast<double>(f);
}

TEST(FloatGrid, RoundsToNearestFloat) {
  EXPECT_EQ(to_float_grid(1.0 + 0x1p-24), 1.0);                 // a tie, to even
  EXPECT_EQ(to_float_grid(1.0 + 0x1p-23 + 0x1p-24), 1.0 + 0x1p-22);  // a tie, to even (up)
  EXPECT_EQ(to_float_grid(1.0 + 0x1p-24 + 0x1p-40), 1.0 + 0x1p-23);  // above the tie
  EXPECT_EQ(to_float_grid(0.1), static_cast<double>(0.1f));
  EXPECT_FALSE(is_float(0.1));
  EXPECT_TRUE(is_float(0.1f));
  EXPECT_TRUE(is_float(0x1p-149));  // the smallest subnormal float
}

// Every coordinate of every point, in the loop that was miscompiled.
TEST(FloatGrid, EveryCoordinateOfAnArrayLoop) {
  std::vector<std::array<double, 3>> points;
  for (int i = 0; i < 64; ++i) points.push_back({1.0 / (i + 3), -1.0 / (i + 7), 1.0 / (i + 11)});
  const auto before = points;
  for (auto& p : points)
    for (double& c : p) c = to_float_grid(c);
  int wrong = 0;
  for (std::size_t i = 0; i < points.size(); ++i)
    for (int j = 0; j < 3; ++j) wrong += points[i][j] != reference(before[i][j]);
  EXPECT_EQ(wrong, 0);
}

}  // namespace
}  // namespace sightline
