// fuzz/engine/json_io.cpp: numbers are read exactly.
#include <gtest/gtest.h>

#include <sightline/fuzz/engine/json_io.hpp>

using nlohmann::json;

namespace sightline::io {
namespace {

TEST(JsonIo, NumbersAreExact) {
  EXPECT_EQ(parse_number(json("0x1.8p-1"), "x"), mpq_class(3, 4));
  EXPECT_EQ(parse_number(json("-0x10"), "x"), mpq_class(-16));
  EXPECT_EQ(parse_number(json("1/3"), "x"), mpq_class(1, 3));
  EXPECT_EQ(parse_number(json("-6/4"), "x"), mpq_class(-3, 2));
  EXPECT_EQ(parse_number(json("0.1"), "x"), mpq_class(1, 10));
  EXPECT_EQ(parse_number(json("-2.5e-3"), "x"), mpq_class(-1, 400));
  EXPECT_EQ(parse_number(json("12"), "x"), mpq_class(12));
  EXPECT_EQ(parse_number(json(0.1), "x"), mpq_class(0.1));  // a JSON number is the nearest double
  EXPECT_EQ(parse_number(json(3), "x"), mpq_class(3));
  EXPECT_EQ(parse_number(json(9007199254740993ull), "x"), mpq_class(9007199254740992.0));  // nearest double
}

TEST(JsonIo, BadNumbersAreRejectedByName) {
  for (const char* s : {"", "abc", "1/", "/2", "1.2.3", "0x", "--1", "1e", "1/0", "0x1p", "1 2"}) {
    try {
      parse_number(json(s), "coordinate");
      ADD_FAILURE() << s;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::bad_argument) << s;
      EXPECT_NE(std::string(e.what()).find("coordinate"), std::string::npos);
    }
  }
  for (const char* s : {"nan", "NaN", "inf", "-Infinity"}) {
    try {
      parse_number(json(s), "x");
      ADD_FAILURE() << s;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::non_finite) << s;
    }
  }
}

TEST(JsonIo, CoordinatesComeBackAsNumbersWhenTheyAreDoubles) {
  EXPECT_TRUE(coordinate(mpq_class(3, 4)).is_number());
  EXPECT_EQ(coordinate(mpq_class(1, 3)), json("1/3"));
}

}  // namespace
}  // namespace sightline::io
