#pragma once
/// What the listener, the HTTP sessions and the WebSocket sessions of one Server share (the
/// options, the API, the open WebSockets), and the Beast names they use. Internal to http/.

#include <atomic>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <memory>
#include <mutex>
#include <unordered_map>

#include "http/api.hpp"
#include "http/server.hpp"

namespace octosim::foxglove {
class FoxgloveFeeds;
}  // namespace octosim::foxglove

namespace octosim::http {

namespace beast = boost::beast;
namespace bhttp = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

/// A WebSocket session the server closes with "going away" when it stops.
class ClosableSession {
 public:
  virtual ~ClosableSession() = default;
  virtual void post_going_away() = 0;  // from any thread
};

struct Shared {
  ServerOptions options;
  Api& api;
  std::atomic<bool> stopping{false};
  std::atomic<int> connections{0};
  std::atomic<int> ws_slots{0};  // reserved at upgrade, released when the session goes
  std::mutex mutex;
  std::unordered_map<const void*, std::weak_ptr<ClosableSession>> streams;  // every open WebSocket
  std::unique_ptr<foxglove::FoxgloveFeeds> foxglove;  // the live runs followed by Foxglove viewers

  Shared(ServerOptions o, Api& a);
  ~Shared();
};

/// Logs a failed operation, except those that end because the peer or the server closed.
void fail(beast::error_code ec, const char* what);

/// The request's method, target, lower-cased headers (and body, when given) as a Request.
Request to_request(const bhttp::request<bhttp::string_body>& msg);

}  // namespace octosim::http
