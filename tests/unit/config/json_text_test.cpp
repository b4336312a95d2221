// config::parse_json_text: the one parser of JSON text from outside (issue 21 finding 12).
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace octosim::config
