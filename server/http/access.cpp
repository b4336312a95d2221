#include "http/access.hpp"

#include <chrono>
#include <cmath>

#include "http/api.hpp"
#include "http/problem.hpp"
#include "identity/crypto.hpp"

namespace octosim::http {

namespace {

double unix_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// The value of cookie `name` among the request's Cookie headers ("a=1; b=2"), or "".
std::string_view cookie_value(const Request& req, std::string_view name) {
  for (const auto& [k, v] : req.headers) {
    if (k != "cookie") continue;
    std::string_view rest = v;
    while (!rest.empty()) {
      const auto semi = rest.find(';');
      std::string_view pair = rest.substr(0, semi);
      rest = semi == std::string_view::npos ? std::string_view() : rest.substr(semi + 1);
      while (!pair.empty() && pair.front() == ' ') pair.remove_prefix(1);
      const auto eq = pair.find('=');
      if (eq != std::string_view::npos && pair.substr(0, eq) == name) return pair.substr(eq + 1);
    }
  }
  return {};
}

const char* kCookieAttributes = "; Path=/; HttpOnly; SameSite=Strict";

}  // namespace

const char* to_string(AccessMode mode) {
  switch (mode) {
    case AccessMode::open:
      return "open";
    case AccessMode::token:
      return "token";
    case AccessMode::students:
      return "students";
  }
  return "open";
}

Response to_problem(const Refused& r) {
  Response res = problem(r.status, r.detail, r.slug);
  if (r.status == 401) res.set_header("WWW-Authenticate", "Bearer");
  return res;
}

Access::Access(const ApiOptions& options)
    : options_(options),
      mode_(options.students ? AccessMode::students
                             : (options.token.empty() ? AccessMode::open : AccessMode::token)) {}

bool Access::is_teacher(const Request& req, std::string_view query_token) const {
  if (options_.token.empty()) return false;
  if (!query_token.empty() && identity::constant_time_equal(query_token, options_.token)) return true;
  const std::string_view auth = req.header("authorization");
  constexpr std::string_view kBearer = "Bearer ";
  return auth.size() > kBearer.size() && auth.substr(0, kBearer.size()) == kBearer &&
         identity::constant_time_equal(auth.substr(kBearer.size()), options_.token);
}

Caller Access::caller(const Request& req, std::string_view query_token) const {
  Caller c;
  if (is_teacher(req, query_token)) {
    c.kind = Caller::Kind::teacher;
    return c;
  }
  if (!students() || !origin_allowed(req)) return c;
  const std::string_view token = cookie_value(req, kStudentCookie);
  if (token.empty()) return c;
  if (auto who = identity::verify_student(token, options_.student_key, unix_now(),
                                          options_.student_cookie_max_age_s)) {
    c.kind = Caller::Kind::student;
    c.id = std::move(who->id);
    c.name = std::move(who->name);
  }
  return c;
}

bool Access::origin_allowed(const Request& req) const {
  if (!req.has_header("origin")) return true;
  const std::string_view origin = req.header("origin");
  const std::string_view host = req.header("host");
  if (!host.empty() && (origin == "http://" + std::string(host) || origin == "https://" + std::string(host)))
    return true;
  return cors_origin(req).has_value();
}

std::optional<std::string> Access::cors_origin(const Request& req) const {
  if (!req.has_header("origin")) return std::nullopt;
  const std::string_view origin = req.header("origin");
  for (const auto& o : options_.allow_origins)
    if (o == origin || o == "*") return std::string(origin);
  return std::nullopt;
}

std::optional<Refused> Access::may_create(const Caller& caller) const {
  switch (mode_) {
    case AccessMode::open:
      return std::nullopt;
    case AccessMode::token:
      if (caller.teacher()) return std::nullopt;
      return Refused{401, "unauthorized",
                     "this server needs Authorization: Bearer <token> to create, change or delete"};
    case AccessMode::students:
      if (caller.teacher() || caller.student()) return std::nullopt;
      return Refused{
          401, "unauthorized",
          "this server is a lab class: POST /api/session with {\"name\": \"your name\"} first (or send "
          "the teacher's Authorization: Bearer <token>)"};
  }
  return std::nullopt;
}

std::optional<Refused> Access::may_change(const Caller& caller, const service::Owner* owner,
                                          std::string_view thing, std::string_view action) const {
  if (mode_ != AccessMode::students || caller.teacher()) return may_create(caller);
  if (!caller.student()) return may_create(caller);
  if (owner && !owner->empty() && owner->id == caller.id) return std::nullopt;
  const std::string what = "this " + std::string(thing);
  std::string detail;
  if (!owner)
    detail = what + " belongs to someone else";
  else if (owner->empty())
    detail =
        what + " belongs to no student (the teacher's): only the teacher may " + std::string(action) + " it";
  else
    detail = what + " belongs to " + quote_input(owner->name) + ": only they or the teacher may " +
             std::string(action) + " it";
  return Refused{403, "not-owner", std::move(detail)};
}

std::string Access::set_cookie(const identity::StudentIdentity& who) const {
  const long max_age = std::lround(options_.student_cookie_max_age_s);
  return std::string(kStudentCookie) + "=" + identity::sign_student(who, options_.student_key) +
         "; Max-Age=" + std::to_string(max_age) + kCookieAttributes;
}

std::string Access::clear_cookie() const {
  return std::string(kStudentCookie) + "=; Max-Age=0" + kCookieAttributes;
}

}  // namespace octosim::http
