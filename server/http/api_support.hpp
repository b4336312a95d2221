#pragma once
/// Helpers the resource handlers share: JSON and problem answers, the service's refusals as
/// HTTP, request bodies, query parameters.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/command.hpp"
#include "http/http_types.hpp"
#include "http/problem.hpp"
#include "service/outcome.hpp"

namespace octosim::http {

Response json_response(int status, const nlohmann::json& body);
/// The older name of query_problem (http/problem.hpp).
inline Response bad_param(const std::string& name, const std::string& why) {
  return query_problem(name, why);
}
/// The HTTP answer to a service refusal (400, 404, 409, 422, 503 with Retry-After, 500).
Response problem_response(const service::Problem& p);
/// Parses a request body as a JSON document with the edge's limits (media type, depth, no key
/// repeated in an object: config::parse_json_text); an error response otherwise. An empty body
/// is a 400 (empty-body): routes that take no body do not call this.
std::optional<Response> parse_body(const Request& req, nlohmann::json& doc);
/// Parses a REST command body (POST /api/runs/{id}/commands, /api/class/commands; "type" may
/// be left out) into `command`; a 400 naming each bad field otherwise.
std::optional<Response> parse_command_body(const Request& req, engine::Command& command);

using Query = std::vector<std::pair<std::string, std::string>>;
std::optional<std::string> query_value(const Query& q, std::string_view key);

}  // namespace octosim::http
