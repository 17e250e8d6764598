// The report writer (core/json_writer.hpp) on nlohmann::json: the layout
// the reports have always had, the number policy, escaping that keeps the
// output valid JSON whatever the bytes, and misuse refused.
#include "core/json_writer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

namespace {

using vfix::JsonWriter;

std::string one(double x) {
  JsonWriter w(0);
  w.begin_array().value(x).end_array();
  return w.str();
}

TEST(JsonWriter, PrettyLayoutIsTheReportsOne) {
  JsonWriter w;
  w.begin_object();
  w.field("name", "wall").field("count", 3);
  w.key("list").begin_array().value(1.5).null().begin_object().field("k", true).end_object().end_array();
  w.key("empty_object").begin_object().end_object();
  w.key("empty_array").begin_array().end_array();
  w.end_object();
  EXPECT_EQ(w.str(),
            "{\n"
            "  \"name\": \"wall\",\n"
            "  \"count\": 3,\n"
            "  \"list\": [\n"
            "    1.5,\n"
            "    null,\n"
            "    {\n"
            "      \"k\": true\n"
            "    }\n"
            "  ],\n"
            "  \"empty_object\": {},\n"
            "  \"empty_array\": []\n"
            "}");
  JsonWriter c(0);
  c.begin_object().field("a", 1).key("b").begin_array().value(2).value("x").end_array().end_object();
  EXPECT_EQ(c.str(), "{\"a\":1,\"b\":[2,\"x\"]}");
}

TEST(JsonWriter, KeysKeepTheOrderWritten) {
  JsonWriter w(0);
  w.begin_object().field("zeta", 1).field("alpha", 2).field("mid", 3).end_object();
  EXPECT_EQ(w.str(), "{\"zeta\":1,\"alpha\":2,\"mid\":3}");
}

TEST(JsonWriter, NumbersHaveNineSignificantDigitsAndIntegralOnesNoFraction) {
  EXPECT_EQ(one(500.0), "[500]");
  EXPECT_EQ(one(-3.0), "[-3]");
  EXPECT_EQ(one(0.0), "[0]");
  EXPECT_EQ(one(1.2e-05), "[1.2e-05]");
  EXPECT_EQ(one(0.1 + 0.2), "[0.3]");  // 0.30000000000000004 to 9 digits
  EXPECT_EQ(one(1.0 / 3.0), "[0.333333333]");
  EXPECT_EQ(one(999.99999999), "[1000]");  // rounds to an integral value
  EXPECT_EQ(one(123456.789), "[123456.789]");
  EXPECT_EQ(one(-1e300), "[-1e+300]");
  EXPECT_EQ(one(std::numeric_limits<double>::quiet_NaN()), "[null]");
  EXPECT_EQ(one(std::numeric_limits<double>::infinity()), "[null]");
  EXPECT_EQ(one(-std::numeric_limits<double>::infinity()), "[null]");
  JsonWriter w(0);
  w.begin_array()
      .value(std::numeric_limits<int64_t>::min())
      .value(std::numeric_limits<uint64_t>::max())
      .value(-7)
      .value(7u)
      .end_array();
  EXPECT_EQ(w.str(), "[-9223372036854775808,18446744073709551615,-7,7]");
}

TEST(JsonWriter, StringsAreEscapedAndAlwaysValidUtf8) {
  const char controls[] = "quote\" back\\ nl\n tab\t cr\r nul\0 bell\x07";
  JsonWriter w(0);
  w.begin_array()
      .value(std::string(controls, sizeof controls - 1))
      .value("caf\xc3\xa9")  // valid UTF-8: kept as it is
      .value("caf\xe9")      // Latin-1: not UTF-8, replaced
      .end_array();
  EXPECT_EQ(w.str(),
            "[\"quote\\\" back\\\\ nl\\n tab\\t cr\\r nul\\u0000 bell\\u0007\","
            "\"caf\xc3\xa9\",\"caf\xef\xbf\xbd\"]");
  EXPECT_EQ(JsonWriter::escape("a\"b\xe9"), "a\\\"b\xef\xbf\xbd");
  JsonWriter k(0);
  k.begin_object().field("k\xff", 1).end_object();
  EXPECT_EQ(k.str(), "{\"k\xef\xbf\xbd\":1}");
}

TEST(JsonWriter, MisuseIsRefused) {
  {
    JsonWriter w;
    w.begin_object();
    EXPECT_THROW(w.value(1), std::logic_error) << "a value without a key";
    EXPECT_THROW(w.end_array(), std::logic_error) << "ends an array in an object";
    EXPECT_THROW(w.str(), std::logic_error) << "still open";
    w.field("a", 1);
    EXPECT_THROW(w.field("a", 2), std::logic_error) << "a key twice";
  }
  {
    JsonWriter w;
    EXPECT_THROW(w.key("a"), std::logic_error) << "a key outside an object";
    EXPECT_THROW(w.end_object(), std::logic_error) << "nothing to end";
    w.value(1);
    EXPECT_THROW(w.value(2), std::logic_error) << "a second top-level value";
    EXPECT_EQ(w.str(), "1");
  }
  {
    JsonWriter w;
    w.begin_object().key("a");
    EXPECT_THROW(w.key("b"), std::logic_error) << "two keys in a row";
    EXPECT_THROW(w.end_object(), std::logic_error) << "a key without its value";
  }
  EXPECT_EQ(JsonWriter().str(), "");
}

}  // namespace
