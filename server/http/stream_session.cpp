#include "http/stream_session.hpp"

#include <boost/asio/post.hpp>
#include <boost/asio/write.hpp>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "config/run_config_json.hpp"
#include "engine/command_json.hpp"
#include "engine/internals.hpp"
#include "http/problem.hpp"
#include "http/run_views.hpp"
#include "http/stream_json.hpp"
#include "http/stream_messages.hpp"
#include "http/text_util.hpp"
#include "http/websocket_upgrade.hpp"

namespace octosim::http {

using nlohmann::json;

/// The engine's handle on this session: it does not keep the session alive.
class StreamSession::Viewer final : public engine::StreamSubscriber {
 public:
  explicit Viewer(std::weak_ptr<StreamSession> s) : session_(std::move(s)) {}
  void deliver(engine::StreamMessage message) override {
    if (auto s = session_.lock()) s->post_message(std::move(message));
  }

 private:
  std::weak_ptr<StreamSession> session_;
};

StreamSession::StreamSession(tcp::socket&& socket, std::shared_ptr<Shared> shared, std::string run_id,
                             Caller caller, std::optional<control::Axis> internals)
    : ws_(std::move(socket)),
      shared_(std::move(shared)),
      run_id_(std::move(run_id)),
      caller_(std::move(caller)),
      internals_at_connect_(internals) {}

StreamSession::~StreamSession() {
  if (opened_) shared_->api.metrics().ws_closed();
  {
    std::lock_guard lock(shared_->mutex);
    shared_->streams.erase(this);
  }
  shared_->ws_slots.fetch_sub(1);
}

void StreamSession::run(bhttp::request<bhttp::string_body> req) {
  req_ = std::move(req);
  {
    std::lock_guard lock(shared_->mutex);
    shared_->streams[this] = weak_from_this();
  }
  viewer_ = std::make_shared<Viewer>(weak_from_this());
  std::weak_ptr<StreamSession> weak = weak_from_this();
  auto self = shared_from_this();
  shared_->api.service().open_stream(run_id_, viewer_, [self](service::Outcome<service::OpenedStream> o) {
    net::post(self->ws_.get_executor(),
              [self, o = std::move(o)]() mutable { self->on_opened(std::move(o)); });
  });
}

void StreamSession::on_opened(service::Outcome<service::OpenedStream> opened) {
  if (!opened.ok()) {
    const bool missing = opened.problem().kind == service::Refusal::not_found;
    return refuse(missing ? 404 : 500, missing ? "no run with this id" : "internal error");
  }
  subscribed_ = opened.value().live;
  if (subscribed_ && internals_at_connect_)
    shared_->api.service().stream_internals(run_id_, viewer_.get(), internals_at_connect_);
  if (auto& stored = opened.value().stored) {
    queue_.push_back(
        {engine::MessageKind::hello, std::make_shared<const std::string>(stored_hello(*stored))});
    queue_.push_back(
        {engine::MessageKind::end, std::make_shared<const std::string>(stored_end(stored->record))});
  }
  if (shared_->stopping) return refuse(503, "the server is stopping");
  prepare_accept(ws_, shared_->options);
  ws_.async_accept(req_, beast::bind_front_handler(&StreamSession::on_accept, shared_from_this()));
}

// An HTTP answer instead of the upgrade (the run does not exist, the server is stopping).
void StreamSession::refuse(int status, std::string detail) {
  unsubscribe();
  queue_.clear();
  closing_ = true;
  refuse_upgrade(ws_, req_.version(), status, std::move(detail), shared_->options, shared_from_this());
}

void StreamSession::post_message(engine::StreamMessage msg) {
  net::post(ws_.get_executor(),
            [self = shared_from_this(), msg = std::move(msg)]() mutable { self->enqueue(std::move(msg)); });
}

void StreamSession::post_going_away() {
  net::post(ws_.get_executor(), [self = shared_from_this()] {
    if (self->opened_) self->close(websocket::close_code::going_away);
  });
}

void StreamSession::on_accept(beast::error_code ec) {
  if (ec) {
    unsubscribe();
    return fail(ec, "websocket accept");
  }
  opened_ = true;
  shared_->api.metrics().ws_opened();
  if (shared_->stopping) return close(websocket::close_code::going_away);
  if (!queue_.empty()) do_write();  // what came while the upgrade was being accepted
  do_read();
}

void StreamSession::enqueue(engine::StreamMessage msg) {
  if (closing_) return;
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
  if (opened_ && !writing_) do_write();
}

void StreamSession::count_drop() {
  ++dropped_;
  shared_->api.metrics().frames_dropped(1);
}

void StreamSession::do_write() {
  writing_ = true;
  ws_.text(true);
  ws_.async_write(net::buffer(*queue_.front().text),
                  beast::bind_front_handler(&StreamSession::on_write, shared_from_this()));
}

void StreamSession::on_write(beast::error_code ec, std::size_t) {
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

void StreamSession::do_read() {
  ws_.async_read(rbuf_, beast::bind_front_handler(&StreamSession::on_read, shared_from_this()));
}

void StreamSession::on_read(beast::error_code ec, std::size_t) {
  if (ec) {
    unsubscribe();
    closing_ = true;
    queue_.clear();
    return fail(ec, "websocket read");
  }
  const std::string text = beast::buffers_to_string(rbuf_.data());
  rbuf_.consume(rbuf_.size());
  handle_message(text);
  do_read();
}

void StreamSession::handle_message(const std::string& text) {
  if (!ws_.got_text()) return send_error(json(nullptr), "messages must be JSON text");
  if (json_nesting_depth(text, 32) > 32) return send_error(json(nullptr), "JSON nesting deeper than 32");
  json doc;
  if (auto err = config::parse_json_text(text, 32, doc)) return send_error(json(nullptr), err->message());
  json id = nullptr;
  if (doc.is_object())
    if (auto it = doc.find("id"); it != doc.end() && (it->is_string() || it->is_number())) id = *it;
  if (doc.is_object() && doc.value("type", "") == "internals") return handle_internals(doc, id);
  if (!doc.is_object() || doc.value("type", "") != "command")
    return send_error(id, "expected {\"type\":\"command\", ...} or {\"type\":\"internals\", \"axis\": ...}");
  const Access& access = shared_->api.access();
  if (!access.needs_owner(caller_)) {
    if (auto refused = access.may_change(caller_, nullptr, "run", "command"))
      return send_error(id, access.mode() == AccessMode::token
                                ? "this server needs the token to send commands (?token=)"
                                : refused->detail + " (or connect with ?token=)");
  }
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
  if (!access.needs_owner(caller_)) return send_command(id, std::move(*parsed.command));
  if (owner_) {
    if (auto refused = access.may_change(caller_, &*owner_, "run", "command"))
      return send_error(id, refused->detail);
    return send_command(id, std::move(*parsed.command));
  }
  awaiting_owner_.emplace_back(id, std::move(*parsed.command));
  if (owner_lookup_) return;
  owner_lookup_ = true;
  std::weak_ptr<StreamSession> weak = weak_from_this();
  shared_->api.service().owner(run_id_, [weak](service::Outcome<service::Owner> o) {
    if (auto s = weak.lock())
      net::post(s->ws_.get_executor(), [s, o = std::move(o)]() mutable { s->on_owner(std::move(o)); });
  });
}

void StreamSession::on_owner(service::Outcome<service::Owner> owner) {
  owner_lookup_ = false;
  auto waiting = std::move(awaiting_owner_);
  awaiting_owner_.clear();
  if (!owner.ok()) {
    for (auto& [id, command] : waiting) send_error(id, "the run is not live");
    return;
  }
  owner_ = std::move(owner.value());
  const Access& access = shared_->api.access();
  for (auto& [id, command] : waiting) {
    if (auto refused = access.may_change(caller_, &*owner_, "run", "command"))
      send_error(id, refused->detail);
    else
      send_command(id, std::move(command));
  }
}

void StreamSession::send_command(const json& id, engine::Command command) {
  std::weak_ptr<StreamSession> weak = weak_from_this();
  shared_->api.service().command(
      run_id_, std::move(command), [weak, id](service::Outcome<engine::CommandReply> r) {
        auto s = weak.lock();
        if (!s) return;
        if (!r.ok()) return s->post_error(id, "the run is not live");
        const auto kind = r.value().ok ? engine::MessageKind::ack : engine::MessageKind::error;
        s->post_message({kind, JsonStreamEncoder().reply(r.value())});
      });
}

// {"type":"internals","axis":"x"} asks for one axis's internals, "axis":null stops them. Read
// only, so no token is needed. Answered with an ack like a command's, or an error.
void StreamSession::handle_internals(const json& doc, const json& id) {
  const auto it = doc.find("axis");
  std::optional<control::Axis> axis;
  if (it == doc.end() || !(it->is_null() || it->is_string()))
    return send_error(id, "/axis: must be one of x, y, z, phi, theta, psi, or null");
  if (it->is_string()) {
    axis = engine::axis_from_name(it->get<std::string>());
    if (!axis) return send_error(id, "/axis: must be one of x, y, z, phi, theta, psi, or null");
  }
  if (!subscribed_)
    return send_error(id, "the run is not live: its internals are at GET /api/runs/{id}/internals");
  const std::optional<double> t = shared_->api.service().stream_internals(run_id_, viewer_.get(), axis);
  if (!t) return send_error(id, "the run is not live: its internals are at GET /api/runs/{id}/internals");
  json ack = {{"type", "ack"},
              {"id", id},
              {"command", "internals"},
              {"axis", axis ? json(control::kAxisNames[control::idx(*axis)]) : json(nullptr)},
              {"t", *t}};
  enqueue({engine::MessageKind::ack, std::make_shared<const std::string>(dump_json(ack))});
}

void StreamSession::post_error(const json& id, const std::string& detail) {
  net::post(ws_.get_executor(), [self = shared_from_this(), id, detail] { self->send_error(id, detail); });
}

void StreamSession::send_error(const json& id, const std::string& detail) {
  json e = {{"type", "error"}, {"id", id}, {"detail", detail}};
  enqueue({engine::MessageKind::error, std::make_shared<const std::string>(dump_json(e))});
}

void StreamSession::unsubscribe() {
  if (subscribed_) {
    subscribed_ = false;
    shared_->api.service().close_stream(run_id_, viewer_.get());
  }
}

void StreamSession::close(websocket::close_code code) {
  if (closing_) return;
  if (writing_) {
    // Let the message being written finish; drop the rest.
    while (queue_.size() > 1) queue_.pop_back();
    pending_close_ = code;
    return;
  }
  closing_ = true;
  unsubscribe();
  queue_.clear();
  ws_.async_close(code, [self = shared_from_this()](beast::error_code ec) {
    if (ec) fail(ec, "websocket close");
  });
}

}  // namespace octosim::http
