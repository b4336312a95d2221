#include "http/foxglove_session.hpp"

#include <array>
#include <boost/asio/post.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "engine/command_json.hpp"
#include "http/websocket_upgrade.hpp"

#ifndef OCTOSIM_VERSION
#define OCTOSIM_VERSION "0"
#endif

namespace octosim::http {

using nlohmann::json;
namespace fg = foxglove;

namespace {
/// A Foxglove client's queue holds one entry per topic message (a frame of the dashboard's
/// stream is ~10 here), so its bound is this many times the dashboard viewer's.
constexpr std::size_t kQueueFactor = 16;
/// Protocol replies (status, advertise) are never dropped; a client that provokes more than
/// this many unsent is closed instead.
constexpr std::size_t kMaxControlMessages = 1024;
constexpr auto kPollPeriod = std::chrono::milliseconds(250);

std::string session_id() {
  // Distinct per server start, so a viewer that reconnects to a restarted server starts afresh.
  static const std::string id = std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(
                                                   std::chrono::system_clock::now().time_since_epoch())
                                                   .count());
  return id;
}
}  // namespace

FoxgloveSession::FoxgloveSession(tcp::socket&& socket, std::shared_ptr<Shared> shared, std::string run_id,
                                 Caller caller, std::string subprotocol)
    : ws_(std::move(socket)),
      shared_(std::move(shared)),
      run_id_(std::move(run_id)),
      caller_(std::move(caller)),
      subprotocol_(std::move(subprotocol)),
      poll_timer_(ws_.get_executor()) {}

FoxgloveSession::~FoxgloveSession() {
  if (opened_) shared_->api.metrics().ws_closed();
  {
    std::lock_guard lock(shared_->mutex);
    shared_->streams.erase(this);
  }
  shared_->ws_slots.fetch_sub(1);
}

std::string FoxgloveSession::topic_prefix(const std::string& run_id) const {
  return all_runs() ? "/runs/" + run_id : "";
}

void FoxgloveSession::run(bhttp::request<bhttp::string_body> req) {
  req_ = std::move(req);
  {
    std::lock_guard lock(shared_->mutex);
    shared_->streams[this] = weak_from_this();
  }
  // One run: the upgrade waits for the feed to say whether the run is live (else a 404 or a
  // 409 answer). Every run: accepted at once; runs are followed as they appear.
  if (all_runs())
    net::dispatch(ws_.get_executor(), [self = shared_from_this()] { self->accept(); });
  else
    net::dispatch(ws_.get_executor(), [self = shared_from_this()] {
      // The feed holds its listeners weakly: until it answers, this wait keeps the session
      // (and gives up on a feed that does not answer).
      self->poll_timer_.expires_after(self->shared_->options.read_timeout);
      self->poll_timer_.async_wait([self](beast::error_code ec) {
        if (!ec && !self->opened_) self->refuse(503, "the run's stream did not open in time");
      });
      self->follow(self->run_id_);
    });
}

void FoxgloveSession::post_going_away() {
  net::post(ws_.get_executor(), [self = shared_from_this()] {
    if (self->opened_) self->close(websocket::close_code::going_away);
  });
}

// --- The feeds' calls (their strands) ------------------------------------------------------------

void FoxgloveSession::feed_open(std::shared_ptr<const foxglove::FoxgloveFeedInfo> info) {
  net::post(ws_.get_executor(), [self = shared_from_this(), info = std::move(info)] { self->on_open(info); });
}

void FoxgloveSession::feed_batch(const std::string& run_id,
                                 std::shared_ptr<const foxglove::FoxgloveBatch> batch) {
  net::post(ws_.get_executor(), [self = shared_from_this(), run_id, batch = std::move(batch)] {
    self->on_batch(run_id, *batch);
  });
}

void FoxgloveSession::feed_closed(const std::string& run_id, foxglove::FeedEnd why,
                                  const std::string& status) {
  net::post(ws_.get_executor(),
            [self = shared_from_this(), run_id, why, status] { self->on_closed(run_id, why, status); });
}

// --- Opening -------------------------------------------------------------------------------------

void FoxgloveSession::follow(const std::string& run_id) {
  if (closing_ || runs_.count(run_id)) return;
  RunChannels& r = runs_[run_id];
  r.feed = shared_->foxglove->follow(run_id, all_runs());
  r.feed->add(shared_from_this());
}

