#pragma once
/// The HTTP and WebSocket server on one port (Boost.Beast; the Asio types stay in the .cpp files):
/// Listener → HttpSession (REST, static files) → StreamSession (WebSocket upgrade at
/// /api/runs/{id}/stream). Limits at the edge: body and header sizes, read timeouts, bounded
/// WebSocket messages and clients, a bounded send queue per viewer that drops the oldest frames.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "http/api.hpp"

namespace octosim::http {

struct ServerOptions {
  std::string host = "127.0.0.1";
  std::uint16_t port = 8080;  // 0: any free port (see Server::port())
  int io_threads = 2;
  std::size_t body_limit = 64 * 1024;
  std::size_t import_body_limit = std::size_t{512} << 20;  // POST /api/sweeps/import: a sweep file
  std::size_t sweep_body_limit = std::size_t{4} << 20;     // POST /api/sweeps: a sweep spec
  std::size_t header_limit = 16 * 1024;
  std::chrono::seconds read_timeout{30};     // a request (headers and body) must arrive within
  std::chrono::seconds idle_timeout{60};     // keep-alive connections idle this long are closed
  std::chrono::seconds command_timeout{10};  // POST .../commands waits this long for the engine
  std::size_t ws_message_limit = 16 * 1024;  // client → server message
  std::size_t ws_send_buffer = 256 * 1024;   // SO_SNDBUF of a WebSocket: bounds kernel memory per viewer
  std::size_t ws_queue = 64;                 // messages queued per viewer; the oldest frames go first
  int max_ws_clients = 256;
  int max_connections = 1024;
};

class Server {
 public:
  Server(ServerOptions options, Api& api);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  /// Binds, listens and starts the I/O threads. Throws std::runtime_error when the address
  /// cannot be bound.
  void start();
  /// The bound port (after start).
  std::uint16_t port() const;
  /// Blocks until SIGINT or SIGTERM (or request_stop()).
  void wait_for_stop_signal();
  void request_stop();
  /// Stops accepting, closes WebSockets with "going away" (waiting up to `grace` for them),
  /// then stops the I/O threads. Idempotent.
  void stop(std::chrono::milliseconds grace = std::chrono::milliseconds(1000));

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace octosim::http
