#include "engine/run_manager.hpp"

#include <algorithm>
#include <atomic>
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <chrono>
#include <cmath>
#include <deque>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "config/run_config_json.hpp"
#include "engine/run_report.hpp"

namespace octosim::engine {

namespace asio = boost::asio;
using nlohmann::json;
using SteadyClock = std::chrono::steady_clock;

const char* live_status_name(LiveStatus s) {
  switch (s) {
    case LiveStatus::queued:
      return "queued";
    case LiveStatus::running:
      return "running";
    case LiveStatus::paused:
      return "paused";
    case LiveStatus::completed:
      return "completed";
    case LiveStatus::diverged:
      return "diverged";
    case LiveStatus::cancelled:
      return "cancelled";
    case LiveStatus::failed:
      return "failed";
    case LiveStatus::interrupted:
      return "interrupted";
  }
  return "failed";
}

namespace {

constexpr auto kChunkBudget = std::chrono::microseconds(2000);  // work per chunk before yielding
constexpr double kStoreFlushSeconds = 0.25;                     // rows handed to the observer
constexpr double kProgressSeconds = 0.5;
constexpr double kFinishedLingerSeconds = 15.0;  // a finished run still answers subscribe()

double seconds_since(SteadyClock::time_point a, SteadyClock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

json event_json(const FlightEvent& e) {
  return json{{"type", "event"}, {"t", e.t}, {"kind", e.kind}, {"detail", e.detail}};
}

StreamMessage share(MessageKind kind, const json& j) {
  return {kind, std::make_shared<const std::string>(j.dump())};
}

/// Collects the rows a chunk records, flat, without allocating once warmed up.
struct ChunkRows final : TelemetrySink {
  std::vector<double> flat;
  int n_cols = 0;
  void row(const TelemetryRow& r) override {
    n_cols = r.size;
    flat.insert(flat.end(), r.v.begin(), r.v.begin() + r.size);
  }
};

}  // namespace

struct LiveRun {
  LiveRun(asio::io_context& io, std::string id_, const config::RunConfig& cfg)
      : id(std::move(id_)),
        config(cfg),
        strand(asio::make_strand(io)),
        timer(strand),
        estimates(cfg.controller.type == control::ControllerType::it2_adaptive ||
                  cfg.controller.type == control::ControllerType::t1_adaptive),
        pace(cfg.pace),
        n_cols(estimates ? kMaxColumns : kBaseColumns) {}

  const std::string id;
  const config::RunConfig config;
  asio::strand<asio::io_context::executor_type> strand;
  asio::steady_timer timer;
  std::atomic<bool> cancel_requested{false};
  const bool estimates;  // the controller reports s, F̂, ĝ: the rows carry those columns

  // Touched only on the strand.
  std::unique_ptr<Simulation> sim;
  bool paused = false;
  double pace;
  SteadyClock::time_point anchor_wall{};
  double anchor_sim = 0.0;
  SteadyClock::time_point last_store{}, last_frame{}, last_progress{};
  ChunkRows chunk;
  std::vector<double> store_rows;
  std::vector<double> frame_rows;
  double next_frame_row_t = -1.0;
  std::size_t events_seen = 0;
  double compute_seconds = 0.0;  // wall time inside chunks
  double cpu_seconds = 0.0;      // this run's share of its workers' CPU time
  long long steps_per_chunk = 500;

  // Shared with other threads under mu.
  mutable std::mutex mu;
  LiveStatus status = LiveStatus::queued;
  double sim_time = 0.0;
  double progress = 0.0;
  std::vector<FlightEvent> events;
  std::vector<std::weak_ptr<StreamSubscriber>> viewers;
  std::vector<double> history;  // thinned, flat
  int n_cols;
  long long history_stride = 1, history_seen = 0;
  std::optional<StreamMessage> end_message;  // once finished
  SteadyClock::time_point finished_at{};
  json run_json;  // config + id (status filled per hello)
};

struct RunManager::Impl {
  Impl(const EngineOptions& o, RunObserver* obs)
      : options(o), observer(obs), guard(asio::make_work_guard(io)) {
    if (options.workers <= 0) options.workers = std::max(1u, std::thread::hardware_concurrency());
    if (options.max_active <= 0) options.max_active = 4 * options.workers;
    for (int i = 0; i < options.workers; ++i) threads.emplace_back([this] { io.run(); });
  }

