// predicates/depth_format.hpp: storage formats against hand-derived codes and cells.
#include <gtest/gtest.h>

#include <sightline/predicates/depth_format.hpp>

#include "../support/test_support.hpp"

namespace sightline {
namespace {

using sltest::rational;
mpq_class q(long a, long b = 1) { return rational(a, b); }

TEST(DepthFormat, UnormRoundsToNearestNotDown) {
  // 6/7 * 65535 = 56172.857...: nearest 56173 (truncation would give 56172).
  const StoredDepth s = store_depth(q(6, 7), DepthFormat::unorm16);
  EXPECT_EQ(s.code, 56173u);
  EXPECT_EQ(s.value, q(56173, 65535));
  // 1/7 * 65535 = 9362.14...: nearest 9362 (rounding up would give 9363).
  EXPECT_EQ(store_depth(q(1, 7), DepthFormat::unorm16).code, 9362u);
  // Ties (a half-integer v (2^b - 1)) go to the even code: 1/2 * 65535 = 32767.5 -> 32768,
  // 9/10 * (2^24 - 1) = 15099493.5 -> 15099494.
  EXPECT_EQ(store_depth(q(1, 2), DepthFormat::unorm16).code, 32768u);
  EXPECT_EQ(store_depth(q(9, 10), DepthFormat::unorm24).code, 15099494u);
  // 5/131070 * 65535 = 2.5 -> 2 (even; ties away from zero would give 3).
  EXPECT_EQ(store_depth(q(5, 131070), DepthFormat::unorm16).code, 2u);
  // unorm32: 1/3 * (2^32 - 1) = 1431655765 exactly.
  EXPECT_EQ(store_depth(q(1, 3), DepthFormat::unorm32).code, 1431655765u);
  // Clamped to [0, 1].
  EXPECT_EQ(store_depth(q(-1, 100), DepthFormat::unorm16).code, 0u);
  EXPECT_EQ(store_depth(q(101, 100), DepthFormat::unorm24).code, 16777215u);
  EXPECT_EQ(store_depth(q(101, 100), DepthFormat::unorm24).value, 1);
}

TEST(DepthFormat, FloatFormatsRoundToNearestEvenWithTheirBitPatterns) {
  // 1/3 in binary16: 0x3555 = 1365/4096; in binary32 0x3EAAAAAB; 0.1 in binary64 0x3FB999999999999A.
  const StoredDepth h = store_depth(q(1, 3), DepthFormat::float16);
  EXPECT_EQ(h.code, 0x3555u);
  EXPECT_EQ(h.value, q(1365, 4096));
  EXPECT_EQ(store_depth(q(1, 3), DepthFormat::float32).code, 0x3EAAAAABu);
  EXPECT_EQ(store_depth(q(1, 10), DepthFormat::float64).code, 0x3FB999999999999Aull);
  EXPECT_EQ(store_depth(q(1, 10), DepthFormat::float32).code, 0x3DCCCCCDu);
  // binary16 subnormals: 3/4 of 2^-24 rounds to 2^-24 (code 1); 1/4 of it to zero.
  mpq_class tiny(3);
  tiny /= mpq_class(mpz_class(1) << 26);
  EXPECT_EQ(store_depth(tiny, DepthFormat::float16).code, 1u);
  mpq_class tinier(1);
  tinier /= mpq_class(mpz_class(1) << 26);
  EXPECT_EQ(store_depth(tinier, DepthFormat::float16).code, 0u);
  // Overflow is an error, not infinity: 65520 is the binary16 rounding threshold.
  EXPECT_EQ(store_depth(q(65519), DepthFormat::float16).value, 65504);
  try {
    store_depth(q(65520), DepthFormat::float16);
    ADD_FAILURE() << "no overflow error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::out_of_range);
  }
  const StoredDepth e = store_depth(q(1, 3), DepthFormat::exact);
  EXPECT_FALSE(e.has_code);
  EXPECT_EQ(e.value, q(1, 3));
}

TEST(DepthFormat, CellsAreTheRoundingIntervals) {
  // unorm16 code 5: [4.5, 5.5] / 65535; code 0 and code 65535 are open on their clamped side.
  const DepthCell c = depth_cell(store_depth(q(5, 65535), DepthFormat::unorm16), DepthFormat::unorm16);
  EXPECT_EQ(c.lo, q(9, 131070));
  EXPECT_EQ(c.hi, q(11, 131070));
  EXPECT_FALSE(depth_cell(store_depth(q(0), DepthFormat::unorm16), DepthFormat::unorm16).has_lo);
  EXPECT_FALSE(depth_cell(store_depth(q(1), DepthFormat::unorm16), DepthFormat::unorm16).has_hi);
  // binary32 1.0: the gap below is 2^-24, above 2^-23, so the cell is [1 - 2^-25, 1 + 2^-24].
  const DepthCell one = depth_cell(store_depth(q(1), DepthFormat::float32), DepthFormat::float32);
  EXPECT_EQ(one.lo, 1 - mpq_class(1) / mpq_class(mpz_class(1) << 25));
  EXPECT_EQ(one.hi, 1 + mpq_class(1) / mpq_class(mpz_class(1) << 24));
  // binary16 1365/4096 (exponent -2): gaps 2^-12 on both sides.
  const DepthCell third = depth_cell(store_depth(q(1, 3), DepthFormat::float16), DepthFormat::float16);
  EXPECT_EQ(third.lo, q(2729, 8192));
  EXPECT_EQ(third.hi, q(2731, 8192));
  // The exact format's cell is the value itself.
  const DepthCell x = depth_cell(store_depth(q(2, 7), DepthFormat::exact), DepthFormat::exact);
  EXPECT_EQ(x.lo, q(2, 7));
  EXPECT_EQ(x.hi, q(2, 7));
}

TEST(DepthFormat, NamesParseAndUnknownOnesAreNamed) {
  for (auto n : depth_format_names) EXPECT_EQ(to_string(parse_depth_format(n)), n);
  try {
    parse_depth_format("unorm8");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::bad_argument);
    EXPECT_NE(std::string(e.what()).find("unorm24"), std::string::npos);
  }
}

}  // namespace
}  // namespace sightline
