#include "http/server.hpp"

#include <atomic>
#include <boost/asio/dispatch.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <mutex>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <thread>
#include <unordered_map>
#include <vector>

#include "engine/command_json.hpp"
#include "http/problem.hpp"
#include "http/stream_messages.hpp"
#include "http/text_util.hpp"
#include "store/run_id.hpp"

namespace octosim::http {

namespace beast = boost::beast;
namespace bhttp = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using nlohmann::json;

namespace {

/// Operations that end because the peer or the server closed are not worth a line.
void fail(beast::error_code ec, const char* what) {
  if (ec == net::error::operation_aborted || ec == websocket::error::closed || ec == net::error::eof ||
      ec == bhttp::error::end_of_stream || ec == beast::error::timeout ||
      ec == net::error::connection_reset || ec == net::error::broken_pipe || ec == net::error::not_connected)
    return;
  std::fprintf(stderr, "octosim serve: %s: %s\n", what, ec.message().c_str());
}

std::string client_key(const tcp::socket& s) {
  beast::error_code ec;
  const auto ep = s.remote_endpoint(ec);
  return ec ? std::string("unknown") : ep.address().to_string();
}

}  // namespace

class StreamSession;

/// What every session shares: options, the API, the live WebSocket sessions.
struct Shared {
  ServerOptions options;
  Api& api;
  std::atomic<bool> stopping{false};
  std::atomic<int> connections{0};
  std::atomic<int> ws_slots{0};  // reserved at upgrade, released when the session goes
  std::mutex mutex;
  std::unordered_map<StreamSession*, std::weak_ptr<StreamSession>> streams;

  Shared(ServerOptions o, Api& a) : options(std::move(o)), api(a) {}
};

// --- WebSocket ---------------------------------------------------------------------------------

/// One WebSocket viewer of one run. Touched only on its strand. Server → client messages are
/// queued (at most ws_queue; when full the oldest frame not being written is dropped; hello,
/// events, acks and end are never dropped) and written one at a time.
class StreamSession : public std::enable_shared_from_this<StreamSession> {
 public:
  StreamSession(tcp::socket&& socket, std::shared_ptr<Shared> shared, std::string run_id, bool may_command)
      : ws_(std::move(socket)),
        shared_(std::move(shared)),
        run_id_(std::move(run_id)),
        may_command_(may_command),
        retry_timer_(ws_.get_executor()) {}

  ~StreamSession() {
    if (opened_) shared_->api.metrics().ws_closed();
    {
      std::lock_guard lock(shared_->mutex);
      shared_->streams.erase(this);
    }
    shared_->ws_slots.fetch_sub(1);
  }

  void run(bhttp::request<bhttp::string_body> req) {
    beast::get_lowest_layer(ws_).expires_never();
    beast::error_code ec;
    beast::get_lowest_layer(ws_).socket().set_option(
        net::socket_base::send_buffer_size(static_cast<int>(shared_->options.ws_send_buffer)), ec);
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    websocket::permessage_deflate pmd;
    pmd.server_enable = false;
    pmd.client_enable = false;
    ws_.set_option(pmd);
    ws_.read_message_max(shared_->options.ws_message_limit);
    ws_.set_option(websocket::stream_base::decorator(
        [](websocket::response_type& res) { res.set(bhttp::field::server, "octosim"); }));
    req_ = std::move(req);
    ws_.async_accept(req_, beast::bind_front_handler(&StreamSession::on_accept, shared_from_this()));
  }

  /// From any thread: queue a message (the engine's, or ours).
  void post_message(engine::StreamMessage msg) {
    net::post(ws_.get_executor(),
              [self = shared_from_this(), msg = std::move(msg)]() mutable { self->enqueue(std::move(msg)); });
  }

  /// From any thread: close with "going away" (server shutdown).
  void post_going_away() {
    net::post(ws_.get_executor(),
              [self = shared_from_this()] { self->close(websocket::close_code::going_away); });
  }

