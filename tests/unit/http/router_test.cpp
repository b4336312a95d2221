#include "http/router.hpp"

#include <gtest/gtest.h>

namespace octosim::http {
namespace {

class RouterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto named = [this](std::string name) {
      return [this, name](const Request&, const RouteParams& p, Done) { last_ = name + ":" + p["id"]; };
    };
    router_.add("GET", "/api/runs", named("list"));
    router_.add("POST", "/api/runs", named("create"));
    router_.add("GET", "/api/runs/{id}", named("get"));
    router_.add("DELETE", "/api/runs/{id}", named("delete"));
    router_.add("GET", "/api/runs/{id}/telemetry", named("telemetry"));
    router_.add("POST", "/api/runs/{id}/cancel", named("cancel"));
  }
  std::string call(std::string_view method, std::string_view path) {
    last_.clear();
    auto m = router_.match(method, path);
    if (!m.handler) return m.allow.empty() ? "404" : "405 " + m.allow;
    (*m.handler)(Request{}, m.params, [](Response) {});
    return last_;
  }
  Router router_;
  std::string last_;
};

TEST_F(RouterTest, MatchesLiteralsAndCaptures) {
  EXPECT_EQ(call("GET", "/api/runs"), "list:");
  EXPECT_EQ(call("POST", "/api/runs"), "create:");
  EXPECT_EQ(call("GET", "/api/runs/abc"), "get:abc");
  EXPECT_EQ(call("HEAD", "/api/runs/abc"), "get:abc");  // HEAD is GET's
  EXPECT_EQ(call("DELETE", "/api/runs/abc"), "delete:abc");
  EXPECT_EQ(call("GET", "/api/runs/x1/telemetry"), "telemetry:x1");
  EXPECT_EQ(call("POST", "/api/runs/x1/cancel"), "cancel:x1");
}

TEST_F(RouterTest, WrongMethodIs405WithAllow) {
  EXPECT_EQ(call("PUT", "/api/runs"), "405 GET, HEAD, POST");
  EXPECT_EQ(call("POST", "/api/runs/abc"), "405 GET, HEAD, DELETE");
  EXPECT_EQ(call("GET", "/api/runs/abc/cancel"), "405 POST");
}

TEST_F(RouterTest, UnknownPathsAre404) {
  EXPECT_EQ(call("GET", "/api/run"), "404");
  EXPECT_EQ(call("GET", "/api/runs/abc/telemetry/more"), "404");
  EXPECT_EQ(call("GET", "/api/runs//telemetry"), "404");  // an empty capture is no capture
  EXPECT_EQ(call("GET", "/api/runs/"), "404");
  EXPECT_EQ(call("GET", ""), "404");
}

}  // namespace
}  // namespace octosim::http
