// geom/depth/encoding.hpp: the eight encodings against hand-derived values, the exact
// inverse, and the binary32 pipeline bit for bit.
//
// The binary32 expectations were derived by hand from the pipeline's steps (docs/depth.md),
// each rounded to nearest even: a = fl(f/(n-f)), b = fl(fn/(n-f)), z = -fl(D),
// zc = fl(fl(a z) + b), wc = fl(-z), ndc = fl(zc / wc) (signed: fl(fl(ndc/2) + 1/2)).
#include <gtest/gtest.h>

#include <bit>

#include <sightline/geom/depth/encoding.hpp>
#include <sightline/geom/kernel/exact_kernel.hpp>
#include <sightline/geom/kernel/float_kernel.hpp>

#include "../../support/test_support.hpp"

namespace sightline {
namespace {

using sltest::rational;
mpq_class q(long a, long b = 1) { return rational(a, b); }

mpq_class exact_window(DepthEncoding e, const mpq_class& n, const mpq_class& f, const mpq_class& d) {
  const ExactKernel k;
  return window_depth(k, depth_row(k, e, n, f), d);
}

std::uint32_t float32_window(DepthEncoding e, const mpq_class& n, const mpq_class& f, const mpq_class& d) {
  const FloatKernel k;
  const auto row = convert_row(k, ExactKernel{}, depth_row(ExactKernel{}, e, n, f));
  return std::bit_cast<std::uint32_t>(window_depth(k, row, k.number(d)));
}

TEST(DepthEncoding, ExactValuesMatchTheDerivedFormulas) {
  const mpq_class n = 1, f = 101;
  using E = DepthEncoding;
  // hyperbolic f (D - n) / (D (f - n)): 0 at n, 1 at f, 9/10 at 101/11 (exercise 36.4).
  EXPECT_EQ(exact_window(E::hyperbolic, n, f, n), 0);
  EXPECT_EQ(exact_window(E::hyperbolic, n, f, f), 1);
  EXPECT_EQ(exact_window(E::hyperbolic, n, f, q(101, 11)), q(9, 10));
  EXPECT_EQ(exact_window(E::hyperbolic, n, f, q(2)), q(101, 200));
  // hyperbolic-signed stores (ndc + 1) / 2, exactly hyperbolic's value.
  EXPECT_EQ(exact_window(E::hyperbolic_signed, n, f, q(2)), q(101, 200));
  EXPECT_EQ(exact_window(E::hyperbolic_signed, n, f, n), 0);
  // reversed n (f - D) / (D (f - n)): 1 at n, 0 at f.
  EXPECT_EQ(exact_window(E::reversed, n, f, n), 1);
  EXPECT_EQ(exact_window(E::reversed, n, f, f), 0);
  EXPECT_EQ(exact_window(E::reversed, n, f, q(101, 11)), q(1, 10));
  // the infinite limits 1 - n/D and n/D.
  EXPECT_EQ(exact_window(E::hyperbolic_infinite, n, f, q(10)), q(9, 10));
  EXPECT_EQ(exact_window(E::reversed_infinite, n, f, q(10)), q(1, 10));
  // linear, its complement, and w.
  EXPECT_EQ(exact_window(E::linear, n, f, q(26)), q(1, 4));
  EXPECT_EQ(exact_window(E::linear_complementary, n, f, q(26)), q(3, 4));
  EXPECT_EQ(exact_window(E::w, n, f, q(7, 3)), q(7, 3));
}

TEST(DepthEncoding, Exercise36_4) {
  // n = 1, f = 101: D = 101/11 maps to 0.9; n = 1/10: D = 1010/1019.
  EXPECT_EQ(exact_window(DepthEncoding::hyperbolic, 1, 101, q(101, 11)), q(9, 10));
  EXPECT_EQ(exact_window(DepthEncoding::hyperbolic, q(1, 10), 101, q(1010, 1019)), q(9, 10));
  const ExactKernel k;
  EXPECT_EQ(*distance_at(k, DepthEncoding::hyperbolic, mpq_class(1), mpq_class(101), q(9, 10)), q(101, 11));
  EXPECT_EQ(*distance_at(k, DepthEncoding::hyperbolic, q(1, 10), mpq_class(101), q(9, 10)), q(1010, 1019));
}

TEST(DepthEncoding, InverseUndoesEveryEncodingAndSaysWhenNoDistanceExists) {
  const ExactKernel k;
  const mpq_class n = q(1, 3), f = 50;
  for (std::size_t i = 0; i < depth_encoding_names.size(); ++i) {
    const auto e = static_cast<DepthEncoding>(i);
    for (const mpq_class d : {q(1, 3), q(1, 2), q(7), q(49)}) {
      const auto back = distance_at(k, e, n, f, exact_window(e, n, f, d));
      ASSERT_TRUE(back.has_value()) << to_string(e);
      EXPECT_EQ(*back, d) << to_string(e);
    }
  }
  // hyperbolic-infinite never reaches 1; reversed-infinite never reaches 0.
  EXPECT_FALSE(distance_at(k, DepthEncoding::hyperbolic_infinite, n, f, mpq_class(1)).has_value());
  EXPECT_FALSE(distance_at(k, DepthEncoding::reversed_infinite, n, f, mpq_class(0)).has_value());
  // hyperbolic tends to f / (f - n) as D grows.
  EXPECT_FALSE(distance_at(k, DepthEncoding::hyperbolic, n, f, f / (f - n)).has_value());
}

TEST(DepthEncoding, TestDirectionFollowsTheEncoding) {
  EXPECT_TRUE(is_decreasing(DepthEncoding::reversed));
  EXPECT_TRUE(is_decreasing(DepthEncoding::reversed_infinite));
  EXPECT_TRUE(is_decreasing(DepthEncoding::linear_complementary));
  EXPECT_FALSE(is_decreasing(DepthEncoding::hyperbolic));
  EXPECT_FALSE(is_decreasing(DepthEncoding::hyperbolic_signed));
  EXPECT_FALSE(is_decreasing(DepthEncoding::w));
  EXPECT_TRUE(is_infinite(DepthEncoding::hyperbolic_infinite));
  EXPECT_FALSE(is_infinite(DepthEncoding::reversed));
}

TEST(DepthEncoding, Binary32PipelineBitForBit) {
  const mpq_class n = q(1, 10), f = 1000;
  // D = 500: the exact value rounded is 0x3f7ff972; the binary32 pipeline gives one ulp more.
  EXPECT_EQ(float32_window(DepthEncoding::hyperbolic, n, f, q(500)), 0x3f7ff973u);
  // reversed at D = 500 lands on the correctly rounded value 0x38d1bc76.
  EXPECT_EQ(float32_window(DepthEncoding::reversed, n, f, q(500)), 0x38d1bc76u);
  // At D = 1 the signed range costs one ulp: signed 0x3f666c4c, hyperbolic 0x3f666c4d
  // (the correctly rounded value); at D = 3 signed 0x3f777dce against 0x3f777dcd.
  EXPECT_EQ(float32_window(DepthEncoding::hyperbolic_signed, n, f, q(1)), 0x3f666c4cu);
  EXPECT_EQ(float32_window(DepthEncoding::hyperbolic, n, f, q(1)), 0x3f666c4du);
  EXPECT_EQ(float32_window(DepthEncoding::hyperbolic_signed, n, f, q(3)), 0x3f777dceu);
  EXPECT_EQ(float32_window(DepthEncoding::hyperbolic, n, f, q(3)), 0x3f777dcdu);
  EXPECT_EQ(float32_window(DepthEncoding::hyperbolic, n, f, q(10)), 0x3f7d7722u);
}

TEST(DepthEncoding, NamesParse) {
  for (auto name : depth_encoding_names) EXPECT_EQ(to_string(parse_depth_encoding(name)), name);
  try {
    parse_depth_encoding("reverse");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("reversed-infinite"), std::string::npos);
  }
}

}  // namespace
}  // namespace sightline