void FoxgloveSession::accept() {
  poll_timer_.cancel();
  if (shared_->stopping) return refuse(503, "the server is stopping");
  prepare_accept(ws_, shared_->options, subprotocol_);
  ws_.async_accept(req_, beast::bind_front_handler(&FoxgloveSession::on_accept, shared_from_this()));
}

void FoxgloveSession::refuse(int status, std::string detail) {
  if (refused_) return;
  refused_ = closing_ = true;
  stop_following();
  poll_timer_.cancel();
  refuse_upgrade(ws_, req_.version(), status, std::move(detail), shared_->options, shared_from_this());
}

void FoxgloveSession::on_accept(beast::error_code ec) {
  if (ec) {
    closing_ = true;
    stop_following();
    return fail(ec, "foxglove accept");
  }
  opened_ = true;
  shared_->api.metrics().ws_opened();
  if (shared_->stopping) return close(websocket::close_code::going_away);
  std::vector<std::string> capabilities{"clientPublish"};
  if (!all_runs()) capabilities.insert(capabilities.begin(), "time");
  std::vector<std::pair<std::string, std::string>> metadata{
      {"octosim", OCTOSIM_VERSION},
      {"log_time", "the run's start (wall clock) + simulated t, in ns since the epoch"},
      {"commands", all_runs() ? "/runs/{id}/commands (JSON, as POST /api/runs/{id}/commands)"
                              : "/commands (JSON, as POST /api/runs/{id}/commands)"}};
  if (!all_runs()) metadata.emplace_back("run", run_id_);
  send_text(fg::server_info("octosim", capabilities, all_runs() ? session_id() : session_id() + "/" + run_id_,
                            metadata));
  if (!pending_advertise_.empty())
    send_text(std::move(pending_advertise_));  // one run: known before the upgrade
  if (all_runs()) poll_runs();
  do_read();
}

void FoxgloveSession::on_open(std::shared_ptr<const foxglove::FoxgloveFeedInfo> info) {
  if (closing_) return;
  auto it = runs_.find(info->run_id);
  if (it == runs_.end() || it->second.advertised) return;
  RunChannels& r = it->second;
  std::vector<fg::ChannelInfo> list;
  for (const auto& t : info->topics) {
    const std::uint32_t id = next_channel_++;
    r.channel_of_topic[static_cast<int>(t.topic)] = id;
    channels_[id] = Channel{info->run_id, {}};
    list.push_back({id, topic_prefix(info->run_id) + t.name, t.schema_name, t.schema});
  }
  r.advertised = true;
  if (!all_runs() && !opened_) {
    // The advertise goes right after the serverInfo that on_accept sends first.
    pending_advertise_ = fg::advertise(list);
    return accept();
  }
  send_text(fg::advertise(list));
}

void FoxgloveSession::on_closed(const std::string& run_id, foxglove::FeedEnd why, const std::string& status) {
  if (closing_) return;
  if (!all_runs()) {
    if (!opened_) {
      if (why == foxglove::FeedEnd::not_found) return refuse(404, "no run with this id");
      if (why == foxglove::FeedEnd::not_live)
        return refuse(409, "run " + run_id + " is not live (" + status +
                               "): open its file instead, GET /api/runs/" + run_id +
                               "/telemetry?format=mcap");
      return refuse(500, "internal error");
    }
    // The channels stay (the viewer keeps what it has); the run says how it ended.
    if (why == foxglove::FeedEnd::ended)
      send_status(fg::StatusLevel::info, "run " + run_id + " " + status + "; its file: GET /api/runs/" +
                                             run_id + "/telemetry?format=mcap");
    return stop_following();
  }
  ended_.insert(run_id);
  forget(run_id, true);
}

// --- Every live run ------------------------------------------------------------------------------

void FoxgloveSession::poll_runs() {
  if (closing_) return;
  const std::vector<std::string> live = shared_->api.service().live_ids();
  const std::set<std::string> now(live.begin(), live.end());
  for (const auto& id : live)
    if (!ended_.count(id)) follow(id);
  std::erase_if(ended_, [&](const std::string& id) { return !now.count(id); });
  poll_timer_.expires_after(kPollPeriod);
  poll_timer_.async_wait([self = shared_from_this()](beast::error_code ec) {
    if (!ec) self->poll_runs();
  });
}

