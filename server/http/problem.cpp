#include "http/problem.hpp"

#include <nlohmann/json.hpp>

#include "http/text_util.hpp"

namespace octosim::http {

const char* status_title(int status) {
  switch (status) {
    case 200:
      return "OK";
    case 201:
      return "Created";
    case 202:
      return "Accepted";
    case 204:
      return "No Content";
    case 304:
      return "Not Modified";
    case 400:
      return "Bad Request";
    case 401:
      return "Unauthorized";
    case 403:
      return "Forbidden";
    case 404:
      return "Not Found";
    case 405:
      return "Method Not Allowed";
    case 408:
      return "Request Timeout";
    case 409:
      return "Conflict";
    case 411:
      return "Length Required";
    case 413:
      return "Content Too Large";
    case 414:
      return "URI Too Long";
    case 415:
      return "Unsupported Media Type";
    case 422:
      return "Unprocessable Content";
    case 429:
      return "Too Many Requests";
    case 431:
      return "Request Header Fields Too Large";
    case 500:
      return "Internal Server Error";
    case 501:
      return "Not Implemented";
    case 503:
      return "Service Unavailable";
    case 504:
      return "Gateway Timeout";
    default:
      return "Error";
  }
}

Response problem(int status, std::string detail, std::string slug,
                 const std::vector<config::FieldError>& errors) {
  nlohmann::json p = {{"type", slug.empty() ? std::string("about:blank") : "urn:octosim:problem:" + slug},
                      {"title", status_title(status)},
                      {"status", status},
                      {"detail", std::move(detail)}};
  if (!errors.empty()) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& e : errors) {
      if (e.parameter.empty())
        list.push_back({{"pointer", e.pointer}, {"detail", e.detail}});
      else
        list.push_back({{"parameter", e.parameter}, {"detail", e.detail}});
    }
    p["errors"] = std::move(list);
  }
  Response r;
  r.status = status;
  r.content_type = kProblemJson;
  // Invalid UTF-8 from a client (echoed in a detail) is replaced, never a throw.
  r.body = p.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return r;
}

Response query_problem(const std::string& name, const std::string& why) {
  const auto e = config::FieldError::of_parameter(name, why);
  return problem(400, e.message(), "bad-parameter", {e});
}

std::string quote_input(std::string_view given) {
  constexpr std::size_t kMax = 64;
  std::string out;
  append_json_string(out, given.substr(0, kMax));
  if (given.size() > kMax) out.insert(out.size() - 1, "\u2026");
  return out;
}

Response query_escape_problem(std::string_view raw_query) {
  std::size_t start = 0;
  while (start <= raw_query.size()) {
    std::size_t amp = raw_query.find('&', start);
    if (amp == std::string_view::npos) amp = raw_query.size();
    const std::string_view part = raw_query.substr(start, amp - start);
    const auto eq = part.find('=');
    const std::string_view key = part.substr(0, eq);
    if (!percent_decode(key, true))
      return query_problem(std::string(key), "the name has a malformed percent-escape (%XX, XX hexadecimal)");
    if (eq != std::string_view::npos && !percent_decode(part.substr(eq + 1), true))
      return query_problem(*percent_decode(key, true),
                           "the value has a malformed percent-escape (%XX, XX hexadecimal) or a %00");
    start = amp + 1;
  }
  return query_problem("", "malformed percent-escape");
}

}  // namespace octosim::http
