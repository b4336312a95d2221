// config::parse_json_text: the one parser of JSON text from outside (issue 21 finding 12).
#include <gtest/gtest.h>

#include <cstdlib>
#include <nlohmann/json.hpp>

#include "config/run_config_json.hpp"

namespace octosim::config {
namespace {

using nlohmann::json;

std::optional<FieldError> parse(std::string_view text, json& out) {
  return parse_json_text(text, 32, out);
}

TEST(JsonTextTest, ADuplicateKeyIsNamedByItsPointer) {
  json doc;
  auto err = parse(R"({"plant": {"mass": 1.5, "mass": 2}})", doc);
  ASSERT_TRUE(err);
  EXPECT_EQ(err->pointer, "/plant/mass");
  EXPECT_EQ(err->detail, "duplicate key");
  EXPECT_EQ(err->message(), "/plant/mass: duplicate key");

  err = parse(R"({"duration": 5, "duration": 6})", doc);
  ASSERT_TRUE(err);
  EXPECT_EQ(err->pointer, "/duration");
}

TEST(JsonTextTest, DuplicatesInsideArraysNameTheElement) {
  json doc;
  auto err = parse(R"({"faults": [{"t": 1, "rotor": 2}, 7, [3, {"a": 1}], {"t": 2, "t": 3}]})", doc);
  ASSERT_TRUE(err);
  EXPECT_EQ(err->pointer, "/faults/3/t");
  err = parse(R"([[], [[{"x": 0, "x": 1}]]])", doc);
  ASSERT_TRUE(err);
  EXPECT_EQ(err->pointer, "/1/0/0/x");
}

TEST(JsonTextTest, KeysAreEscapedAsPointerTokens) {
  json doc;
  auto err = parse(R"({"grid": {"/plant/mass": [1], "a~b": 0, "/plant/mass": [2]}})", doc);
  ASSERT_TRUE(err);
  EXPECT_EQ(err->pointer, "/grid/~1plant~1mass");
}

TEST(JsonTextTest, TheSameKeyInDifferentObjectsIsFine) {
  json doc;
  EXPECT_FALSE(parse(R"({"x": {"k": 1}, "y": {"k": 2}, "z": [{"k": 3}, {"k": 4}], "k": 5})", doc));
  EXPECT_EQ(doc["z"][1]["k"], 4);
  EXPECT_EQ(doc["k"], 5);
  // A closed object's keys do not leak into its parent or its next sibling.
  EXPECT_FALSE(parse(R"({"a": {"b": 1}, "b": {"a": 2}})", doc));
  EXPECT_FALSE(parse(R"([{"a": 1}, {"a": 2}])", doc));
}

TEST(JsonTextTest, SyntaxDepthAndRangeStillReported) {
  json doc;
  auto err = parse("{\"a\": ", doc);
  ASSERT_TRUE(err);
  EXPECT_EQ(err->pointer, "");
  EXPECT_NE(err->detail.find("invalid JSON at byte"), std::string::npos);
  err = parse(std::string(40, '[') + std::string(40, ']'), doc);
  ASSERT_TRUE(err);
  EXPECT_EQ(err->detail, "JSON nesting deeper than 32");
  err = parse("{\"a\": 1e400}", doc);
  ASSERT_TRUE(err);
  EXPECT_EQ(err->pointer, "");
  EXPECT_FALSE(parse("42", doc));
  EXPECT_EQ(doc, 42);
}

TEST(JsonTextTest, EmptyTextSaysSoAndHowToTakeTheDefaults) {
  for (const std::string_view text : {"", " \n\t "}) {
    json doc;
    const auto err = parse(text, doc);
    ASSERT_TRUE(err);
    EXPECT_EQ(err->pointer, "");
    EXPECT_EQ(err->detail, "the JSON text is empty: send a JSON object ({} takes every default)");
  }
}

TEST(JsonTextTest, RunConfigTextRefusesDuplicates) {
  const ParseResult r = parse_run_config_text(R"({"plant": {"mass": 1.5, "mass": 2}})");
  ASSERT_FALSE(r.ok());
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].message(), "/plant/mass: duplicate key");
}