void FoxgloveSession::forget(const std::string& run_id, bool unadvertise_channels) {
  auto it = runs_.find(run_id);
  if (it == runs_.end()) return;
  std::vector<std::uint32_t> ids;
  for (const auto& [topic, ch] : it->second.channel_of_topic) {
    ids.push_back(ch);
    if (auto c = channels_.find(ch); c != channels_.end()) {
      for (auto sub : c->second.subscriptions) subscriptions_.erase(sub);
      channels_.erase(c);
    }
  }
  std::erase_if(client_channels_, [&](const auto& e) { return e.second == run_id; });
  if (it->second.feed) it->second.feed->remove(this);
  const bool advertised = it->second.advertised;
  runs_.erase(it);
  if (unadvertise_channels && advertised && !ids.empty()) send_text(fg::unadvertise(ids));
}

void FoxgloveSession::stop_following() {
  poll_timer_.cancel();
  for (auto& [id, r] : runs_)
    if (r.feed) r.feed->remove(this);
  if (!all_runs()) {
    // One run: keep the channels (ids stay valid for the viewer), drop the feed.
    for (auto& [id, r] : runs_) r.feed.reset();
    return;
  }
  runs_.clear();
}

// --- Messages ------------------------------------------------------------------------------------

void FoxgloveSession::on_batch(const std::string& run_id, const foxglove::FoxgloveBatch& batch) {
  if (closing_ || !opened_) return;
  auto it = runs_.find(run_id);
  if (it == runs_.end()) return;
  const auto& by_topic = it->second.channel_of_topic;
  for (const foxglove::FoxgloveMessage& m : batch.messages) {
    auto ch = by_topic.find(static_cast<int>(m.topic));
    if (ch == by_topic.end()) continue;
    auto c = channels_.find(ch->second);
    if (c == channels_.end()) continue;
    for (std::uint32_t sub : c->second.subscriptions) {
      const auto h = fg::message_data_header(sub, m.log_time_ns);
      enqueue({true, true, std::string(h.begin(), h.end()), m.payload});
    }
  }
  if (!all_runs() && batch.time_ns) {
    const auto t = fg::time_message(*batch.time_ns);
    enqueue({true, true, std::string(t.begin(), t.end()), nullptr});
  }
}

void FoxgloveSession::send_text(std::string text) {
  enqueue({false, false, std::move(text), nullptr});
}

void FoxgloveSession::send_status(fg::StatusLevel level, std::string message) {
  send_text(fg::status(level, message));
}

void FoxgloveSession::enqueue(Out out) {
  if (closing_) return;
  const std::size_t limit = kQueueFactor * shared_->options.ws_queue;
  if (out.droppable && queued_droppable_ >= limit) {
    // The oldest message not being written goes: the viewer sees the present, with gaps.
    for (std::size_t i = writing_ ? 1 : 0; i < queue_.size(); ++i)
      if (queue_[i].droppable) {
        queue_.erase(queue_.begin() + static_cast<std::ptrdiff_t>(i));
        --queued_droppable_;
        shared_->api.metrics().frames_dropped(1);
        break;
      }
  }
  if (!out.droppable && queue_.size() - queued_droppable_ >= kMaxControlMessages) {
    return close(websocket::close_code::policy_error);
  }
  if (out.droppable) ++queued_droppable_;
  queue_.push_back(std::move(out));
  if (opened_ && !writing_) do_write();
}

void FoxgloveSession::do_write() {
  writing_ = true;
  const Out& out = queue_.front();
  ws_.binary(out.binary);
  const std::array<net::const_buffer, 2> buffers{net::buffer(out.head),
                                                 out.body ? net::buffer(*out.body) : net::const_buffer()};
  ws_.async_write(buffers, beast::bind_front_handler(&FoxgloveSession::on_write, shared_from_this()));
}