  EngineOptions options;
  RunObserver* observer;
  asio::io_context io;
  asio::executor_work_guard<asio::io_context::executor_type> guard;
  std::vector<std::thread> threads;

  mutable std::mutex mu;  // guards runs, queue, active
  std::map<std::string, std::shared_ptr<LiveRun>> runs;
  std::deque<std::shared_ptr<LiveRun>> queue;
  int active = 0;
  bool stopping = false;

  std::atomic<int> busy{0};
  std::atomic<std::uint64_t> total_steps{0};
  mutable std::mutex rate_mu;
  mutable SteadyClock::time_point rate_t = SteadyClock::now();
  mutable std::uint64_t rate_steps = 0;
  mutable double rate = 0.0;

  void start(const std::shared_ptr<LiveRun>& run) {
    asio::post(run->strand, [this, run] {
      try {
        run->sim = std::make_unique<Simulation>(run->config);
      } catch (const std::exception& e) {
        finish(run, LiveStatus::failed, std::string("could not start: ") + e.what());
        return;
      }
      {
        std::lock_guard lock(run->mu);
        run->status = LiveStatus::running;
      }
      if (observer) observer->on_started(run->id);
      const auto now = SteadyClock::now();
      run->anchor_wall = now;
      run->last_store = run->last_frame = run->last_progress = now;
      run->chunk.flat.reserve(1 << 16);
      chunk(run);
    });
  }

  void schedule(const std::shared_ptr<LiveRun>& run, std::chrono::steady_clock::duration wait) {
    if (wait <= std::chrono::steady_clock::duration::zero()) {
      asio::post(run->strand, [this, run] { chunk(run); });
      return;
    }
    run->timer.expires_after(wait);
    run->timer.async_wait([this, run](const boost::system::error_code& ec) {
      if (!ec) chunk(run);
    });
  }

  /// One slice of a run's life, on its strand.
  void chunk(const std::shared_ptr<LiveRun>& run) {
    if (!run->sim || run->end_message) return;
    if (run->cancel_requested.load()) return finish(run, LiveStatus::cancelled, "cancelled");
    if (run->paused) return;
    Simulation& sim = *run->sim;
    const auto start = SteadyClock::now();
    const double cpu0 = thread_cpu_seconds();
    long long steps = run->steps_per_chunk;
    if (run->pace > 0.0) {
      const double target = run->anchor_sim + run->pace * seconds_since(run->anchor_wall, start);
      steps =
          std::min(steps, static_cast<long long>(std::floor((target - sim.time()) / run->config.dt_control)));
    }
    busy.fetch_add(1);
    if (steps > 0) {
      run->chunk.flat.clear();
      const long long before = sim.step_index();
      try {
        sim.advance(steps, &run->chunk);
      } catch (const std::exception& e) {
        busy.fetch_sub(1);
        return finish(run, LiveStatus::failed, std::string("internal error: ") + e.what());
      }
      total_steps.fetch_add(static_cast<std::uint64_t>(sim.step_index() - before));
    }
    const auto end = SteadyClock::now();
    busy.fetch_sub(1);
    const double spent = seconds_since(start, end);
    run->compute_seconds += spent;
    run->cpu_seconds += thread_cpu_seconds() - cpu0;
    if (steps > 0 && spent > 0) {  // aim each chunk at kChunkBudget of work
      const double per_step = spent / static_cast<double>(steps);
      run->steps_per_chunk = std::clamp<long long>(
          static_cast<long long>(std::chrono::duration<double>(kChunkBudget).count() / per_step), 10, 200000);
    }
    publish(run, end);
    if (sim.finished()) {
      const RunOutcome& o = sim.outcome();
      return finish(run, o.status == RunStatus::completed ? LiveStatus::completed : LiveStatus::diverged,
                    o.reason);
    }
    if (stopping_now()) return;
    if (run->pace > 0.0) {
      // Wake when the next control step is due, or at the frame rate, whichever is sooner.
      const double due = (sim.time() + run->config.dt_control - run->anchor_sim) / run->pace;
      const double wait = std::min(due - seconds_since(run->anchor_wall, end), 0.5 / run->config.stream_hz);
      schedule(run, std::chrono::duration_cast<SteadyClock::duration>(
                        std::chrono::duration<double>(std::max(wait, 0.0))));
    } else {
      schedule(run, {});
    }
  }