 private:
  /// The engine's handle on this session: it does not keep the session alive.
  class Viewer final : public engine::StreamSubscriber {
   public:
    explicit Viewer(std::weak_ptr<StreamSession> s) : session_(std::move(s)) {}
    void deliver(engine::StreamMessage message) override {
      if (auto s = session_.lock()) s->post_message(std::move(message));
    }

   private:
    std::weak_ptr<StreamSession> session_;
  };

  void on_accept(beast::error_code ec) {
    if (ec) return fail(ec, "websocket accept");
    opened_ = true;
    shared_->api.metrics().ws_opened();
    {
      std::lock_guard lock(shared_->mutex);
      shared_->streams[this] = weak_from_this();
    }
    if (shared_->stopping) return close(websocket::close_code::going_away);
    viewer_ = std::make_shared<Viewer>(weak_from_this());
    if (shared_->api.runs().subscribe(run_id_, viewer_)) {
      subscribed_ = true;
    } else {
      send_stored();
    }
    do_read();
  }

  /// A run that is not live: hello and end from the store. A run the store still shows as
  /// unfinished is finishing now: ask again shortly.
  void send_stored() {
    std::optional<StoredStream> s;
    try {
      s = load_stored_stream(shared_->api.store().readers(), run_id_, shared_->api.options().history_rows);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "octosim serve: stream %s: %s\n", run_id_.c_str(), e.what());
    }
    if (!s) {
      send_error(json(nullptr), "no run with this id");
      close_after_write_ = true;
      return;
    }
    if (s->end.empty() && ++retries_ < 50) {
      retry_timer_.expires_after(std::chrono::milliseconds(100));
      retry_timer_.async_wait([self = shared_from_this()](beast::error_code ec) {
        if (ec || self->closing_) return;
        if (!self->subscribed_ && self->shared_->api.runs().subscribe(self->run_id_, self->viewer_))
          self->subscribed_ = true;
        else
          self->send_stored();
      });
      return;
    }
    enqueue({engine::MessageKind::hello, std::make_shared<const std::string>(std::move(s->hello))});
    if (s->end.empty())
      s->end = json{{"type", "end"}, {"status", store::to_string(s->status)}, {"metrics", nullptr}}.dump();
    enqueue({engine::MessageKind::end, std::make_shared<const std::string>(std::move(s->end))});
  }

  void enqueue(engine::StreamMessage msg) {
    if (closing_ || !opened_) return;
    const bool frame = msg.droppable();
    if (queue_.size() >= shared_->options.ws_queue) {
      // Drop the oldest frame that is not being written (index 0 is, while writing_).
      bool dropped = false;
      for (std::size_t i = writing_ ? 1 : 0; i < queue_.size(); ++i) {
        if (queue_[i].droppable()) {
          queue_.erase(queue_.begin() + static_cast<std::ptrdiff_t>(i));
          dropped = true;
          break;
        }
      }
      if (!dropped && frame) {
        count_drop();
        return;  // only non-frames are queued: this newest frame goes instead
      }
      if (dropped) count_drop();
    }
    // Whatever the messages are, the queue stays bounded: past 4 × ws_queue (only non-frames,
    // e.g. a flood of acks) the oldest message that is neither hello nor end goes.
    if (queue_.size() >= 4 * shared_->options.ws_queue) {
      for (std::size_t i = writing_ ? 1 : 0; i < queue_.size(); ++i) {
        if (queue_[i].kind != engine::MessageKind::hello && queue_[i].kind != engine::MessageKind::end) {
          queue_.erase(queue_.begin() + static_cast<std::ptrdiff_t>(i));
          count_drop();
          break;
        }
      }
    }
    queue_.push_back(std::move(msg));
    if (!writing_) do_write();
  }

  void count_drop() {
    ++dropped_;
    shared_->api.metrics().frames_dropped(1);
  }

  void do_write() {
    writing_ = true;
    ws_.text(true);
    ws_.async_write(net::buffer(*queue_.front().text),
                    beast::bind_front_handler(&StreamSession::on_write, shared_from_this()));
  }

