#include "http/listener.hpp"

#include <boost/asio/strand.hpp>
#include <cstdio>
#include <stdexcept>

#include "http/http_session.hpp"

namespace octosim::http {

void fail(beast::error_code ec, const char* what) {
  if (ec == net::error::operation_aborted || ec == websocket::error::closed || ec == net::error::eof ||
      ec == bhttp::error::end_of_stream || ec == beast::error::timeout ||
      ec == net::error::connection_reset || ec == net::error::broken_pipe || ec == net::error::not_connected)
    return;
  std::fprintf(stderr, "octosim serve: %s: %s\n", what, ec.message().c_str());
}

Request to_request(const bhttp::request<bhttp::string_body>& msg) {
  Request req;
  req.method = std::string(msg.method_string());
  req.target = std::string(msg.target());
  split_target(req);
  req.headers.reserve(16);
  for (const auto& f : msg) {
    std::string name(f.name_string());
    for (auto& c : name) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c + 32 : c);
    req.headers.emplace_back(std::move(name), std::string(f.value()));
  }
  return req;
}

Listener::Listener(net::io_context& ioc, std::shared_ptr<Shared> shared)
    : ioc_(ioc), acceptor_(net::make_strand(ioc)), shared_(std::move(shared)) {}

void Listener::open(const tcp::endpoint& ep) {
  beast::error_code ec;
  acceptor_.open(ep.protocol(), ec);
  if (!ec) acceptor_.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) acceptor_.bind(ep, ec);
  if (!ec) acceptor_.listen(net::socket_base::max_listen_connections, ec);
  if (ec)
    throw std::runtime_error("cannot listen on " + ep.address().to_string() + ":" +
                             std::to_string(ep.port()) + ": " + ec.message());
}

void Listener::close() {
  net::post(acceptor_.get_executor(), [self = shared_from_this()] {
    beast::error_code ec;
    self->acceptor_.close(ec);
  });
}

void Listener::do_accept() {
  acceptor_.async_accept(net::make_strand(ioc_),
                         beast::bind_front_handler(&Listener::on_accept, shared_from_this()));
}

void Listener::on_accept(beast::error_code ec, tcp::socket socket) {
  if (ec == net::error::operation_aborted || shared_->stopping) return;
  if (ec) {
    fail(ec, "accept");
  } else if (shared_->connections.load() >= shared_->options.max_connections) {
    beast::error_code ignored;
    socket.close(ignored);
  } else {
    beast::error_code ignored;
    socket.set_option(tcp::no_delay(true), ignored);
    std::make_shared<HttpSession>(std::move(socket), shared_)->run();
  }
  do_accept();
}

}  // namespace octosim::http