  bool stopping_now() {
    std::lock_guard lock(mu);
    return stopping;
  }

  /// Hands rows and events to the observer, the history and the viewers.
  void publish(const std::shared_ptr<LiveRun>& run, SteadyClock::time_point now) {
    Simulation& sim = *run->sim;
    const int nc = run->chunk.n_cols;
    const auto& flat = run->chunk.flat;
    const std::size_t nrows = nc > 0 ? flat.size() / nc : 0;
    run->store_rows.insert(run->store_rows.end(), flat.begin(), flat.end());
    const double spacing = (run->pace > 0 ? run->pace : 1.0) / run->config.stream_hz;
    for (std::size_t r = 0; r < nrows; ++r) {
      const double t = flat[r * nc];
      if (t >= run->next_frame_row_t) {
        run->frame_rows.insert(run->frame_rows.end(), flat.begin() + r * nc, flat.begin() + (r + 1) * nc);
        run->next_frame_row_t = t + spacing * 0.999;
      }
    }
    std::vector<FlightEvent> fresh(sim.events().begin() + run->events_seen, sim.events().end());
    run->events_seen = sim.events().size();
    {
      std::lock_guard lock(run->mu);
      for (std::size_t r = 0; r < nrows; ++r) {
        if (run->history_seen++ % run->history_stride != 0) continue;
        run->history.insert(run->history.end(), flat.begin() + r * nc, flat.begin() + (r + 1) * nc);
      }
      if (nc > 0 && run->history.size() / nc > static_cast<std::size_t>(2 * options.history_rows)) {
        // Keep every other row and double the stride: the history stays bounded, evenly thinned.
        std::vector<double> thin;
        for (std::size_t r = 0; r < run->history.size() / nc; r += 2)
          thin.insert(thin.end(), run->history.begin() + r * nc, run->history.begin() + (r + 1) * nc);
        run->history.swap(thin);
        run->history_stride *= 2;
      }
      run->sim_time = sim.time();
      run->progress =
          static_cast<double>(sim.step_index()) / static_cast<double>(std::max(1LL, sim.total_steps()));
      run->events.insert(run->events.end(), fresh.begin(), fresh.end());
    }
    for (const FlightEvent& e : fresh) {
      if (observer) observer->on_event(run->id, e);
      broadcast(run, share(MessageKind::event, event_json(e)));
    }
    if (observer && !run->store_rows.empty() && seconds_since(run->last_store, now) >= kStoreFlushSeconds) {
      observer->on_rows(run->id, std::move(run->store_rows), run->n_cols);
      run->store_rows = {};
      run->last_store = now;
    }
    if (observer && seconds_since(run->last_progress, now) >= kProgressSeconds) {
      observer->on_progress(run->id, run->progress, run->sim_time);
      run->last_progress = now;
    }
    // The chunk's rows are consumed: a publish without a new chunk (a command, a wake-up before
    // the next step is due) must not hand them out again.
    run->chunk.flat.clear();
    if (seconds_since(run->last_frame, now) >= 1.0 / run->config.stream_hz) send_frame(run, now);
  }

  void send_frame(const std::shared_ptr<LiveRun>& run, SteadyClock::time_point now) {
    run->last_frame = now;
    if (run->frame_rows.empty()) return;
    json rows = json::array();
    const int nc = run->n_cols;
    for (std::size_t r = 0; r < run->frame_rows.size() / nc; ++r)
      rows.push_back(
          std::vector<double>(run->frame_rows.begin() + r * nc, run->frame_rows.begin() + (r + 1) * nc));
    run->frame_rows.clear();
    broadcast(
        run,
        share(MessageKind::frame,
              json{{"type", "frame"}, {"t", run->sim_time}, {"progress", run->progress}, {"rows", rows}}));
  }

