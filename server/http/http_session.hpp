#pragma once
/// One HTTP connection: reads a request within the limits, hands it to the Api, writes the
/// answer when it comes (from any thread, posted back to this session's strand), then reads the
/// next. A streamed body (Response::stream) is written chunk by chunk, the next piece pulled
/// only once the last is written. A WebSocket upgrade goes to a StreamSession. Internal.

#include <boost/asio/steady_timer.hpp>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "http/session_shared.hpp"

namespace octosim::http {

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket&& socket, std::shared_ptr<Shared> shared);
  ~HttpSession();
  void run();

 private:
  void do_read();
  void on_header(beast::error_code ec, std::size_t);
  void on_read(beast::error_code ec, std::size_t);
  std::size_t body_limit_ = 0;  // of the request being read
  void respond(std::uint64_t seq, Response r);
  void reply_error(int status, std::string detail, std::string slug = "");
  template <class Res>
  void common_headers(Res& res, const Response& r);
  void write(Response r);
  void write_streamed(Response r);
  void pull_next(std::shared_ptr<BodySource> source);
  void on_piece(std::shared_ptr<BodySource> source, std::string piece, BodySource::State state);
  void on_write(beast::error_code ec, bool close);
  void drain();
  void do_drain();
  void do_close();
  void upgrade(bhttp::request<bhttp::string_body> msg);

  std::string client_;
  beast::tcp_stream stream_;
  std::shared_ptr<Shared> shared_;
  net::steady_timer timer_;
  beast::flat_buffer buffer_;
  std::optional<bhttp::request_parser<bhttp::string_body>> parser_;
  std::vector<char> drain_buf_;
  std::size_t drained_ = 0;
  std::uint64_t seq_ = 0;
  unsigned version_ = 11;
  bool keep_alive_ = true, head_ = false, answered_ = false, drain_ = false, first_request_ = true;
  bool chunked_ = true;  // a streamed body to an HTTP/1.0 client goes raw, then the connection closes
};

}  // namespace octosim::http
