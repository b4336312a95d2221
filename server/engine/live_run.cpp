#include "engine/live_run.hpp"

#include <algorithm>
#include <boost/asio/post.hpp>
#include <cmath>

#include "config/run_config_json.hpp"
#include "engine/internals.hpp"
#include "engine/run_report.hpp"
#include "engine/telemetry.hpp"

namespace octosim::engine {

namespace asio = boost::asio;

namespace {

constexpr auto kChunkBudget = std::chrono::microseconds(2000);  // work per chunk before yielding
constexpr double kStoreFlushSeconds = 0.25;                     // rows handed to the observer
// ... or sooner, once this many values wait: a fast run recording every step would otherwise
// hold a quarter second of its rows (~45 MB at 500x real time) between hand-overs.
constexpr std::size_t kStoreFlushValues = std::size_t{1} << 16;
constexpr double kProgressSeconds = 0.5;
// A paced run sleeps at least this long between chunks: waking for every 1 ms control step cost
// a live classroom run 7 % of a core in timer wake-ups alone; the viewers see frames at stream_hz
// (30 Hz by default) anyway, and a command waits at most this long more.
constexpr double kMinPacedSleepSeconds = 0.004;
// A running run tells the cost model what it cost every this much simulated time (and at its
// end): the budget learns a kind's cost from a class's first runs, not only once they end.
constexpr double kCostReportSimSeconds = 5.0;

double seconds_since(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

/// The controller reports s, F̂, ĝ: the rows carry those columns.

}  // namespace

LiveRun::LiveRun(asio::io_context& io, RunContext& context, std::string id, const config::RunConfig& config)
    : context_(context),
      id_(std::move(id)),
      config_(config),
      n_cols_(static_cast<int>(run_telemetry_columns(config).size())),
      strand_(asio::make_strand(io)),
      timer_(strand_),
      fanout_(context.encoder, id_, config, run_telemetry_columns(config), context.history_rows),
      pace_(config.pace) {}

void LiveRun::start() {
  asio::post(strand_, [self = shared_from_this()] { self->begin(); });
}

void LiveRun::cancel(bool never_started) {
  cancel_requested_.store(true);
  asio::post(strand_, [self = shared_from_this(), never_started] {
    // A run that holds a slot but has not begun sees the flag in begin().
    if (!self->finished_ && (self->sim_ || never_started)) self->finish(RunStatus::cancelled, "cancelled");
  });
}

void LiveRun::command(Command cmd, std::function<void(const CommandReply&)> reply) {
  asio::post(strand_, [self = shared_from_this(), cmd = std::move(cmd), reply = std::move(reply)] {
    self->apply(cmd, reply);
  });
}

void LiveRun::interrupt() {
  asio::post(strand_,
             [self = shared_from_this()] { self->finish(RunStatus::interrupted, "the server stopped"); });
}

void LiveRun::begin() {
  if (finished_) return;
  if (cancel_requested_.load()) return finish(RunStatus::cancelled, "cancelled");
  if (context_.stopping.load()) return finish(RunStatus::interrupted, "the server stopped");
  started_ = Clock::now();
  try {
    sim_ = std::make_unique<Simulation>(config_);
  } catch (const std::exception& e) {
    return finish(RunStatus::failed, std::string("could not start: ") + e.what());
  }
  fanout_.set_status(RunStatus::running);  // and out of the queue
  if (context_.observer) context_.observer->on_started(id_);
  const auto now = Clock::now();
  anchor_wall_ = now;
  last_store_ = last_progress_ = now;
  chunk_.flat.reserve(1 << 16);
  chunk();
}

void LiveRun::schedule(Clock::duration wait) {
  if (wait <= Clock::duration::zero()) {
    if (chunk_posted_) return;  // one chain of chunks per run, whatever commands arrive
    chunk_posted_ = true;
    asio::post(strand_, [self = shared_from_this()] {
      self->chunk_posted_ = false;
      self->chunk();
    });
    return;
  }
  timer_.expires_after(wait);
  timer_.async_wait([self = shared_from_this()](const boost::system::error_code& ec) {
    if (!ec) self->chunk();
  });
}

void LiveRun::chunk() {
  if (!sim_ || finished_) return;
  if (cancel_requested_.load()) return finish(RunStatus::cancelled, "cancelled");
  if (paused_) return;
  Simulation& sim = *sim_;
  const auto start = Clock::now();
  const double cpu0 = thread_cpu_seconds();
  long long steps = steps_per_chunk_;
  if (pace_ > 0.0) {
    const double target = anchor_sim_ + pace_ * seconds_since(anchor_wall_, start);
    steps = std::min(steps, static_cast<long long>(std::floor((target - sim.time()) / config_.dt_control)));
  }
  // A viewer wants internals (at most 10 Hz): end this chunk just after a recorded step, so
  // that the snapshot's t is a telemetry row's. A run nobody watches pays this one check.
  unsigned want = fanout_.internals_due(start);
  const long long before = sim.step_index();
  if (want && steps > 0) {
    const long long every = std::max(1, config_.record_every);
    const long long last = before + steps - 1;
    const long long recorded = last - last % every;
    if (recorded >= before)
      steps = recorded - before + 1;
    else
      want = 0;  // no recorded step in this chunk: the next one
  }
  context_.busy.fetch_add(1);
  if (steps > 0) {
    chunk_.flat.clear();
    try {
      sim.advance(steps, &chunk_);
    } catch (const std::exception& e) {
      context_.busy.fetch_sub(1);
      return finish(RunStatus::failed, std::string("internal error: ") + e.what());
    }
    context_.total_steps.fetch_add(static_cast<std::uint64_t>(sim.step_index() - before));
  }
  const auto end = Clock::now();
  context_.busy.fetch_sub(1);
  const double spent = seconds_since(start, end);
  compute_seconds_ += spent;
  const double cpu_stepping = thread_cpu_seconds();
  cpu_seconds_ += cpu_stepping - cpu0;
  if (steps > 0 && spent > 0) {  // aim each chunk at kChunkBudget of work
    const double per_step = spent / static_cast<double>(steps);
    steps_per_chunk_ = std::clamp<long long>(
        static_cast<long long>(std::chrono::duration<double>(kChunkBudget).count() / per_step), 10, 200000);
  }
  publish(end);
  if (want && steps > 0 && sim.step_index() == before + steps) {
    std::array<InternalsSnapshot, control::kAxes> snaps;
    std::size_t n = 0;
    for (std::size_t a = 0; a < control::kAxes; ++a)
      if (want & (1u << a))
        n += take_internals(sim, config_.controller.type, static_cast<control::Axis>(a), snaps[n]) ? 1 : 0;
    fanout_.publish_internals(std::span<const InternalsSnapshot>(snaps.data(), n), end);
  }
  // The budget's measure is the whole chunk, publishing (frame encoding, fan-out) included;
  // cpu_seconds_ (the run's cpu_time_s metric) stays the stepping's.
  cost_cpu_ += thread_cpu_seconds() - cpu0;
  cost_sim_ += static_cast<double>(sim.step_index() - before) * config_.dt_control;
  if (cost_sim_ >= kCostReportSimSeconds) report_cost(false);
  if (sim.finished()) return finish(sim.outcome().status, sim.outcome().reason);
  if (context_.stopping.load()) return;  // interrupt() is on its way
  if (pace_ > 0.0) {
    // Wake when the next control step is due (but not before kMinPacedSleepSeconds), or at the
    // frame rate, whichever is sooner.
    const double due = (sim.time() + config_.dt_control - anchor_sim_) / pace_;
    const double wait = std::min(std::max(due - seconds_since(anchor_wall_, end), kMinPacedSleepSeconds),
                                 0.5 / config_.stream_hz);
    schedule(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(std::max(wait, 0.0))));
  } else {
    schedule({});
  }
}

void LiveRun::publish(Clock::time_point now) {
  Simulation& sim = *sim_;
  const auto& flat = chunk_.flat;
  store_rows_.insert(store_rows_.end(), flat.begin(), flat.end());
  const std::span<const FlightEvent> fresh(sim.events().data() + events_seen_,
                                           sim.events().size() - events_seen_);
  events_seen_ = sim.events().size();
  const double progress =
      static_cast<double>(sim.step_index()) / static_cast<double>(std::max(1LL, sim.total_steps()));
  fanout_.publish(flat, fresh, sim.time(), progress);
  if (context_.observer) {
    for (const FlightEvent& e : fresh) context_.observer->on_event(id_, e);
    if (!store_rows_.empty() &&
        (seconds_since(last_store_, now) >= kStoreFlushSeconds || store_rows_.size() >= kStoreFlushValues)) {
      context_.observer->on_rows(id_, std::move(store_rows_), n_cols_);
      store_rows_ = {};
      last_store_ = now;
    }
    if (seconds_since(last_progress_, now) >= kProgressSeconds) {
      context_.observer->on_progress(id_, progress, sim.time());
      last_progress_ = now;
    }
  }
  // The chunk's rows are consumed: a publish without a new chunk (a command, a wake-up before
  // the next step is due) must not hand them out again.
  chunk_.flat.clear();
  fanout_.frame_if_due(now);
}

void LiveRun::report_cost(bool final) {
  // A run's last few steps are too short a measure alone; the cost model ignores those.
  if (context_.on_cost && (cost_sim_ > 0.0 || !final)) context_.on_cost(id_, cost_cpu_, cost_sim_);
  cost_cpu_ = cost_sim_ = 0.0;
}

void LiveRun::finish(RunStatus status, const std::string& reason) {
  if (finished_) return;
  finished_ = true;
  if (sim_) report_cost(true);
  timer_.cancel();
  RunEnd end{status, reason, std::nullopt, 0.0};
  if (sim_) {
    sim::Metrics m = sim_->metrics();
    set_timings(m, sim_->end_time(), seconds_since(started_, Clock::now()), compute_seconds_, cpu_seconds_);
    end.metrics = m;
    end.sim_time = sim_->end_time();
    fanout_.flush_frame(Clock::now());
  }
  fanout_.finish(end);
  if (context_.observer) context_.observer->on_finished(id_, end, std::move(store_rows_), n_cols_);
  store_rows_ = {};
  if (context_.on_done) context_.on_done(id_);
}

void LiveRun::apply(const Command& cmd, const std::function<void(const CommandReply&)>& reply) {
  if (!sim_ || finished_) {
    reply(CommandReply{cmd.id, false, command_name(cmd.body), 0.0, "the run is not running"});
    return;
  }
  Simulation& sim = *sim_;
  bool resume = false;
  std::visit(
      [&](const auto& c) {
        using T = std::decay_t<decltype(c)>;
        if constexpr (std::is_same_v<T, SetpointCommand>) {
          sim.command_setpoint(c.target, c.blend);
        } else if constexpr (std::is_same_v<T, PauseCommand>) {
          if (!paused_) {
            paused_ = true;
            timer_.cancel();
            sim.note_event("pause", "paused");
            fanout_.set_paused(true);
          }
        } else if constexpr (std::is_same_v<T, ResumeCommand>) {
          if (paused_) {
            paused_ = false;
            resume = true;
            sim.note_event("resume", "resumed");
            fanout_.set_paused(false);
          }
        } else if constexpr (std::is_same_v<T, PaceCommand>) {
          pace_ = c.value;
          fanout_.set_pace(c.value);
          resume = !paused_;
          sim.note_event("pace", "pace " + config::shortest(c.value));
          if (context_.on_pace) context_.on_pace(id_, c.value);
        } else if constexpr (std::is_same_v<T, GustCommand>) {
          sim.command_gust(c.accel, c.duration);
        } else if constexpr (std::is_same_v<T, FaultCommand>) {
          sim.command_fault(c.rotor, c.effectiveness, c.known_to_allocator);
        } else if constexpr (std::is_same_v<T, MassCommand>) {
          sim.command_mass(c.scale);
        }
      },
      cmd.body);
  anchor_wall_ = Clock::now();
  anchor_sim_ = sim.time();
  // The command's event goes out now, even while paused, and before the ack: whoever hears the
  // ack finds the event in the run's snapshot (its event counts) and stream.
  publish(Clock::now());
  reply(CommandReply{cmd.id, true, command_name(cmd.body), sim.time(), {}});
  if (resume) {
    timer_.cancel();
    schedule({});
  }
}

}  // namespace octosim::engine