  void broadcast(const std::shared_ptr<LiveRun>& run, const StreamMessage& msg) {
    std::vector<std::shared_ptr<StreamSubscriber>> targets;
    {
      std::lock_guard lock(run->mu);
      for (auto it = run->viewers.begin(); it != run->viewers.end();) {
        if (auto v = it->lock()) {
          targets.push_back(std::move(v));
          ++it;
        } else {
          it = run->viewers.erase(it);
        }
      }
    }
    for (auto& v : targets) v->deliver(msg);
  }

  void finish(const std::shared_ptr<LiveRun>& run, LiveStatus status, const std::string& reason) {
    if (run->end_message) return;
    run->timer.cancel();
    json metrics = json::object();
    double sim_time = 0.0;
    if (run->sim) {
      sim::Metrics m = run->sim->metrics();
      m.wall_time_s = run->compute_seconds;
      m.cpu_time_s = run->cpu_seconds;
      m.realtime_factor = run->compute_seconds > 0 ? run->sim->time() / run->compute_seconds : 0.0;
      metrics = metrics_to_json(m);
      sim_time = run->sim->time();
      send_frame(run, SteadyClock::now());
    }
    json end = {{"type", "end"}, {"status", live_status_name(status)}, {"metrics", metrics}, {"t", sim_time}};
    if (!reason.empty() && status != LiveStatus::completed) end["reason"] = reason;
    {
      std::lock_guard lock(run->mu);
      run->status = status;
      run->sim_time = sim_time;
      if (status == LiveStatus::completed) run->progress = 1.0;
      run->end_message = share(MessageKind::end, end);
      run->finished_at = SteadyClock::now();
    }
    if (observer)
      observer->on_finished(run->id, status, reason, metrics, std::move(run->store_rows), run->n_cols,
                            sim_time);
    run->store_rows = {};
    broadcast(run, *run->end_message);
    {
      std::lock_guard lock(run->mu);
      run->viewers.clear();
    }
    std::shared_ptr<LiveRun> next;
    {
      std::lock_guard lock(mu);
      --active;
      prune_locked();
      if (!stopping && !queue.empty() && active < options.max_active) {
        next = queue.front();
        queue.pop_front();
        ++active;
      }
    }
    if (next) start(next);
  }

  void prune_locked() {
    const auto now = SteadyClock::now();
    for (auto it = runs.begin(); it != runs.end();) {
      std::lock_guard lock(it->second->mu);
      if (it->second->end_message && seconds_since(it->second->finished_at, now) > kFinishedLingerSeconds)
        it = runs.erase(it);
      else
        ++it;
    }
  }

  std::shared_ptr<LiveRun> find(const std::string& id) const {
    std::lock_guard lock(mu);
    auto it = runs.find(id);
    return it == runs.end() ? nullptr : it->second;
  }

  json hello(const std::shared_ptr<LiveRun>& run) {
    // Called with run->mu held.
    json h = {{"type", "hello"}};
    json r = run->run_json;
    r["status"] = live_status_name(run->status);
    r["progress"] = run->progress;
    r["t"] = run->sim_time;
    h["run"] = r;
    h["columns"] = telemetry_columns(run->estimates);
    json rows = json::array();
    const int nc = run->n_cols;
    if (nc > 0) {
      const std::size_t n = run->history.size() / nc;
      const std::size_t step =
          std::max<std::size_t>(1, (n + options.history_rows - 1) / options.history_rows);
      for (std::size_t i = 0; i < n; i += step)
        rows.push_back(
            std::vector<double>(run->history.begin() + i * nc, run->history.begin() + (i + 1) * nc));
    }
    h["history"] = rows;
    json events = json::array();
    for (const auto& e : run->events) events.push_back(event_json(e));
    h["events"] = events;
    return h;
  }

