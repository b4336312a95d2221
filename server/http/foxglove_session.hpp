#pragma once
/// One Foxglove, Lichtblick or PlotJuggler viewer on the Foxglove WebSocket protocol
/// (foxglove_protocol.hpp), in one of two modes:
///   - one run (/api/runs/{id}/foxglove): the run's topics (/tf, /scene, /state, ...) as
///     channels, with the `time` capability (the viewer's clock follows the run's log time
///     through pause and pace) and `clientPublish` on /commands;
///   - every live run (/api/foxglove): each run's topics under /runs/{id}/..., advertised when
///     the run starts and unadvertised when it ends, so a viewer stays connected while runs come
///     and go; no `time` (runs have their own clocks); commands on /runs/{id}/commands.
/// The messages come from the run's FoxgloveFeed, shared with every other viewer of the run.
/// Same rules as the dashboard stream: a bounded queue per client, the oldest MessageData
/// dropped (and counted) when full, never slowing the run; Origin checked at the upgrade;
/// commands by the rules of http/access.hpp (with a token, only the teacher's; in a lab class,
/// the run's owner's too). Touched only on its strand.

#include <boost/asio/steady_timer.hpp>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>

#include "engine/command.hpp"
#include "foxglove/foxglove_feed.hpp"
#include "foxglove/foxglove_protocol.hpp"
#include "http/session_shared.hpp"

namespace octosim::http {

class FoxgloveSession : public ClosableSession,
                        public foxglove::FoxgloveListener,
                        public std::enable_shared_from_this<FoxgloveSession> {
 public:
  /// `run_id` empty: every live run. `subprotocol`: the one chosen from the client's offer.
  FoxgloveSession(tcp::socket&& socket, std::shared_ptr<Shared> shared, std::string run_id, Caller caller,
                  std::string subprotocol);
  ~FoxgloveSession() override;

  void run(bhttp::request<bhttp::string_body> req);
  void post_going_away() override;

  void feed_open(std::shared_ptr<const foxglove::FoxgloveFeedInfo> info) override;
  void feed_batch(const std::string& run_id, std::shared_ptr<const foxglove::FoxgloveBatch> batch) override;
  void feed_closed(const std::string& run_id, foxglove::FeedEnd why, const std::string& status) override;

 private:
  struct Out {
    bool binary = false;
    bool droppable = false;
    std::string head;                         // a text message, or a binary header
    std::shared_ptr<const std::string> body;  // a MessageData's payload
  };
  struct RunChannels {
    std::shared_ptr<foxglove::FoxgloveFeed> feed;
    std::map<int, std::uint32_t> channel_of_topic;  // by export_::Topic
    bool advertised = false;
  };
  struct Channel {
    std::string run_id;
    std::set<std::uint32_t> subscriptions;
  };

  bool all_runs() const { return run_id_.empty(); }
  void accept();
  void refuse(int status, std::string detail);
  void on_accept(beast::error_code ec);
  void on_open(std::shared_ptr<const foxglove::FoxgloveFeedInfo> info);
  void on_batch(const std::string& run_id, const foxglove::FoxgloveBatch& batch);
  void on_closed(const std::string& run_id, foxglove::FeedEnd why, const std::string& status);
  void poll_runs();
  void follow(const std::string& run_id);
  void forget(const std::string& run_id, bool unadvertise_channels);
  void send_text(std::string text);
  void send_status(foxglove::StatusLevel level, std::string message);
  void enqueue(Out out);
  void do_write();
  void on_write(beast::error_code ec, std::size_t);
  void do_read();
  void on_read(beast::error_code ec, std::size_t);
  void handle_text(std::string_view text);
  void handle_binary(std::string_view bytes);
  void publish(std::uint32_t client_channel, std::string_view payload);
  void send_command(const std::string& run, engine::Command command);
  void on_owner(const std::string& run, service::Outcome<service::Owner> owner);
  void close(websocket::close_code code);
  void stop_following();
  std::string topic_prefix(const std::string& run_id) const;

  websocket::stream<beast::tcp_stream> ws_;
  std::shared_ptr<Shared> shared_;
  const std::string run_id_;
  const Caller caller_;
  // In a lab class a student's commands to a run wait for its owner, looked up once; in order.
  std::map<std::string, service::Owner> owners_;
  std::map<std::string, std::deque<engine::Command>> awaiting_owner_;
  const std::string subprotocol_;
  bhttp::request<bhttp::string_body> req_;
  beast::flat_buffer rbuf_;
  boost::asio::steady_timer poll_timer_;

  std::map<std::string, RunChannels> runs_;
  std::set<std::string> ended_;  // runs that ended while live_ids() may still list them
  std::map<std::uint32_t, Channel> channels_;
  std::uint32_t next_channel_ = 1;
  std::map<std::uint32_t, std::uint32_t> subscriptions_;  // subscription id → channel id
  std::map<std::uint32_t, std::string> client_channels_;  // client channel id → run id
  std::string pending_advertise_;
  std::deque<Out> queue_;
  std::size_t queued_droppable_ = 0;
  std::optional<websocket::close_code> pending_close_;
  bool opened_ = false, writing_ = false, closing_ = false, refused_ = false;
};

}  // namespace octosim::http
