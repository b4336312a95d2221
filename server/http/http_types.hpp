#pragma once
/// Plain HTTP request and response values: what the routes see, with no Beast types, so the
/// REST layer compiles (and is tested) without the Asio headers.

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace octosim::http {

struct Request {
  std::string method;                                        // "GET", "POST", ...
  std::string target;                                        // as received: "/api/runs?limit=2"
  std::string path;                                          // target before '?', still percent-encoded
  std::string query;                                         // after '?', without it
  std::vector<std::pair<std::string, std::string>> headers;  // names lower-case
  std::string body;
  std::string client;  // the peer's address, for rate limiting

  /// The first header named `name` (lower-case), or "".
  std::string_view header(std::string_view name) const {
    for (const auto& [k, v] : headers)
      if (k == name) return v;
    return {};
  }
  bool has_header(std::string_view name) const {
    for (const auto& [k, v] : headers)
      if (k == name) return true;
    return false;
  }
};

/// A body written as it is produced (chunked transfer coding), in bounded memory: the session
/// pulls one piece, writes it, and only then pulls the next, so a slow reader slows only its
/// own download.
class BodySource {
 public:
  enum class State { more, last, failed };  // failed: close without the last chunk
  using Piece = std::function<void(std::string piece, State state)>;
  virtual ~BodySource() = default;
  /// Produces the next piece and calls `piece` once, from any thread.
  virtual void pull(Piece piece) = 0;
};

struct Response {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;  // extra headers
  bool close = false;                                        // Connection: close after it
  std::shared_ptr<BodySource> stream;                        // set: the body comes from it, chunked

  void set_header(std::string name, std::string value) {
    headers.emplace_back(std::move(name), std::move(value));
  }
};

/// Splits a request target into path and query.
inline void split_target(Request& r) {
  const auto q = r.target.find('?');
  r.path = r.target.substr(0, q);
  r.query = q == std::string::npos ? std::string() : r.target.substr(q + 1);
}

}  // namespace octosim::http
