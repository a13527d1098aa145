// A unit test that fuzzes your own orient2d with sightline::fuzz::check (docs/subjects.md):
// the naive double determinant fails on near-degenerate input, the exact one does not.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include <gmpxx.h>

#include <sightline/fuzz/engine/check.hpp>

namespace {

// eval numbers are hex-float strings (exact under strtod) or JSON numbers.
double number(const nlohmann::json& x) { return x.is_string() ? std::strtod(x.get<std::string>().c_str(), nullptr) : x.get<double>(); }

// The code under test: orient2d written the usual way, in double or in exact rationals.
template <class T>
nlohmann::json my_orient2d(const nlohmann::json& request) {
  const auto& p = request.at("points");
  auto c = [&](int i, int j) { return T(number(p.at(i).at(j))); };
  const T det = (c(1, 0) - c(0, 0)) * (c(2, 1) - c(0, 1)) - (c(1, 1) - c(0, 1)) * (c(2, 0) - c(0, 0));
  return {{"ok", true}, {"sign", (det > 0) - (det < 0)}};
}

TEST(MyOrient2d, DoubleFailsOnNearDegenerateInput) {
  sightline::fuzz::CheckOptions options;
  options.cases = 20000;
  const auto result = sightline::fuzz::check("orient2d", my_orient2d<double>, options);
  EXPECT_FALSE(result.passed());
  EXPECT_GT(result.tags.count("sign-flip"), 0u);
  ASSERT_FALSE(result.minimal.empty());
  for (const auto& m : result.minimal) EXPECT_NE(m.answer.at("sign"), m.exact.at("sign")) << m.request.dump();
}

TEST(MyOrient2d, RationalsPass) {
  sightline::fuzz::CheckOptions options;
  options.cases = 20000;
  const auto result = sightline::fuzz::check("orient2d", my_orient2d<mpq_class>, options);
  EXPECT_TRUE(result.passed()) << result.failing << " failing cases";
  EXPECT_EQ(result.cases, 20000u);
}

}  // namespace
