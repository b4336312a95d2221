#include "http/websocket_upgrade.hpp"

#include "http/problem.hpp"

namespace octosim::http {

void prepare_accept(WsStream& ws, const ServerOptions& options, const std::string& subprotocol) {
  beast::get_lowest_layer(ws).expires_never();
  beast::error_code ec;
  beast::get_lowest_layer(ws).socket().set_option(
      net::socket_base::send_buffer_size(static_cast<int>(options.ws_send_buffer)), ec);
  ws.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
  websocket::permessage_deflate pmd;
  pmd.server_enable = false;
  pmd.client_enable = false;
  ws.set_option(pmd);
  ws.read_message_max(options.ws_message_limit);
  ws.set_option(websocket::stream_base::decorator([subprotocol](websocket::response_type& res) {
    res.set(bhttp::field::server, "octosim");
    if (!subprotocol.empty()) res.set(bhttp::field::sec_websocket_protocol, subprotocol);
  }));
}

void refuse_upgrade(WsStream& ws, unsigned http_version, int status, std::string detail,
                    const ServerOptions& options, std::shared_ptr<void> keep) {
  Response r = problem(status, std::move(detail), "websocket");
  auto res = std::make_shared<bhttp::response<bhttp::string_body>>(static_cast<bhttp::status>(status),
                                                                   http_version, std::move(r.body));
  res->set(bhttp::field::server, "octosim");
  res->set(bhttp::field::content_type, kProblemJson);
  res->keep_alive(false);
  res->prepare_payload();
  auto& tcp = beast::get_lowest_layer(ws);
  tcp.expires_after(options.read_timeout);
  bhttp::async_write(tcp, *res, [&ws, keep = std::move(keep), res](beast::error_code ec, std::size_t) {
    if (ec) fail(ec, "websocket refusal");
    beast::error_code ignored;
    beast::get_lowest_layer(ws).socket().shutdown(tcp::socket::shutdown_both, ignored);
  });
}

}  // namespace octosim::http
