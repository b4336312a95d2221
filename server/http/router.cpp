#include "http/router.hpp"

namespace octosim::http {

namespace {

std::vector<std::string_view> split(std::string_view path) {
  std::vector<std::string_view> out;
  if (path.starts_with('/')) path.remove_prefix(1);
  for (;;) {
    const auto slash = path.find('/');
    out.push_back(path.substr(0, slash));
    if (slash == std::string_view::npos) break;
    path.remove_prefix(slash + 1);
  }
  return out;
}

bool is_capture(std::string_view seg) {
  return seg.size() > 2 && seg.front() == '{' && seg.back() == '}';
}

}  // namespace

const std::string& RouteParams::operator[](std::string_view name) const {
  static const std::string kNone;
  for (const auto& [k, v] : values_)
    if (k == name) return v;
  return kNone;
}

void Router::add(std::string method, std::string_view pattern, Handler handler) {
  Route r{std::move(method), {}, std::move(handler)};
  for (auto seg : split(pattern)) r.segments.emplace_back(seg);
  routes_.push_back(std::move(r));
}

bool Router::matches(const Route& r, const std::vector<std::string_view>& segs, RouteParams* params) {
  if (r.segments.size() != segs.size()) return false;
  for (std::size_t i = 0; i < segs.size(); ++i) {
    if (is_capture(r.segments[i])) {
      if (segs[i].empty()) return false;
      if (params) params->add(r.segments[i].substr(1, r.segments[i].size() - 2), std::string(segs[i]));
    } else if (r.segments[i] != segs[i]) {
      return false;
    }
  }
  return true;
}

Router::Match Router::match(std::string_view method, std::string_view path) const {
  const std::string_view want = method == "HEAD" ? std::string_view("GET") : method;
  const auto segs = split(path);
  Match m;
  for (const Route& r : routes_) {
    if (!matches(r, segs, nullptr)) continue;
    if (r.method == want && !m.handler) {
      matches(r, segs, &m.params);
      m.handler = &r.handler;
    }
    const std::string names = r.method == "GET" ? "GET, HEAD" : r.method;
    if (m.allow.find(names) == std::string::npos) m.allow += (m.allow.empty() ? "" : ", ") + names;
  }
  if (m.handler) m.allow.clear();
  return m;
}

}  // namespace octosim::http
