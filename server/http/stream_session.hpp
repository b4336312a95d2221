#pragma once
/// One WebSocket viewer of one run (/api/runs/{id}/stream). Before accepting the upgrade it asks
/// the run service to open the run's stream: a live run subscribes this session, a finished one
/// comes back from the store (sent as hello and end), and no run at all is a 404 answer instead
/// of an upgrade. Touched only on its strand. Server → client messages are queued (at most
/// ws_queue; when full the oldest frame not being written is dropped; hello, events, acks and
/// end are never dropped) and written one at a time. Internal to http/.

#include <boost/asio/steady_timer.hpp>
#include <deque>
#include <memory>
#include <optional>
#include <string>

#include "engine/run_manager.hpp"
#include "http/session_shared.hpp"
#include "service/run_service.hpp"

namespace octosim::http {

class StreamSession : public ClosableSession, public std::enable_shared_from_this<StreamSession> {
 public:
  /// `internals`: the axis `?internals=` asked for at connect, if any.
  /// `caller`: who opened it (the token's teacher, a student, nobody), for the commands.
  StreamSession(tcp::socket&& socket, std::shared_ptr<Shared> shared, std::string run_id, Caller caller,
                std::optional<control::Axis> internals = std::nullopt);
  ~StreamSession() override;

  void run(bhttp::request<bhttp::string_body> req);
  /// From any thread: queue a message (the engine's, or ours).
  void post_message(engine::StreamMessage msg);
  /// From any thread: close with "going away" (server shutdown).
  void post_going_away() override;

 private:
  class Viewer;
  void on_opened(service::Outcome<service::OpenedStream> opened);
  void refuse(int status, std::string detail);
  void on_accept(beast::error_code ec);
  void enqueue(engine::StreamMessage msg);
  void count_drop();
  void do_write();
  void on_write(beast::error_code ec, std::size_t);
  void do_read();
  void on_read(beast::error_code ec, std::size_t);
  void handle_message(const std::string& text);
  void handle_internals(const nlohmann::json& doc, const nlohmann::json& id);
  void send_command(const nlohmann::json& id, engine::Command command);
  void on_owner(service::Outcome<service::Owner> owner);
  void send_error(const nlohmann::json& id, const std::string& detail);
  void post_error(const nlohmann::json& id, const std::string& detail);  // from any thread
  void unsubscribe();
  void close(websocket::close_code code);

  websocket::stream<beast::tcp_stream> ws_;
  std::shared_ptr<Shared> shared_;
  std::string run_id_;
  Caller caller_;
  // In a lab class a student's commands wait for the run's owner, looked up once; in order.
  std::optional<service::Owner> owner_;
  bool owner_lookup_ = false;
  std::deque<std::pair<nlohmann::json, engine::Command>> awaiting_owner_;
  std::optional<control::Axis> internals_at_connect_;
  bhttp::request<bhttp::string_body> req_;
  beast::flat_buffer rbuf_;
  std::shared_ptr<Viewer> viewer_;
  std::deque<engine::StreamMessage> queue_;
  std::optional<websocket::close_code> pending_close_;
  std::uint64_t dropped_ = 0;
  bool opened_ = false, subscribed_ = false, writing_ = false, closing_ = false, close_after_write_ = false;
};

}  // namespace octosim::http
