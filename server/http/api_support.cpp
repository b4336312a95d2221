#include "http/api_support.hpp"

#include <algorithm>

#include "engine/command_json.hpp"
#include "http/problem.hpp"
#include "http/run_views.hpp"
#include "http/text_util.hpp"

namespace octosim::http {

using nlohmann::json;

namespace {
constexpr int kMaxJsonDepth = 32;

bool media_is_json(std::string_view ct) {
  const auto semi = ct.find(';');
  std::string base(ct.substr(0, semi));
  while (!base.empty() && base.back() == ' ') base.pop_back();
  std::transform(base.begin(), base.end(), base.begin(),
                 [](unsigned char c) { return static_cast<char>(c >= 'A' && c <= 'Z' ? c + 32 : c); });
  return base == "application/json" || (base.size() > 5 && base.ends_with("+json"));
}
}  // namespace

Response json_response(int status, const json& body) {
  Response r;
  r.status = status;
  r.body = dump_json(body);
  return r;
}

Response problem_response(const service::Problem& p) {
  using service::Refusal;
  int status = 500;
  switch (p.kind) {
    case Refusal::invalid:
      status = 400;
      break;
    case Refusal::not_found:
      status = 404;
      break;
    case Refusal::conflict:
      status = 409;
      break;
    case Refusal::unavailable:
      status = 503;
      break;
    case Refusal::internal:
      status = 500;
      break;
  }
  Response r = problem(status, p.detail, p.code, p.fields);
  if (p.kind == Refusal::unavailable)
    r.set_header("Retry-After", std::to_string(std::max(1, p.retry_after_s)));
  return r;
}

std::optional<Response> parse_body(const Request& req, json& doc) {
  std::string_view body = req.body;
  const bool json_media = media_is_json(req.header("content-type"));
  if (body.find_first_not_of(" \t\r\n") == std::string_view::npos) {
    if (req.has_header("content-type") && !json_media)
      return problem(415, "send the body as Content-Type: application/json", "unsupported-media-type");
    const auto err = config::parse_json_text(body, kMaxJsonDepth, doc).value();  // as for a file
    return problem(400, err.detail, "empty-body", {err});
  }
  if (!json_media)
    return problem(415, "send the body as Content-Type: application/json", "unsupported-media-type");
  if (json_nesting_depth(body, kMaxJsonDepth) > kMaxJsonDepth)
    return problem(400, "JSON nesting deeper than " + std::to_string(kMaxJsonDepth), "invalid-json",
                   {config::FieldError{"", "JSON nesting deeper than " + std::to_string(kMaxJsonDepth)}});
  if (auto err = config::parse_json_text(body, kMaxJsonDepth, doc))
    return problem(400, err->message(), "invalid-json", {*err});
  return std::nullopt;
}

std::optional<Response> parse_command_body(const Request& req, engine::Command& command) {
  json doc;
  if (auto err = parse_body(req, doc)) return err;
  if (!doc.is_object())
    return problem(400, "the command must be a JSON object", "invalid-command", {{"", "must be an object"}});
  engine::CommandParse parsed = engine::parse_command(doc, false);
  if (!parsed.command) {
    std::string detail;
    for (const auto& e : parsed.errors) detail += (detail.empty() ? "" : "; ") + e.message();
    if (detail.empty()) detail = "invalid command";
    return problem(400, detail, "invalid-command", parsed.errors);
  }
  command = std::move(*parsed.command);
  return std::nullopt;
}

std::optional<std::string> query_value(const Query& q, std::string_view key) {
  for (const auto& [k, v] : q)
    if (k == key) return v;
  return std::nullopt;
}

}  // namespace octosim::http
