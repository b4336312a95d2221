#pragma once
/// One live run as Foxglove topics, shared by every Foxglove viewer of that run. The feed is the
/// run's one stream subscriber (whatever the number of viewers): it turns the stream's hello,
/// frames, events and end into the messages of the MCAP export's topics (FoxgloveMessages:
/// the same topics, schemas and log times as a downloaded .mcap file), encodes each once, and
/// hands them in batches to its listeners (FoxgloveSession), which pick what their clients
/// subscribed to.
///
/// All the work happens on the feed's own strand on the server's I/O threads: the run's worker
/// only queues the stream message it already encoded, so viewers cost the run nothing more than
/// one dashboard viewer does. A feed lives while a listener holds it; the last one to go
/// unsubscribes it from the run.
///
/// Log times: the run's started_at (the store's, as in the MCAP export) + the row's t. A feed
/// opened while its run is still queued asks the store again at the first frame.
///
/// The run's file is the reference: every message a feed sends is one its MCAP file holds, at
/// the same log time, byte for byte (FoxgloveMessages in RowFeed::live mode, /metrics stamped as
/// the file stamps it). The stream's frames carry the recorded rows thinned to stream_hz, so
/// the feed sends the file's row messages for the rows that came, /scene's vehicle at the scene
/// rows that came, and a piece of the paths only when all its rows came: with
/// stream_hz ≥ pace / (record_every · dt_control) every row comes and the feed sends the file's
/// messages one for one (from the scene row after it joined).

#include <boost/asio/any_io_executor.hpp>
#include <boost/asio/strand.hpp>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "export/foxglove_messages.hpp"
#include "export/mcap_export.hpp"
#include "service/run_service.hpp"

namespace octosim::foxglove {

/// One topic message, encoded once for every viewer.
struct FoxgloveMessage {
  export_::Topic topic;
  std::uint64_t log_time_ns = 0;
  std::shared_ptr<const std::string> payload;
};

/// What one stream message of the run became: its topic messages in time order, and the run's
/// time after them (for the protocol's Time message).
struct FoxgloveBatch {
  std::vector<FoxgloveMessage> messages;
  std::optional<std::uint64_t> time_ns;
};

/// The run a feed shows, once known.
struct FoxgloveFeedInfo {
  std::string run_id, name, scenario, controller;
  std::vector<export_::TopicSpec> topics;
  std::uint64_t start_ns = 0;  // log time of t = 0
};

/// Why a feed has nothing (more) to send.
enum class FeedEnd {
  not_found,  // no run with this id
  not_live,   // the run is over (download its MCAP file instead)
  ended,      // the run ended while followed (its /metrics message came first)
  failed,     // the service failed
};

/// A Foxglove session as a feed sees it. Called on the feed's strand: only post onwards.
class FoxgloveListener {
 public:
  virtual ~FoxgloveListener() = default;
  virtual void feed_open(std::shared_ptr<const FoxgloveFeedInfo> info) = 0;
  virtual void feed_batch(const std::string& run_id, std::shared_ptr<const FoxgloveBatch> batch) = 0;
  /// `status`: the run's end status ("completed", ...) for FeedEnd::ended, else "".
  virtual void feed_closed(const std::string& run_id, FeedEnd why, const std::string& status) = 0;
};

class FoxgloveFeed : public std::enable_shared_from_this<FoxgloveFeed> {
 public:
  using Executor = boost::asio::strand<boost::asio::any_io_executor>;
  /// `frame_prefix` goes before base_link and rotor_k in /tf and /scene ("" or "<id>/", so the
  /// runs of one multi-run connection have their own frames under one world).
  FoxgloveFeed(Executor strand, service::RunService& service, std::string run_id, std::string frame_prefix);
  ~FoxgloveFeed();

  /// Adds a listener (any thread). It gets feed_open (or feed_closed) as soon as that is known,
  /// then the batches from then on.
  void add(std::shared_ptr<FoxgloveListener> listener);
  void remove(const FoxgloveListener* listener);  // any thread

  const std::string& run_id() const { return run_id_; }

 private:
  class Subscriber;
  void start();
  void ask_record();
  void on_record(service::Outcome<service::RunDetail> detail);
  void on_opened(service::Outcome<service::OpenedStream> opened);
  void on_stream(const std::string& text);
  void frame_rows(const nlohmann::json& rows);
  void emit_rows(const std::vector<double>& flat);
  void close(FeedEnd why, const std::string& status);
  void send(std::shared_ptr<const FoxgloveBatch> batch);
  std::vector<std::shared_ptr<FoxgloveListener>> targets();

  Executor strand_;
  service::RunService& service_;
  const std::string run_id_, frame_prefix_;
  std::shared_ptr<Subscriber> subscriber_;
  bool started_ = false, subscribed_ = false;

  // The strand's.
  std::shared_ptr<FoxgloveFeedInfo> info_;
  std::optional<export_::FoxgloveMessages> messages_;
  nlohmann::json run_json_;  // id, name, scenario, controller, status: the /metrics message's run
  std::optional<std::pair<FeedEnd, std::string>> closed_;
  bool start_known_ = false, asking_start_ = false;
  int start_asks_ = 0;
  double created_at_ = 0.0;
  std::vector<double> held_rows_;  // rows that came before the start was known (bounded)
  std::size_t n_cols_ = 0;
  export_::RowGrid grid_;
  std::optional<double> last_event_t_;
  std::vector<std::weak_ptr<FoxgloveListener>> listeners_;
};

/// The server's feeds, one per (run, frame prefix) while someone follows it.
class FoxgloveFeeds {
 public:
  FoxgloveFeeds(boost::asio::any_io_executor io, service::RunService& service);
  std::shared_ptr<FoxgloveFeed> follow(const std::string& run_id, bool prefixed_frames);

 private:
  boost::asio::any_io_executor io_;
  service::RunService& service_;
  std::mutex mu_;
  std::vector<std::pair<std::string, std::weak_ptr<FoxgloveFeed>>> feeds_;  // key: prefix + id
};

}  // namespace octosim::foxglove
