// fuzz/engine/shrink.cpp: shrinking keeps the failure and lowers the complexity.
#include <gtest/gtest.h>

#include <sightline/fuzz/engine/shrink.hpp>

namespace sightline {
namespace {

TEST(Shrink, ComplexityCountsBitsAndExponents) {
  EXPECT_EQ(case_complexity({0.0, 0.0}), 0.0);
  EXPECT_LT(case_complexity({1.0}), case_complexity({1.5}));
  EXPECT_LT(case_complexity({1.0}), case_complexity({0x1p-40}));
}

TEST(Shrink, KeepsTheKettnerFailure) {
  // A double sign flip on float coordinates (found by sightline fuzz), then shrunk.
  const Op& op = find_op("orient2d");
  std::vector<double> c = {0x1.9p-37, 0x1.f3fep-38, 0x1.bp+10, 0x1.0ep+10, 0x1.9p+1, 0x1.f4p+0};
  std::uint32_t mask = 0;
  const KernelSpec dbl = parse_kernel("double");
  op.differential(dbl, c.data(), 1, &mask);
  ASSERT_NE(mask, 0u);
  const auto s = shrink_case(op, dbl, mask, c);
  std::uint32_t after = 0;
  op.differential(dbl, s.data(), 1, &after);
  EXPECT_NE(after & mask, 0u);
  EXPECT_LE(case_complexity(s), case_complexity(c));
}

}  // namespace
}  // namespace sightline