  void on_write(beast::error_code ec, std::size_t) {
    writing_ = false;
    if (ec) {
      queue_.clear();
      unsubscribe();
      return fail(ec, "websocket write");
    }
    shared_->api.metrics().message_sent();
    const bool was_end = queue_.front().kind == engine::MessageKind::end;
    queue_.pop_front();
    if (was_end) close_after_write_ = true;
    if (!queue_.empty() && !closing_) return do_write();
    if (close_after_write_ || pending_close_)
      close(pending_close_ ? *pending_close_ : websocket::close_code::normal);
  }

  void do_read() {
    ws_.async_read(rbuf_, beast::bind_front_handler(&StreamSession::on_read, shared_from_this()));
  }

  void on_read(beast::error_code ec, std::size_t) {
    if (ec) {
      unsubscribe();
      retry_timer_.cancel();
      closing_ = true;
      queue_.clear();
      return fail(ec, "websocket read");
    }
    const std::string text = beast::buffers_to_string(rbuf_.data());
    rbuf_.consume(rbuf_.size());
    handle_message(text);
    do_read();
  }

  void handle_message(const std::string& text) {
    if (!ws_.got_text()) return send_error(json(nullptr), "messages must be JSON text");
    if (json_nesting_depth(text, 32) > 32) return send_error(json(nullptr), "JSON nesting deeper than 32");
    json doc;
    try {
      doc = json::parse(text);
    } catch (const json::parse_error& e) {
      return send_error(json(nullptr), "invalid JSON at byte " + std::to_string(e.byte));
    } catch (const json::exception&) {
      return send_error(json(nullptr), "invalid JSON: a number is out of range");
    }
    json id = nullptr;
    if (doc.is_object())
      if (auto it = doc.find("id"); it != doc.end() && (it->is_string() || it->is_number())) id = *it;
    if (!doc.is_object() || doc.value("type", "") != "command")
      return send_error(id, "expected {\"type\":\"command\", ...}");
    if (!may_command_) return send_error(id, "this server needs the token to send commands (?token=)");
    engine::CommandParse parsed;
    try {
      parsed = engine::parse_command(doc, true);
    } catch (const std::exception& e) {
      return send_error(id, "invalid command");
    }
    if (!parsed.command) {
      std::string detail;
      for (const auto& e : parsed.errors) detail += (detail.empty() ? "" : "; ") + e.message();
      return send_error(id, detail.empty() ? "invalid command" : detail);
    }
    std::weak_ptr<StreamSession> weak = weak_from_this();
    const bool live =
        shared_->api.runs().command(run_id_, std::move(*parsed.command), [weak](const json& reply) {
          if (auto s = weak.lock())
            s->post_message(
                {reply.value("type", "") == "ack" ? engine::MessageKind::ack : engine::MessageKind::error,
                 std::make_shared<const std::string>(
                     reply.dump(-1, ' ', false, json::error_handler_t::replace))});
        });
    if (!live) send_error(id, "the run is not live");
  }

  void send_error(const json& id, const std::string& detail) {
    json e = {{"type", "error"}, {"id", id}, {"detail", detail}};
    enqueue({engine::MessageKind::error,
             std::make_shared<const std::string>(e.dump(-1, ' ', false, json::error_handler_t::replace))});
  }

  void unsubscribe() {
    if (subscribed_) {
      subscribed_ = false;
      shared_->api.runs().unsubscribe(run_id_, viewer_.get());
    }
  }

  void close(websocket::close_code code) {
    if (closing_) return;
    if (writing_) {
      // Let the message being written finish; drop the rest.
      while (queue_.size() > 1) queue_.pop_back();
      pending_close_ = code;
      return;
    }
    closing_ = true;
    retry_timer_.cancel();
    unsubscribe();
    queue_.clear();
    ws_.async_close(code, [self = shared_from_this()](beast::error_code ec) {
      if (ec) fail(ec, "websocket close");
    });
  }

