#include "foxglove/foxglove_feed.hpp"

#include <algorithm>
#include <boost/asio/post.hpp>
#include <cmath>
#include <limits>

#include "store/records.hpp"

namespace octosim::foxglove {

namespace net = boost::asio;
using nlohmann::json;

namespace {
/// Rows kept while the run's start is not yet in the store; a run's first frames only.
constexpr std::size_t kMaxHeldRows = 4096;
/// How many times the store is asked for started_at before created_at stands in for it.
constexpr int kMaxStartAsks = 50;

bool is_live_status(RunStatus s) {
  return s == RunStatus::queued || s == RunStatus::running;
}
}  // namespace

/// The run's viewer handle, held by the feed (the engine keeps only a weak one).
class FoxgloveFeed::Subscriber final : public engine::StreamSubscriber {
 public:
  explicit Subscriber(std::weak_ptr<FoxgloveFeed> feed) : feed_(std::move(feed)) {}
  void deliver(engine::StreamMessage message) override {
    auto feed = feed_.lock();
    if (!feed) return;
    net::post(feed->strand_, [feed, text = std::move(message.text)] { feed->on_stream(*text); });
  }

 private:
  std::weak_ptr<FoxgloveFeed> feed_;
};

FoxgloveFeed::FoxgloveFeed(Executor strand, service::RunService& service, std::string run_id,
                           std::string frame_prefix)
    : strand_(std::move(strand)),
      service_(service),
      run_id_(std::move(run_id)),
      frame_prefix_(std::move(frame_prefix)) {}

FoxgloveFeed::~FoxgloveFeed() {
  if (subscribed_) service_.close_stream(run_id_, subscriber_.get());
}

void FoxgloveFeed::add(std::shared_ptr<FoxgloveListener> listener) {
  net::post(strand_, [self = shared_from_this(), listener = std::move(listener)] {
    self->listeners_.push_back(listener);
    if (self->closed_)
      listener->feed_closed(self->run_id_, self->closed_->first, self->closed_->second);
    else if (self->info_ && self->subscribed_)
      listener->feed_open(self->info_);
    if (!self->started_) self->start();
  });
}

void FoxgloveFeed::remove(const FoxgloveListener* listener) {
  net::post(strand_, [self = shared_from_this(), listener] {
    std::erase_if(self->listeners_, [listener](const std::weak_ptr<FoxgloveListener>& w) {
      auto l = w.lock();
      return !l || l.get() == listener;
    });
  });
}

void FoxgloveFeed::start() {
  started_ = true;
  ask_record();
}

// The run's record (columns, plant, start), on the service's executor; answered on the strand.
void FoxgloveFeed::ask_record() {
  std::weak_ptr<FoxgloveFeed> weak = weak_from_this();
  service_.get(run_id_, [weak](service::Outcome<service::RunDetail> d) {
    if (auto self = weak.lock())
      net::post(self->strand_, [self, d = std::move(d)]() mutable { self->on_record(std::move(d)); });
  });
}

void FoxgloveFeed::on_record(service::Outcome<service::RunDetail> detail) {
  if (closed_) return;
  if (!detail.ok())
    return close(detail.problem().kind == service::Refusal::not_found ? FeedEnd::not_found : FeedEnd::failed,
                 "");
  const store::RunRecord& record = detail.value().run.record;
  if (info_) {  // the answer to asking for the start again
    asking_start_ = false;
    if (record.started_at) {
      info_->start_ns = export_::log_time_ns(*record.started_at, 0.0);
      start_known_ = true;
    } else if (++start_asks_ >= kMaxStartAsks) {
      info_->start_ns = export_::log_time_ns(created_at_, 0.0);
      start_known_ = true;
    }
    if (start_known_ && !held_rows_.empty()) {
      std::vector<double> held;
      held.swap(held_rows_);
      emit_rows(held);
    }
    return;
  }
  const bool live = detail.value().run.live.has_value() || is_live_status(record.status);
  if (!live) return close(FeedEnd::not_live, to_string(record.status));
  const export_::McapRunInfo run = export_::run_info(record);
  try {
    messages_.emplace(run.columns, run.plant, run.grid, export_::RowFeed::live, frame_prefix_);
  } catch (const std::exception&) {
    return close(FeedEnd::failed, "");
  }
  auto info = std::make_shared<FoxgloveFeedInfo>();
  info->run_id = record.id;
  info->name = record.name;
  info->scenario = record.scenario;
  info->controller = record.controller;
  info->topics = messages_->topics();
  created_at_ = record.created_at;
  if (record.started_at) {
    info->start_ns = export_::log_time_ns(*record.started_at, 0.0);
    start_known_ = true;
  }
  info_ = std::move(info);
  grid_ = run.grid;
  n_cols_ = run.columns.size();
  run_json_ = {{"id", record.id},
               {"name", record.name},
               {"scenario", record.scenario},
               {"controller", record.controller},
               {"status", "running"}};
  subscriber_ = std::make_shared<Subscriber>(weak_from_this());
  std::weak_ptr<FoxgloveFeed> weak = weak_from_this();
  service_.open_stream(run_id_, subscriber_, [weak](service::Outcome<service::OpenedStream> o) {
    if (auto self = weak.lock())
      net::post(self->strand_, [self, o = std::move(o)]() mutable { self->on_opened(std::move(o)); });
  });
}

void FoxgloveFeed::on_opened(service::Outcome<service::OpenedStream> opened) {
  if (closed_) return;
  if (!opened.ok())
    return close(opened.problem().kind == service::Refusal::not_found ? FeedEnd::not_found : FeedEnd::failed,
                 "");
  if (!opened.value().live) {
    const auto& stored = opened.value().stored;
    return close(FeedEnd::not_live, stored ? to_string(stored->record.status) : "");
  }
  subscribed_ = true;
  for (const auto& l : targets()) l->feed_open(info_);
}

void FoxgloveFeed::on_stream(const std::string& text) {
  if (closed_ || !messages_) return;
  json doc = json::parse(text, nullptr, false);
  if (!doc.is_object()) return;
  const std::string type = doc.value("type", "");
  if (type == "frame") {
    if (auto it = doc.find("rows"); it != doc.end()) frame_rows(*it);
  } else if (type == "event") {
    // The stream's event is the engine's (http/stream_json.cpp): its detail is the event's text.
    engine::FlightEvent e;
    e.t = doc.value("t", 0.0);
    e.kind = doc.value("kind", "");
    if (auto d = doc.find("detail"); d != doc.end() && d->is_string()) e.detail = d->get<std::string>();
    last_event_t_ = std::max(last_event_t_.value_or(e.t), e.t);
    auto batch = std::make_shared<FoxgloveBatch>();
    const auto ns = info_->start_ns + export_::log_time_ns(0.0, e.t);
    batch->messages.push_back(
        {export_::Topic::events, ns, std::make_shared<const std::string>(messages_->event(e, ns))});
    send(std::move(batch));
  } else if (type == "end") {
    const std::string status = doc.value("status", "completed");
    run_json_["status"] = status;
    auto batch = std::make_shared<FoxgloveBatch>();
    // Stamped as the file's (export/mcap_export.hpp): the run's last recorded row, which the
    // frames may have thinned out, or a later event.
    double t = grid_.last_row_t(doc.value("t", 0.0));
    if (last_event_t_) t = std::max(t, *last_event_t_);
    const auto ns = info_->start_ns + export_::log_time_ns(0.0, t);
    const json& metrics = doc.contains("metrics") && doc["metrics"].is_object() && !doc["metrics"].empty()
                              ? doc["metrics"]
                              : json(nullptr);
    batch->messages.push_back({export_::Topic::metrics, ns,
                               std::make_shared<const std::string>(messages_->metrics(run_json_, metrics))});
    send(std::move(batch));
    close(FeedEnd::ended, status);
  }
  // hello: the history is the dashboard's; a live Foxglove source starts at the present.
}

void FoxgloveFeed::frame_rows(const json& rows) {
  if (!rows.is_array()) return;
  std::vector<double> flat;
  flat.reserve(rows.size() * n_cols_);
  for (const auto& r : rows) {
    if (!r.is_array() || r.size() != n_cols_) continue;
    for (const auto& v : r)
      flat.push_back(v.is_number() ? v.get<double>() : std::numeric_limits<double>::quiet_NaN());
  }
  if (!start_known_) {
    if (held_rows_.size() + flat.size() <= kMaxHeldRows * n_cols_)
      held_rows_.insert(held_rows_.end(), flat.begin(), flat.end());
    if (!asking_start_) {
      asking_start_ = true;
      ask_record();
    }
    return;
  }
  emit_rows(flat);
}

void FoxgloveFeed::emit_rows(const std::vector<double>& flat) {
  if (n_cols_ == 0 || flat.empty()) return;
  auto batch = std::make_shared<FoxgloveBatch>();
  const std::size_t n = flat.size() / n_cols_;
  for (std::size_t r = 0; r < n; ++r) {
    const std::span<const double> row(flat.data() + r * n_cols_, n_cols_);
    const std::uint64_t ns = info_->start_ns + export_::log_time_ns(0.0, row[0]);
    messages_->row(row, ns, [&](export_::Topic topic, std::string_view text) {
      batch->messages.push_back({topic, ns, std::make_shared<const std::string>(text)});
    });
    batch->time_ns = ns;
  }
  send(std::move(batch));
}

void FoxgloveFeed::close(FeedEnd why, const std::string& status) {
  if (closed_) return;
  closed_.emplace(why, status);
  if (subscribed_) {
    subscribed_ = false;
    service_.close_stream(run_id_, subscriber_.get());
  }
  for (const auto& l : targets()) l->feed_closed(run_id_, why, status);
}

void FoxgloveFeed::send(std::shared_ptr<const FoxgloveBatch> batch) {
  if (batch->messages.empty() && !batch->time_ns) return;
  for (const auto& l : targets()) l->feed_batch(run_id_, batch);
}

std::vector<std::shared_ptr<FoxgloveListener>> FoxgloveFeed::targets() {
  std::vector<std::shared_ptr<FoxgloveListener>> out;
  out.reserve(listeners_.size());
  std::erase_if(listeners_, [&](const std::weak_ptr<FoxgloveListener>& w) {
    auto l = w.lock();
    if (!l) return true;
    out.push_back(std::move(l));
    return false;
  });
  return out;
}

// --- FoxgloveFeeds -------------------------------------------------------------------------------

FoxgloveFeeds::FoxgloveFeeds(net::any_io_executor io, service::RunService& service)
    : io_(std::move(io)), service_(service) {}

std::shared_ptr<FoxgloveFeed> FoxgloveFeeds::follow(const std::string& run_id, bool prefixed_frames) {
  const std::string prefix = prefixed_frames ? run_id + "/" : "";
  const std::string key = prefix + "|" + run_id;
  std::lock_guard lock(mu_);
  std::erase_if(feeds_, [](const auto& e) { return e.second.expired(); });
  for (const auto& [k, w] : feeds_)
    if (k == key)
      if (auto f = w.lock()) return f;
  auto feed = std::make_shared<FoxgloveFeed>(net::make_strand(io_), service_, run_id, prefix);
  feeds_.emplace_back(key, feed);
  return feed;
}

}  // namespace octosim::foxglove
