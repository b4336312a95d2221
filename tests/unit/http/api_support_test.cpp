// The edge's shared answers: query-parameter problems name the parameter (issue 21 finding 11),
// request bodies are never empty or carry a repeated key (finding 12).
#include "http/api_support.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace octosim::http {
namespace {

using nlohmann::json;

Request post(std::string body, std::string content_type = "application/json") {
  Request r;
  r.method = "POST";
  r.target = r.path = "/api/runs";
  if (!content_type.empty()) r.headers.emplace_back("content-type", std::move(content_type));
  r.body = std::move(body);
  return r;
}

TEST(ApiSupportTest, AQueryProblemNamesItsParameter) {
  const Response r = query_problem("limit", "must be an integer in [1, 1000], got \"0\"");
  EXPECT_EQ(r.status, 400);
  EXPECT_EQ(r.content_type, "application/problem+json");
  const json p = json::parse(r.body);
  EXPECT_EQ(p["type"], "urn:octosim:problem:bad-parameter");
  EXPECT_EQ(p["detail"], "query parameter limit: must be an integer in [1, 1000], got \"0\"");
  ASSERT_EQ(p["errors"].size(), 1u);
  EXPECT_EQ(p["errors"][0],
            (json{{"parameter", "limit"}, {"detail", "must be an integer in [1, 1000], got \"0\""}}));
  EXPECT_FALSE(p["errors"][0].contains("pointer"));
}

TEST(ApiSupportTest, AMalformedEscapeNamesTheParameterItIsIn) {
  json p = json::parse(query_escape_problem("limit=5&status=%zz&x=1").body);
  EXPECT_EQ(p["errors"][0]["parameter"], "status");
  EXPECT_NE(p["detail"].get<std::string>().find("query parameter status: the value has a malformed"),
            std::string::npos);
  p = json::parse(query_escape_problem("a%2=1").body);
  EXPECT_EQ(p["errors"][0]["parameter"], "a%2");
  p = json::parse(query_escape_problem("from=1&to=%00").body);
  EXPECT_EQ(p["errors"][0]["parameter"], "to");
}

TEST(ApiSupportTest, GivenValuesAreQuotedAndCut) {
  EXPECT_EQ(quote_input("x\"y"), "\"x\\\"y\"");
  const std::string cut = quote_input(std::string(100, 'a'));
  EXPECT_EQ(cut, "\"" + std::string(64, 'a') + "\u2026\"");
}

TEST(ApiSupportTest, AnEmptyBodyIsRefusedAndSaysHowToTakeTheDefaults) {
  for (const std::string body : {"", "  \r\n\t"}) {
    json doc;
    auto err = parse_body(post(body), doc);
    ASSERT_TRUE(err) << "body \"" << body << "\"";
    EXPECT_EQ(err->status, 400);
    const json p = json::parse(err->body);
    EXPECT_EQ(p["type"], "urn:octosim:problem:empty-body");
    EXPECT_NE(p["detail"].get<std::string>().find("{} takes every default"), std::string::npos);
  }
  json doc;
  EXPECT_TRUE(parse_body(post("", ""), doc));  // no content type either
  EXPECT_EQ(parse_body(post("", "text/plain"), doc)->status, 415);
  EXPECT_FALSE(parse_body(post("{}"), doc));
  EXPECT_EQ(doc, json::object());
}

TEST(ApiSupportTest, ADuplicateKeyInABodyIsNamed) {
  json doc;
  auto err = parse_body(post(R"({"plant": {"mass": 1.5, "mass": 2}})"), doc);
  ASSERT_TRUE(err);
  EXPECT_EQ(err->status, 400);
  const json p = json::parse(err->body);
  EXPECT_EQ(p["detail"], "/plant/mass: duplicate key");
  EXPECT_EQ(p["errors"][0], (json{{"pointer", "/plant/mass"}, {"detail", "duplicate key"}}));
  err = parse_body(post(R"({"a": 1} x)"), doc);
  ASSERT_TRUE(err);
  EXPECT_EQ(json::parse(err->body)["errors"][0]["pointer"], "");
}

}  // namespace
}  // namespace octosim::http