  websocket::stream<beast::tcp_stream> ws_;
  std::shared_ptr<Shared> shared_;
  std::string run_id_;
  bool may_command_;
  bhttp::request<bhttp::string_body> req_;
  beast::flat_buffer rbuf_;
  net::steady_timer retry_timer_;
  std::shared_ptr<Viewer> viewer_;
  std::deque<engine::StreamMessage> queue_;
  std::optional<websocket::close_code> pending_close_;
  std::uint64_t dropped_ = 0;
  int retries_ = 0;
  bool opened_ = false, subscribed_ = false, writing_ = false, closing_ = false, close_after_write_ = false;
};

// --- HTTP --------------------------------------------------------------------------------------

/// One HTTP connection: reads a request (within the limits), answers it, reads the next.
class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket&& socket, std::shared_ptr<Shared> shared)
      : client_(client_key(socket)),
        stream_(std::move(socket)),
        shared_(std::move(shared)),
        timer_(stream_.get_executor()) {
    shared_->connections.fetch_add(1);
  }
  ~HttpSession() { shared_->connections.fetch_sub(1); }

  void run() {
    net::dispatch(stream_.get_executor(),
                  beast::bind_front_handler(&HttpSession::do_read, shared_from_this()));
  }

 private:
  void do_read() {
    if (shared_->stopping) return do_close();
    parser_.emplace();
    parser_->body_limit(shared_->options.body_limit);
    parser_->header_limit(static_cast<std::uint32_t>(shared_->options.header_limit));
    stream_.expires_after(first_request_ ? shared_->options.read_timeout : shared_->options.idle_timeout);
    first_request_ = false;
    bhttp::async_read(stream_, buffer_, *parser_,
                      beast::bind_front_handler(&HttpSession::on_read, shared_from_this()));
  }

  void on_read(beast::error_code ec, std::size_t) {
    if (ec == bhttp::error::end_of_stream) return do_close();
    if (ec == bhttp::error::body_limit)
      return reply_error(413,
                         "the body is larger than " + std::to_string(shared_->options.body_limit) + " bytes");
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
    // it; only a deferred one (a live command) can time out.
    timer_.expires_after(shared_->options.command_timeout);
    timer_.async_wait([self, seq](beast::error_code e) {
      if (!e) self->respond(seq, problem(504, "the run did not answer in time", "timeout"));
    });
  }

  void respond(std::uint64_t seq, Response r) {
    if (seq != seq_ || answered_) return;
    answered_ = true;
    timer_.cancel();
    write(std::move(r));
  }

  void reply_error(int status, std::string detail) {
    keep_alive_ = false;
    head_ = false;
    drain_ = true;
    answered_ = true;
    Response r = problem(status, std::move(detail));
    r.close = true;
    write(std::move(r));
  }

  template <class Res>
  void common_headers(Res& res, const Response& r) {
    res.set(bhttp::field::server, "octosim");
    if (!r.content_type.empty()) res.set(bhttp::field::content_type, r.content_type);
    res.set("X-Content-Type-Options", "nosniff");
    if (r.content_type.starts_with("application/json") || r.content_type.starts_with(kProblemJson))
      res.set(bhttp::field::cache_control, "no-store");
    for (const auto& [k, v] : r.headers) res.set(k, v);
    res.keep_alive(keep_alive_ && !r.close && !shared_->stopping);
  }

  void write(Response r) {
    shared_->api.metrics().count_request(r.status);
    stream_.expires_after(shared_->options.read_timeout);
    const auto status = static_cast<bhttp::status>(r.status);
    if (head_ || r.status == 204 || r.status == 304) {
      auto res = std::make_shared<bhttp::response<bhttp::empty_body>>(status, version_);
      common_headers(*res, r);
      if (r.status != 204 && r.status != 304) res->content_length(r.body.size());
      bhttp::async_write(stream_, *res, [self = shared_from_this(), res](beast::error_code ec, std::size_t) {
        self->on_write(ec, !res->keep_alive());
      });
    } else {
      auto res = std::make_shared<bhttp::response<bhttp::string_body>>(status, version_, std::move(r.body));
      common_headers(*res, r);
      res->prepare_payload();
      bhttp::async_write(stream_, *res, [self = shared_from_this(), res](beast::error_code ec, std::size_t) {
        self->on_write(ec, !res->keep_alive());
      });
    }
  }

  void on_write(beast::error_code ec, bool close) {
    if (ec) return fail(ec, "http write");
    if (drain_) return drain();
    if (close) return do_close();
    buffer_.consume(0);
    do_read();
  }

  /// After refusing a request mid-body: stop sending, read (and discard) what the client still
  /// sends for a little while, so it sees our answer rather than a reset.
  void drain() {
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
    stream_.expires_after(std::chrono::seconds(2));
    drain_buf_.resize(64 * 1024);
    do_drain();
  }
  void do_drain() {
    stream_.async_read_some(net::buffer(drain_buf_),
                            [self = shared_from_this()](beast::error_code ec, std::size_t n) {
                              self->drained_ += n;
                              if (ec || self->drained_ > (8u << 20)) return self->do_close();
                              self->do_drain();
                            });
  }

  void do_close() {
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_both, ec);
    stream_.close();
  }

  void upgrade(bhttp::request<bhttp::string_body> msg) {
    keep_alive_ = false;
    head_ = false;
    version_ = msg.version();
    Request req;
    req.method = std::string(msg.method_string());
    req.target = std::string(msg.target());
    split_target(req);
    for (const auto& f : msg) {
      std::string name(f.name_string());
      for (auto& c : name) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c + 32 : c);
      req.headers.emplace_back(std::move(name), std::string(f.value()));
    }
    auto refuse = [&](int status, std::string detail) {
      answered_ = true;
      Response r = problem(status, std::move(detail), "websocket");
      r.close = true;
      write(std::move(r));
    };
    // /api/runs/{id}/stream
    constexpr std::string_view kPrefix = "/api/runs/", kSuffix = "/stream";
    const std::string& p = req.path;
    if (msg.method() != bhttp::verb::get || !p.starts_with(kPrefix) || !p.ends_with(kSuffix) ||
        p.size() <= kPrefix.size() + kSuffix.size())
      return refuse(404, "WebSockets are served at /api/runs/{id}/stream");
    const std::string id = p.substr(kPrefix.size(), p.size() - kPrefix.size() - kSuffix.size());
    Api& api = shared_->api;
    if (!api.origin_allowed(req)) return refuse(403, "this Origin may not open a WebSocket here");
    if (shared_->stopping) return refuse(503, "the server is stopping");
    if (!store::is_valid_run_id(id)) return refuse(404, "no run with this id");
    bool exists = api.runs().snapshot(id).has_value();
    if (!exists) {
      try {
        exists = api.store().readers().with(
            [&](store::RunRepository& repo) { return repo.get_status(id).has_value(); });
      } catch (const std::exception&) {
        exists = false;
      }
    }
    if (!exists) return refuse(404, "no run with this id");
    if (shared_->ws_slots.fetch_add(1) >= shared_->options.max_ws_clients) {
      shared_->ws_slots.fetch_sub(1);
      Response r = problem(503, "too many WebSocket clients", "websocket");
      r.set_header("Retry-After", "5");
      r.close = true;
      answered_ = true;
      return write(std::move(r));
    }
    bool may_command = api.authorized(req);
    if (!may_command && !api.options().token.empty()) {
      if (auto q = parse_query(req.query))
        for (const auto& [k, v] : *q)
          if (k == "token" && v == api.options().token) may_command = true;
    }
    shared_->api.metrics().count_request(101);
    beast::get_lowest_layer(stream_).expires_never();
    std::make_shared<StreamSession>(stream_.release_socket(), shared_, id, may_command)->run(std::move(msg));
  }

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
};