  void apply(const std::shared_ptr<LiveRun>& run, const Command& cmd,
             const std::function<void(const json&)>& reply) {
    if (!run->sim || run->end_message) {
      reply(json{{"type", "error"}, {"id", cmd.id}, {"detail", "the run is not running"}});
      return;
    }
    Simulation& sim = *run->sim;
    bool resume = false;
    std::visit(
        [&](const auto& c) {
          using T = std::decay_t<decltype(c)>;
          if constexpr (std::is_same_v<T, SetpointCommand>) {
            sim.command_setpoint(c.target, c.blend);
          } else if constexpr (std::is_same_v<T, PauseCommand>) {
            if (!run->paused) {
              run->paused = true;
              run->timer.cancel();
              sim.note_event("pause", "paused");
              std::lock_guard lock(run->mu);
              run->status = LiveStatus::paused;
            }
          } else if constexpr (std::is_same_v<T, ResumeCommand>) {
            if (run->paused) {
              run->paused = false;
              resume = true;
              sim.note_event("resume", "resumed");
              std::lock_guard lock(run->mu);
              run->status = LiveStatus::running;
            }
          } else if constexpr (std::is_same_v<T, PaceCommand>) {
            run->pace = c.value;
            resume = !run->paused;
            char buf[64];
            std::snprintf(buf, sizeof buf, "pace %g", c.value);
            sim.note_event("pace", buf);
          } else if constexpr (std::is_same_v<T, GustCommand>) {
            sim.command_gust(c.accel, c.duration);
          } else if constexpr (std::is_same_v<T, FaultCommand>) {
            sim.command_fault(c.rotor, c.effectiveness, c.known_to_allocator);
          } else if constexpr (std::is_same_v<T, MassCommand>) {
            sim.command_mass(c.scale);
          }
        },
        cmd.body);
    run->anchor_wall = SteadyClock::now();
    run->anchor_sim = sim.time();
    reply(json{{"type", "ack"}, {"id", cmd.id}, {"command", command_name(cmd.body)}, {"t", sim.time()}});
    publish(run, SteadyClock::now());  // the command's event goes out now, even while paused
    if (resume) {
      run->timer.cancel();
      schedule(run, {});
    }
  }
};

RunManager::RunManager(const EngineOptions& options, RunObserver* observer)
    : impl_(std::make_unique<Impl>(options, observer)) {}

RunManager::~RunManager() {
  shutdown();
}

bool RunManager::can_accept() const {
  std::lock_guard lock(impl_->mu);
  return !impl_->stopping && (impl_->active < impl_->options.max_active ||
                              static_cast<int>(impl_->queue.size()) < impl_->options.max_queued);
}

SubmitResult RunManager::submit(const std::string& id, const config::RunConfig& config) {
  auto run = std::make_shared<LiveRun>(impl_->io, id, config);
  run->run_json = config::to_json(config);
  run->run_json["id"] = id;
  bool start_now = false;
  {
    std::lock_guard lock(impl_->mu);
    if (impl_->stopping) return SubmitResult::queue_full;
    if (impl_->runs.count(id)) return SubmitResult::duplicate;
    impl_->prune_locked();
    if (impl_->active < impl_->options.max_active) {
      ++impl_->active;
      start_now = true;
    } else if (static_cast<int>(impl_->queue.size()) < impl_->options.max_queued) {
      impl_->queue.push_back(run);
    } else {
      return SubmitResult::queue_full;
    }
    impl_->runs[id] = run;
  }
  if (start_now) impl_->start(run);
  return SubmitResult::accepted;
}

bool RunManager::cancel(const std::string& id) {
  auto run = impl_->find(id);
  if (!run) return false;
  {
    std::lock_guard lock(run->mu);
    if (run->end_message) return false;
  }
  bool was_queued = false;
  {
    std::lock_guard lock(impl_->mu);
    auto it = std::find(impl_->queue.begin(), impl_->queue.end(), run);
    if (it != impl_->queue.end()) {
      impl_->queue.erase(it);
      was_queued = true;
      ++impl_->active;  // finish() releases a slot
    }
  }
  run->cancel_requested.store(true);
  asio::post(run->strand, [impl = impl_.get(), run, was_queued] {
    if (was_queued || (run->sim && run->paused))
      impl->finish(run, LiveStatus::cancelled, "cancelled");
    else
      impl->chunk(run);  // sees cancel_requested at once (a pending timer may fire later: harmless)
  });
  return true;
}

bool RunManager::command(const std::string& id, Command cmd, std::function<void(const json&)> reply) {
  auto run = impl_->find(id);
  if (!run) return false;
  asio::post(run->strand, [impl = impl_.get(), run, cmd = std::move(cmd), reply = std::move(reply)] {
    impl->apply(run, cmd, reply);
  });
  return true;
}

bool RunManager::subscribe(const std::string& id, std::shared_ptr<StreamSubscriber> viewer) {
  auto run = impl_->find(id);
  if (!run) return false;
  {
    std::lock_guard lock(run->mu);
    const StreamMessage hello = share(MessageKind::hello, impl_->hello(run));
    const std::optional<StreamMessage> end = run->end_message;
    // Delivered under the lock (deliver() only queues): no frame can overtake the hello, since
    // broadcast() reads the viewer list under the same lock.
    viewer->deliver(hello);
    if (end)
      viewer->deliver(*end);
    else
      run->viewers.push_back(viewer);
  }
  return true;
}

void RunManager::unsubscribe(const std::string& id, const StreamSubscriber* viewer) {
  auto run = impl_->find(id);
  if (!run) return;
  std::lock_guard lock(run->mu);
  std::erase_if(run->viewers, [viewer](const std::weak_ptr<StreamSubscriber>& w) {
    auto s = w.lock();
    return !s || s.get() == viewer;
  });
}

std::optional<RunSnapshot> RunManager::snapshot(const std::string& id) const {
  auto run = impl_->find(id);
  if (!run) return std::nullopt;
  std::lock_guard lock(run->mu);
  return RunSnapshot{run->id, run->status, run->sim_time, run->progress, run->config.pace, run->events};
}

std::vector<std::string> RunManager::live_ids() const {
  std::lock_guard lock(impl_->mu);
  std::vector<std::string> ids;
  for (const auto& [id, run] : impl_->runs) {
    std::lock_guard rl(run->mu);
    if (!run->end_message) ids.push_back(id);
  }
  return ids;
}

EngineStats RunManager::stats() const {
  EngineStats s;
  std::vector<std::shared_ptr<LiveRun>> runs;
  {
    std::lock_guard lock(impl_->mu);
    s.queued = static_cast<int>(impl_->queue.size());
    s.active = impl_->active;
    for (const auto& [id, run] : impl_->runs) runs.push_back(run);
  }
  for (const auto& run : runs) {
    std::lock_guard lock(run->mu);
    s.viewers += static_cast<int>(run->viewers.size());
  }
  s.workers = impl_->options.workers;
  s.busy_workers = impl_->busy.load();
  s.total_steps = impl_->total_steps.load();
  {
    std::lock_guard lock(impl_->rate_mu);
    const auto now = SteadyClock::now();
    const double dt = seconds_since(impl_->rate_t, now);
    if (dt >= 0.5) {
      impl_->rate = static_cast<double>(s.total_steps - impl_->rate_steps) / dt;
      impl_->rate_steps = s.total_steps;
      impl_->rate_t = now;
    }
    s.steps_per_second = impl_->rate;
  }
  return s;
}

void RunManager::shutdown() {
  std::vector<std::shared_ptr<LiveRun>> runs;
  {
    std::lock_guard lock(impl_->mu);
    if (impl_->stopping && impl_->threads.empty()) return;
    impl_->stopping = true;
    for (const auto& [id, run] : impl_->runs) runs.push_back(run);
    impl_->queue.clear();
  }
  for (const auto& run : runs)
    asio::post(run->strand, [impl = impl_.get(), run] {
      impl->finish(run, LiveStatus::interrupted, "the server stopped");
    });
  impl_->guard.reset();
  for (auto& t : impl_->threads)
    if (t.joinable()) t.join();
  impl_->threads.clear();
}

}  // namespace octosim::engine
