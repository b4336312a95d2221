#pragma once
/// Helpers the resource handlers share: JSON and problem answers, the service's refusals as
/// HTTP, request bodies, query parameters.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "http/http_types.hpp"
#include "service/outcome.hpp"

namespace octosim::http {

Response json_response(int status, const nlohmann::json& body);
/// The 400 for a bad query parameter, every route's: type urn:octosim:problem:bad-parameter,
/// detail "query parameter <name>: <why>", errors [{"parameter": name, "detail": why}].
/// `why` says what is wanted and, where it helps, what was given ("must be an integer in
/// [1, 1000], got \"x\"").
Response query_problem(const std::string& name, const std::string& why);
/// The same for a query string whose percent-escapes do not decode: names the first parameter
/// (by its raw key) with a malformed escape. Call when parse_query(raw_query) gave nullopt.
Response query_escape_problem(std::string_view raw_query);
/// A value the client gave, for a message: a JSON string literal, cut after 64 bytes ("…").
std::string quote_input(std::string_view given);
/// The older name of query_problem.
inline Response bad_param(const std::string& name, const std::string& why) {
  return query_problem(name, why);
}
/// The HTTP answer to a service refusal (400, 404, 409, 422, 503 with Retry-After, 500).
Response problem_response(const service::Problem& p);
/// Parses a request body as a JSON document with the edge's limits (media type, depth, no key
/// repeated in an object: config::parse_json_text); an error response otherwise. An empty body
/// is a 400 (empty-body): routes that take no body do not call this.
std::optional<Response> parse_body(const Request& req, nlohmann::json& doc);

using Query = std::vector<std::pair<std::string, std::string>>;
std::optional<std::string> query_value(const Query& q, std::string_view key);

}  // namespace octosim::http