// --- Listener ------------------------------------------------------------------------------------

class Listener : public std::enable_shared_from_this<Listener> {
 public:
  Listener(net::io_context& ioc, std::shared_ptr<Shared> shared)
      : ioc_(ioc), acceptor_(net::make_strand(ioc)), shared_(std::move(shared)) {}

  void open(const tcp::endpoint& ep) {
    beast::error_code ec;
    acceptor_.open(ep.protocol(), ec);
    if (!ec) acceptor_.set_option(net::socket_base::reuse_address(true), ec);
    if (!ec) acceptor_.bind(ep, ec);
    if (!ec) acceptor_.listen(net::socket_base::max_listen_connections, ec);
    if (ec)
      throw std::runtime_error("cannot listen on " + ep.address().to_string() + ":" +
                               std::to_string(ep.port()) + ": " + ec.message());
  }
  std::uint16_t port() const { return acceptor_.local_endpoint().port(); }

  void run() { do_accept(); }
  void close() {
    net::post(acceptor_.get_executor(), [self = shared_from_this()] {
      beast::error_code ec;
      self->acceptor_.close(ec);
    });
  }

 private:
  void do_accept() {
    acceptor_.async_accept(net::make_strand(ioc_),
                           beast::bind_front_handler(&Listener::on_accept, shared_from_this()));
  }
  void on_accept(beast::error_code ec, tcp::socket socket) {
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

  net::io_context& ioc_;
  tcp::acceptor acceptor_;
  std::shared_ptr<Shared> shared_;
};

// --- Server --------------------------------------------------------------------------------------

struct Server::Impl {
  Impl(ServerOptions o, Api& api)
      : ioc(std::max(1, o.io_threads)),
        shared(std::make_shared<Shared>(std::move(o), api)),
        signals(ioc, SIGINT, SIGTERM) {}

