#pragma once
/// Accepts TCP connections (each on a strand of its own) and starts an HttpSession for each,
/// up to max_connections. Internal to http/.

#include <boost/asio/io_context.hpp>
#include <memory>

#include "http/session_shared.hpp"

namespace octosim::http {

class Listener : public std::enable_shared_from_this<Listener> {
 public:
  Listener(net::io_context& ioc, std::shared_ptr<Shared> shared);
  /// Binds and listens; throws std::runtime_error when the address cannot be bound.
  void open(const tcp::endpoint& ep);
  std::uint16_t port() const { return acceptor_.local_endpoint().port(); }
  void run() { do_accept(); }
  void close();

 private:
  void do_accept();
  void on_accept(beast::error_code ec, tcp::socket socket);

  net::io_context& ioc_;
  tcp::acceptor acceptor_;
  std::shared_ptr<Shared> shared_;
};

}  // namespace octosim::http