void FoxgloveSession::on_write(beast::error_code ec, std::size_t) {
  writing_ = false;
  if (ec) {
    closing_ = true;
    queue_.clear();
    stop_following();
    return fail(ec, "foxglove write");
  }
  shared_->api.metrics().message_sent();
  if (queue_.front().droppable) --queued_droppable_;
  queue_.pop_front();
  if (pending_close_) return close(*pending_close_);
  if (!queue_.empty() && !closing_) do_write();
}

void FoxgloveSession::do_read() {
  ws_.async_read(rbuf_, beast::bind_front_handler(&FoxgloveSession::on_read, shared_from_this()));
}

void FoxgloveSession::on_read(beast::error_code ec, std::size_t) {
  if (ec) {
    closing_ = true;
    queue_.clear();
    stop_following();
    return fail(ec, "foxglove read");
  }
  const std::string bytes = beast::buffers_to_string(rbuf_.data());
  rbuf_.consume(rbuf_.size());
  if (ws_.got_text())
    handle_text(bytes);
  else
    handle_binary(bytes);
  do_read();
}

void FoxgloveSession::handle_text(std::string_view text) {
  const fg::ClientText msg = fg::parse_client_text(text);
  if (const auto* s = std::get_if<fg::Subscribe>(&msg)) {
    for (const auto& [sub, ch] : s->subscriptions) {
      if (subscriptions_.count(sub)) {
        send_status(fg::StatusLevel::error, "subscription id " + std::to_string(sub) + " is already in use");
        continue;
      }
      auto c = channels_.find(ch);
      if (c == channels_.end()) {
        send_status(fg::StatusLevel::warning, "no channel " + std::to_string(ch) + " (it may have ended)");
        continue;
      }
      subscriptions_[sub] = ch;
      c->second.subscriptions.insert(sub);
    }
  } else if (const auto* u = std::get_if<fg::Unsubscribe>(&msg)) {
    for (std::uint32_t sub : u->subscription_ids) {
      auto it = subscriptions_.find(sub);
      if (it == subscriptions_.end()) continue;
      if (auto c = channels_.find(it->second); c != channels_.end()) c->second.subscriptions.erase(sub);
      subscriptions_.erase(it);
    }
  } else if (const auto* a = std::get_if<fg::ClientAdvertise>(&msg)) {
    for (const auto& c : a->channels) {
      std::string run = run_id_;
      const std::string suffix = "/commands";
      if (all_runs() && c.topic.starts_with("/runs/") && c.topic.ends_with(suffix) &&
          c.topic.size() > 6 + suffix.size())
        run = c.topic.substr(6, c.topic.size() - 6 - suffix.size());
      const std::string expected = topic_prefix(run) + suffix;
      if (run.empty() || c.topic != expected) {
        send_status(fg::StatusLevel::error,
                    "octosim takes commands on " +
                        std::string(all_runs() ? "/runs/{id}/commands" : "/commands") + ", not on " +
                        c.topic);
        continue;
      }
      if (c.encoding != "json") {
        send_status(fg::StatusLevel::error, "commands are JSON (encoding \"json\"), not " + c.encoding);
        continue;
      }
      client_channels_[c.id] = run;
    }
  } else if (const auto* un = std::get_if<fg::ClientUnadvertise>(&msg)) {
    for (auto id : un->channel_ids) client_channels_.erase(id);
  } else if (const auto* x = std::get_if<fg::Unsupported>(&msg)) {
    send_status(fg::StatusLevel::warning, "octosim does not offer \"" + x->op + "\"");
  } else if (const auto* bad = std::get_if<fg::Malformed>(&msg)) {
    send_status(fg::StatusLevel::error, bad->detail);
  }
}

void FoxgloveSession::handle_binary(std::string_view bytes) {
  const fg::ClientBinary msg = fg::parse_client_binary(bytes);
  if (const auto* m = std::get_if<fg::ClientMessageData>(&msg)) return publish(m->channel_id, m->payload);
  if (const auto* x = std::get_if<fg::Unsupported>(&msg))
    return send_status(fg::StatusLevel::warning, "octosim does not offer " + x->op);
  if (const auto* bad = std::get_if<fg::Malformed>(&msg)) send_status(fg::StatusLevel::error, bad->detail);
}