  net::io_context ioc;
  std::shared_ptr<Shared> shared;
  std::shared_ptr<Listener> listener;
  net::signal_set signals;
  std::vector<std::thread> threads;
  std::mutex stop_mutex;
  std::condition_variable stop_cv;
  bool stop_requested = false;
  bool stopped = false;
};

Server::Server(ServerOptions options, Api& api) : impl_(std::make_unique<Impl>(std::move(options), api)) {}

Server::~Server() {
  stop(std::chrono::milliseconds(0));
}

void Server::start() {
  const auto& o = impl_->shared->options;
  beast::error_code ec;
  const auto address = net::ip::make_address(o.host, ec);
  if (ec) throw std::runtime_error("bad --host " + o.host + ": " + ec.message());
  impl_->listener = std::make_shared<Listener>(impl_->ioc, impl_->shared);
  impl_->listener->open(tcp::endpoint(address, o.port));
  impl_->listener->run();
  impl_->signals.async_wait([this](beast::error_code e, int) {
    if (!e) request_stop();
  });
  for (int i = 0; i < std::max(1, o.io_threads); ++i)
    impl_->threads.emplace_back([this] { impl_->ioc.run(); });
}

std::uint16_t Server::port() const {
  return impl_->listener ? impl_->listener->port() : 0;
}

void Server::request_stop() {
  std::lock_guard lock(impl_->stop_mutex);
  impl_->stop_requested = true;
  impl_->stop_cv.notify_all();
}

void Server::wait_for_stop_signal() {
  std::unique_lock lock(impl_->stop_mutex);
  impl_->stop_cv.wait(lock, [&] { return impl_->stop_requested; });
}

void Server::stop(std::chrono::milliseconds grace) {
  if (impl_->stopped) return;
  impl_->stopped = true;
  auto& shared = *impl_->shared;
  shared.stopping = true;
  if (impl_->listener) impl_->listener->close();
  std::vector<std::shared_ptr<StreamSession>> streams;
  {
    std::lock_guard lock(shared.mutex);
    for (auto& [p, w] : shared.streams)
      if (auto s = w.lock()) streams.push_back(std::move(s));
  }
  for (auto& s : streams) s->post_going_away();
  streams.clear();
  const auto deadline = std::chrono::steady_clock::now() + grace;
  while (std::chrono::steady_clock::now() < deadline) {
    {
      std::lock_guard lock(shared.mutex);
      if (shared.streams.empty()) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  beast::error_code ec;
  impl_->signals.cancel(ec);
  impl_->ioc.stop();
  for (auto& t : impl_->threads)
    if (t.joinable()) t.join();
  impl_->threads.clear();
}

}  // namespace octosim::http
