#pragma once
/// The REST route table: method + path pattern → handler. Patterns are literal segments and
/// `{name}` captures ("/api/runs/{id}/telemetry"); a path that matches a pattern under another
/// method is a 405 with Allow, one that matches none a 404. HEAD is served by GET's handler.

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "http/http_types.hpp"

namespace octosim::http {

/// The captures of a matched pattern, by name.
class RouteParams {
 public:
  void add(std::string name, std::string value) { values_.emplace_back(std::move(name), std::move(value)); }
  /// The capture `name`; "" when the pattern has none of that name.
  const std::string& operator[](std::string_view name) const;

 private:
  std::vector<std::pair<std::string, std::string>> values_;
};

/// Answers a request, now or later: `done` may be called from any thread, exactly once.
using Done = std::function<void(Response)>;
using Handler = std::function<void(const Request&, const RouteParams&, Done)>;

class Router {
 public:
  /// Adds a route; `method` is "GET", "POST", "DELETE"... (GET also answers HEAD).
  void add(std::string method, std::string_view pattern, Handler handler);

  struct Match {
    const Handler* handler = nullptr;  // null: no route for this method (see allow)
    RouteParams params;
    std::string allow;  // when the path matched under other methods only: "GET, HEAD, POST"
  };
  /// The route for a method and a (percent-encoded) path; handler and allow both empty: 404.
  Match match(std::string_view method, std::string_view path) const;

 private:
  struct Route {
    std::string method;
    std::vector<std::string> segments;  // "{id}" captures
    Handler handler;
  };
  static bool matches(const Route& r, const std::vector<std::string_view>& segs, RouteParams* params);
  std::vector<Route> routes_;
};

}  // namespace octosim::http
