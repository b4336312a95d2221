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
/// 400 naming a query parameter.
Response bad_param(const std::string& name, const std::string& why);
/// The HTTP answer to a service refusal (400, 404, 409, 422, 503 with Retry-After, 500).
Response problem_response(const service::Problem& p);
/// Parses a request body as a JSON document with the edge's limits (media type, depth); an
/// error response otherwise. An empty body is {}.
std::optional<Response> parse_body(const Request& req, nlohmann::json& doc);

using Query = std::vector<std::pair<std::string, std::string>>;
std::optional<std::string> query_value(const Query& q, std::string_view key);

}  // namespace octosim::http
