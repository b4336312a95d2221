#include "http/http_session.hpp"

#include <algorithm>
#include <boost/asio/dispatch.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/write.hpp>

#include "engine/internals.hpp"
#include "foxglove/foxglove_protocol.hpp"
#include "http/foxglove_session.hpp"
#include "http/problem.hpp"
#include "http/stream_session.hpp"
#include "http/text_util.hpp"
#include "store/run_id.hpp"

namespace octosim::http {

namespace {
/// A request's body limit: a sweep file (POST /api/sweeps/import) and a sweep spec (POST
/// /api/sweeps) have their own, larger than the rest's.
std::size_t body_limit_for(const ServerOptions& o, bhttp::verb method, std::string_view path) {
  if (method == bhttp::verb::post && path == "/api/sweeps/import")
    return std::max(o.body_limit, o.import_body_limit);
  if (method == bhttp::verb::post && path == "/api/sweeps") return std::max(o.body_limit, o.sweep_body_limit);
  return o.body_limit;
}

std::string client_key(const tcp::socket& s) {
  beast::error_code ec;
  const auto ep = s.remote_endpoint(ec);
  return ec ? std::string("unknown") : ep.address().to_string();
}
}  // namespace

HttpSession::HttpSession(tcp::socket&& socket, std::shared_ptr<Shared> shared)
    : client_(client_key(socket)),
      stream_(std::move(socket)),
      shared_(std::move(shared)),
      timer_(stream_.get_executor()) {
  shared_->connections.fetch_add(1);
}

HttpSession::~HttpSession() {
  shared_->connections.fetch_sub(1);
}

void HttpSession::run() {
  net::dispatch(stream_.get_executor(), beast::bind_front_handler(&HttpSession::do_read, shared_from_this()));
}

void HttpSession::do_read() {
  if (shared_->stopping) return do_close();
  parser_.emplace();
  // Until the target is known, the largest limit: Beast checks a Content-Length against it as
  // soon as the header is parsed. on_header sets the target's own.
  const auto& o = shared_->options;
  body_limit_ = std::max({o.body_limit, o.import_body_limit, o.sweep_body_limit});
  parser_->body_limit(body_limit_);
  parser_->header_limit(static_cast<std::uint32_t>(shared_->options.header_limit));
  stream_.expires_after(first_request_ ? shared_->options.read_timeout : shared_->options.idle_timeout);
  first_request_ = false;
  // The header first: the body's limit depends on the target (a sweep file may be large).
  bhttp::async_read_header(stream_, buffer_, *parser_,
                           beast::bind_front_handler(&HttpSession::on_header, shared_from_this()));
}

void HttpSession::on_header(beast::error_code ec, std::size_t n) {
  if (ec) return on_read(ec, n);
  const auto target = parser_->get().target();
  body_limit_ = body_limit_for(shared_->options, parser_->get().method(), target.substr(0, target.find('?')));
  parser_->body_limit(body_limit_);  // a chunked body is held to it as it comes
  if (parser_->content_length() && *parser_->content_length() > body_limit_)
    return on_read(bhttp::error::body_limit, 0);
  auto self = shared_from_this();
  auto read_body = [self] {
    bhttp::async_read(self->stream_, self->buffer_, *self->parser_,
                      beast::bind_front_handler(&HttpSession::on_read, self));
  };
  // A client that waits for "100 Continue" before a large body (curl does) gets it at once.
  if (beast::iequals(parser_->get()[bhttp::field::expect], "100-continue") &&
      parser_->content_length().value_or(0) <= body_limit_) {
    auto cont = std::make_shared<bhttp::response<bhttp::empty_body>>(bhttp::status::continue_, 11);
    return bhttp::async_write(stream_, *cont, [self, cont, read_body](beast::error_code e, std::size_t) {
      if (e) return self->do_close();
      read_body();
    });
  }
  read_body();
}

void HttpSession::on_read(beast::error_code ec, std::size_t) {
  if (ec == bhttp::error::end_of_stream) return do_close();
  if (ec == bhttp::error::body_limit)
    return reply_error(
        413, "the body is larger than " + std::to_string(body_limit_) + " bytes, this request's limit",
        "body-too-large");
  if (ec == bhttp::error::header_limit)
    return reply_error(431, "the request headers are larger than " +
                                std::to_string(shared_->options.header_limit) + " bytes");
  if (ec == beast::error::timeout || ec == net::error::eof || ec == net::error::connection_reset ||
      ec == net::error::operation_aborted)
    return do_close();
  if (ec) {
    // A malformed request: it still gets an answer.
    if (ec.category() == bhttp::make_error_code(bhttp::error::bad_method).category())
      return reply_error(400, "malformed HTTP request");
    return do_close();
  }
  stream_.expires_after(shared_->options.read_timeout);
  auto& msg = parser_->get();
  if (websocket::is_upgrade(msg)) return upgrade(parser_->release());
  Request req = to_request(msg);
  req.body = std::move(msg.body());
  req.client = client_;
  keep_alive_ = msg.keep_alive();
  head_ = msg.method() == bhttp::verb::head;
  version_ = msg.version();
  const std::uint64_t seq = ++seq_;
  answered_ = false;
  auto self = shared_from_this();
  shared_->api.handle(req, [self, seq](Response r) {
    net::post(self->stream_.get_executor(),
              [self, seq, r = std::move(r)]() mutable { self->respond(seq, std::move(r)); });
  });
  // Armed after handle() returns: an answer given during handle() is already queued ahead of
  // it; only a deferred one can time out.
  timer_.expires_after(shared_->options.command_timeout);
  timer_.async_wait([self, seq](beast::error_code e) {
    if (!e) self->respond(seq, problem(504, "the server did not answer in time", "timeout"));
  });
}

void HttpSession::respond(std::uint64_t seq, Response r) {
  if (seq != seq_ || answered_) return;
  answered_ = true;
  timer_.cancel();
  write(std::move(r));
}

void HttpSession::reply_error(int status, std::string detail, std::string slug) {
  keep_alive_ = false;
  head_ = false;
  drain_ = true;
  answered_ = true;
  Response r = problem(status, std::move(detail), std::move(slug));
  r.close = true;
  write(std::move(r));
}

template <class Res>
void HttpSession::common_headers(Res& res, const Response& r) {
  res.set(bhttp::field::server, "octosim");
  if (!r.content_type.empty()) res.set(bhttp::field::content_type, r.content_type);
  res.set("X-Content-Type-Options", "nosniff");
  if (r.content_type.starts_with("application/json") || r.content_type.starts_with(kProblemJson))
    res.set(bhttp::field::cache_control, "no-store");
  for (const auto& [k, v] : r.headers) res.set(k, v);
  res.keep_alive(keep_alive_ && !r.close && !shared_->stopping);
}

void HttpSession::write(Response r) {
  shared_->api.metrics().count_request(r.status);
  stream_.expires_after(shared_->options.read_timeout);
  const auto status = static_cast<bhttp::status>(r.status);
  if (r.stream && !head_) return write_streamed(std::move(r));
  if (head_ || r.status == 204 || r.status == 304) {
    auto res = std::make_shared<bhttp::response<bhttp::empty_body>>(status, version_);
    common_headers(*res, r);
    if (r.stream)
      res->chunked(version_ >= 11);
    else if (r.status != 204 && r.status != 304)
      res->content_length(r.body.size());
    bhttp::async_write(stream_, *res, [self = shared_from_this(), res](beast::error_code ec, std::size_t) {
      self->on_write(ec, !res->keep_alive());
    });
    return;
  }
  auto res = std::make_shared<bhttp::response<bhttp::string_body>>(status, version_, std::move(r.body));
  common_headers(*res, r);
  res->prepare_payload();
  bhttp::async_write(stream_, *res, [self = shared_from_this(), res](beast::error_code ec, std::size_t) {
    self->on_write(ec, !res->keep_alive());
  });
}

void HttpSession::write_streamed(Response r) {
  chunked_ = version_ >= 11;
  if (!chunked_) keep_alive_ = false;  // HTTP/1.0: the body ends when the connection does
  auto res =
      std::make_shared<bhttp::response<bhttp::empty_body>>(static_cast<bhttp::status>(r.status), version_);
  common_headers(*res, r);
  if (chunked_) res->chunked(true);
  auto sr = std::make_shared<bhttp::response_serializer<bhttp::empty_body>>(*res);
  bhttp::async_write_header(
      stream_, *sr,
      [self = shared_from_this(), res, sr, source = r.stream](beast::error_code ec, std::size_t) {
        if (ec) return self->on_write(ec, true);
        self->pull_next(source);
      });
}

void HttpSession::pull_next(std::shared_ptr<BodySource> source) {
  // The pending pull keeps the session alive: no socket operation does while it waits.
  source->pull([self = shared_from_this(), source](std::string piece, BodySource::State state) {
    net::post(self->stream_.get_executor(), [self, source, piece = std::move(piece), state]() mutable {
      self->on_piece(std::move(source), std::move(piece), state);
    });
  });
}

void HttpSession::on_piece(std::shared_ptr<BodySource> source, std::string piece, BodySource::State state) {
  using State = BodySource::State;
  if (state == State::failed || shared_->stopping)
    return do_close();                                   // no last chunk: the client sees it cut
  stream_.expires_after(shared_->options.read_timeout);  // a reader that stops is let go
  auto buf = std::make_shared<std::string>(std::move(piece));
  const bool last = state == State::last;
  auto self = shared_from_this();
  auto after = [self, buf, source, last](beast::error_code ec, std::size_t) {
    if (ec) return self->on_write(ec, true);
    if (!last) return self->pull_next(source);
    if (!self->chunked_) return self->on_write(ec, true);
    net::async_write(self->stream_, bhttp::make_chunk_last(),
                     [self](beast::error_code e, std::size_t) { self->on_write(e, !self->keep_alive_); });
  };
  if (buf->empty()) return after({}, 0);
  if (chunked_)
    net::async_write(stream_, bhttp::make_chunk(net::buffer(*buf)), std::move(after));
  else
    net::async_write(stream_, net::buffer(*buf), std::move(after));
}

void HttpSession::on_write(beast::error_code ec, bool close) {
  if (ec) {
    fail(ec, "http write");
    return do_close();
  }
  if (drain_) return drain();
  if (close) return do_close();
  do_read();
}

// After refusing a request mid-body: stop sending, read (and discard) what the client still
// sends for a little while, so it sees our answer rather than a reset.
void HttpSession::drain() {
  beast::error_code ec;
  stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
  stream_.expires_after(std::chrono::seconds(2));
  drain_buf_.resize(64 * 1024);
  do_drain();
}

void HttpSession::do_drain() {
  stream_.async_read_some(net::buffer(drain_buf_),
                          [self = shared_from_this()](beast::error_code ec, std::size_t n) {
                            self->drained_ += n;
                            if (ec || self->drained_ > (8u << 20)) return self->do_close();
                            self->do_drain();
                          });
}

void HttpSession::do_close() {
  beast::error_code ec;
  stream_.socket().shutdown(tcp::socket::shutdown_both, ec);
  stream_.close();
}

void HttpSession::upgrade(bhttp::request<bhttp::string_body> msg) {
  keep_alive_ = false;
  head_ = false;
  version_ = msg.version();
  Request req = to_request(msg);
  auto refuse_with = [&](Response r) {
    answered_ = true;
    r.close = true;
    write(std::move(r));
  };
  auto refuse = [&](int status, std::string detail) {
    refuse_with(problem(status, std::move(detail), "websocket"));
  };
  // /api/runs/{id}/stream (the dashboard's), /api/runs/{id}/foxglove and /api/foxglove
  constexpr std::string_view kPrefix = "/api/runs/", kStream = "/stream", kFoxglove = "/foxglove";
  const std::string& p = req.path;
  const bool all_runs = p == "/api/foxglove";
  const std::string_view suffix = p.ends_with(kFoxglove) ? kFoxglove : kStream;
  const bool foxglove = all_runs || suffix == kFoxglove;
  if (msg.method() != bhttp::verb::get || (!all_runs && (!p.starts_with(kPrefix) || !p.ends_with(suffix) ||
                                                         p.size() <= kPrefix.size() + suffix.size())))
    return refuse(
        404, "WebSockets are served at /api/runs/{id}/stream, /api/runs/{id}/foxglove and /api/foxglove");
  const std::string id = all_runs ? "" : p.substr(kPrefix.size(), p.size() - kPrefix.size() - suffix.size());
  Api& api = shared_->api;
  if (!api.origin_allowed(req)) return refuse(403, "this Origin may not open a WebSocket here");
  if (shared_->stopping) return refuse(503, "the server is stopping");
  if (!all_runs && !store::is_valid_run_id(id)) return refuse(404, "no run with this id");
  std::string subprotocol;
  if (foxglove) {
    auto chosen = foxglove::choose_subprotocol(req.header("sec-websocket-protocol"));
    if (!chosen)
      return refuse(400,
                    "a Foxglove WebSocket needs the subprotocol foxglove.sdk.v1 or foxglove.websocket.v1 "
                    "(Sec-WebSocket-Protocol); offered: \"" +
                        std::string(req.header("sec-websocket-protocol")) + "\"");
    subprotocol = std::move(*chosen);
  }
  if (shared_->ws_slots.fetch_add(1) >= shared_->options.max_ws_clients) {
    shared_->ws_slots.fetch_sub(1);
    Response r = problem(503, "too many WebSocket clients", "websocket");
    r.set_header("Retry-After", "5");
    r.close = true;
    answered_ = true;
    return write(std::move(r));
  }
  std::optional<control::Axis> internals;
  const auto q = parse_query(req.query);
  if (!q) {
    shared_->ws_slots.fetch_sub(1);
    return refuse_with(query_escape_problem(req.query));
  }
  std::string query_token;  // ?token=: a WebSocket cannot always send an Authorization header
  for (const auto& [k, v] : *q) {
    if (k == "token") query_token = v;
    if (k == "internals" && !foxglove && !v.empty()) {  // ?internals=x: that axis's internals from the start
      internals = engine::axis_from_name(v);
      if (!internals) {
        shared_->ws_slots.fetch_sub(1);
        return refuse_with(
            query_problem("internals", "must be one of x, y, z, phi, theta, psi, got " + quote_input(v)));
      }
    }
  }
  // Whether the run exists is the service's to say, off this thread: a run that does not is
  // refused with a 404 before the upgrade is accepted.
  // Who may send commands is decided per command (a lab class's owners); who this is, now.
  Caller caller = api.access().caller(req, query_token);
  shared_->api.metrics().count_request(101);
  beast::get_lowest_layer(stream_).expires_never();
  if (foxglove)
    return std::make_shared<FoxgloveSession>(stream_.release_socket(), shared_, id, std::move(caller),
                                             subprotocol)
        ->run(std::move(msg));
  std::make_shared<StreamSession>(stream_.release_socket(), shared_, id, std::move(caller), internals)
      ->run(std::move(msg));
}

}  // namespace octosim::http