TEST(JsonTextTest, SetValuesRefuseDuplicates) {
  json doc = json::object();
  auto err = apply_override(doc, R"(plant={"mass": 1.5, "mass": 2})");
  ASSERT_TRUE(err);
  EXPECT_EQ(err->message(), "/plant/mass: duplicate key");
  // Text that is not JSON is still a string.
  EXPECT_FALSE(apply_override(doc, "name={not json"));
  EXPECT_EQ(doc["name"], "{not json");
}

TEST(JsonTextTest, AQueryParameterErrorNamesTheParameter) {
  const auto e = FieldError::of_parameter("limit", "must be an integer in [1, 1000], got \"x\"");
  EXPECT_EQ(e.parameter, "limit");
  EXPECT_EQ(e.pointer, "");
  EXPECT_EQ(e.message(), "query parameter limit: must be an integer in [1, 1000], got \"x\"");
}

// Messages quote numbers one way (issue 21 finding 16): plain digits, no padded exponent.
TEST(JsonTextTest, ShortestPrintsPlainDigitsAndReadsBackExactly) {
  EXPECT_EQ(shortest(200000), "200000");
  EXPECT_EQ(shortest(120), "120");
  EXPECT_EQ(shortest(2.08), "2.08");
  EXPECT_EQ(shortest(-1e-4), "-0.0001");
  EXPECT_EQ(shortest(1e-5), "0.00001");
  EXPECT_EQ(shortest(1.5e-7), "1.5e-7");
  EXPECT_EQ(shortest(9007199254740991.0), "9007199254740991");
  EXPECT_EQ(shortest(1e21), "1e21");
  EXPECT_EQ(shortest(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(shortest(0), "0");
  for (double x : {1.0 / 3, 6.02214076e23, 5e-324, -2.5e-300, 123456.789, 1e15 + 0.5}) {
    const std::string s = shortest(x);
    EXPECT_EQ(std::strtod(s.c_str(), nullptr), x) << s;
    EXPECT_EQ(s.find("e+"), std::string::npos) << s;
    EXPECT_EQ(s.find("e-0"), std::string::npos) << s;
  }
}

TEST(JsonTextTest, DescribeJsonSaysPreciselyWhatWasGiven) {
  EXPECT_EQ(describe_json(json::array()), "an empty array");
  EXPECT_EQ(describe_json(json{1}), "an array of 1 item");
  EXPECT_EQ(describe_json(json{1, 2, 3}), "an array of 3 items");
  EXPECT_EQ(describe_json(json::object()), "an empty object");
  EXPECT_EQ(describe_json(json{{"a", 1}, {"b", 2}}), "an object of 2 fields");
  EXPECT_EQ(describe_json(nullptr), "null");
  EXPECT_EQ(describe_json(false), "false");
  EXPECT_EQ(describe_json(-3), "-3");
  EXPECT_EQ(describe_json(2e5), "200000");
  EXPECT_EQ(describe_json("a\"b"), "\"a\\\"b\"");
  EXPECT_EQ(describe_json(std::string(50, 'x')), "\"" + std::string(40, 'x') + "\u2026\"");
}

TEST(JsonTextTest, RangeErrorsCarryTheFieldsUnit) {
  const ParseResult r = parse_run_config(json{{"plant", {{"mass", -1}}}});
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].message(), "/plant/mass: must be in (0, 1000] kg, got -1 kg");
  const ParseResult list = parse_run_config(json{{"faults", json::array({json::array()})}});
  ASSERT_EQ(list.errors.size(), 1u);
  EXPECT_EQ(list.errors[0].message(), "/faults/0: must be an object, got an empty array");
}

}  // namespace
}  // namespace octosim::config