void FoxgloveSession::publish(std::uint32_t client_channel, std::string_view payload) {
  auto it = client_channels_.find(client_channel);
  if (it == client_channels_.end())
    return send_status(fg::StatusLevel::error, "channel " + std::to_string(client_channel) +
                                                   " was not advertised (advertise /commands first)");
  const Access& access = shared_->api.access();
  if (!access.needs_owner(caller_)) {
    if (auto refused = access.may_change(caller_, nullptr, "run", "command"))
      return send_status(fg::StatusLevel::error,
                         access.mode() == AccessMode::token
                             ? "this server needs the token to send commands (connect with ?token=)"
                             : refused->detail + " (or connect with ?token=)");
  }
  json doc = json::parse(payload, nullptr, false);
  if (!doc.is_object()) return send_status(fg::StatusLevel::error, "a command is a JSON object");
  engine::CommandParse parsed;
  try {
    parsed = engine::parse_command(doc, false);
  } catch (const std::exception&) {
    return send_status(fg::StatusLevel::error, "invalid command");
  }
  if (!parsed.command) {
    std::string detail;
    for (const auto& e : parsed.errors) detail += (detail.empty() ? "" : "; ") + e.message();
    return send_status(fg::StatusLevel::error, detail.empty() ? "invalid command" : detail);
  }
  const std::string run = it->second;
  if (!access.needs_owner(caller_)) return send_command(run, std::move(*parsed.command));
  if (auto o = owners_.find(run); o != owners_.end()) {
    if (auto refused = access.may_change(caller_, &o->second, "run", "command"))
      return send_status(fg::StatusLevel::error, "run " + run + ": " + refused->detail);
    return send_command(run, std::move(*parsed.command));
  }
  auto& waiting = awaiting_owner_[run];
  waiting.push_back(std::move(*parsed.command));
  if (waiting.size() > 1) return;  // its owner is being looked up
  std::weak_ptr<FoxgloveSession> weak = weak_from_this();
  shared_->api.service().owner(run, [weak, run](service::Outcome<service::Owner> o) {
    if (auto s = weak.lock())
      net::post(s->ws_.get_executor(),
                [s, run, o = std::move(o)]() mutable { s->on_owner(run, std::move(o)); });
  });
}

void FoxgloveSession::on_owner(const std::string& run, service::Outcome<service::Owner> owner) {
  auto node = awaiting_owner_.extract(run);
  if (node.empty()) return;
  if (!owner.ok()) return send_status(fg::StatusLevel::error, "run " + run + " is not live");
  const service::Owner& o = owners_[run] = std::move(owner.value());
  for (auto& command : node.mapped()) {
    if (auto refused = shared_->api.access().may_change(caller_, &o, "run", "command"))
      send_status(fg::StatusLevel::error, "run " + run + ": " + refused->detail);
    else
      send_command(run, std::move(command));
  }
}

void FoxgloveSession::send_command(const std::string& run, engine::Command command) {
  std::weak_ptr<FoxgloveSession> weak = weak_from_this();
  shared_->api.service().command(
      run, std::move(command), [weak, run](service::Outcome<engine::CommandReply> r) {
        auto s = weak.lock();
        if (!s) return;
        std::string text;
        fg::StatusLevel level = fg::StatusLevel::info;
        if (!r.ok()) {
          level = fg::StatusLevel::error;
          text = "run " + run + " is not live";
        } else if (!r.value().ok) {
          level = fg::StatusLevel::error;
          text = r.value().detail;
        } else {
          char t[32];
          std::snprintf(t, sizeof t, "%.3f", r.value().t);
          text = r.value().command + " applied at t = " + t + " s";
        }
        net::post(s->ws_.get_executor(), [s, level, text] { s->send_status(level, text); });
      });
}

void FoxgloveSession::close(websocket::close_code code) {
  if (closing_ && !pending_close_) return;
  if (writing_) {
    while (queue_.size() > 1) queue_.pop_back();
    queued_droppable_ = queue_.front().droppable ? 1 : 0;
    pending_close_ = code;
    closing_ = true;
    return;
  }
  closing_ = true;
  pending_close_.reset();
  stop_following();
  queue_.clear();
  queued_droppable_ = 0;
  ws_.async_close(code, [self = shared_from_this()](beast::error_code ec) {
    if (ec) fail(ec, "foxglove close");
  });
}

}  // namespace octosim::http
