#include "engine/run_manager.hpp"

#include <algorithm>
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <chrono>
#include <cstdio>
#include <deque>
#include <map>
#include <mutex>
#include <thread>

#include "engine/cost_model.hpp"
#include "engine/live_run.hpp"
#include "engine/run_scheduler.hpp"

namespace octosim::engine {

namespace asio = boost::asio;
using SteadyClock = std::chrono::steady_clock;

namespace {
EngineOptions resolved(EngineOptions o) {
  if (o.workers <= 0) o.workers = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (!(o.cpu_budget > 0.0)) o.cpu_budget = EngineOptions::kUtilisation * o.workers;
  if (!(o.run_cost > 0.0)) o.run_cost = EngineOptions{}.run_cost;
  o.max_queued = std::max(0, o.max_queued);
  return o;
}

using Chain = std::function<ChainStep(bool stop)>;

/// One step of a chain; a step that throws ends the chain (a worker thread must not die of it).
ChainStep step_chain(const Chain& chain, bool stop) {
  try {
    return chain(stop);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "octosim engine: a background chain failed: %s\n", e.what());
  }
  return ChainStep::done;
}
}  // namespace

struct RunManager::Impl {
  Impl(const EngineOptions& o, const StreamEncoder& encoder, RunObserver* observer)
      : options(resolved(o)),
        context(encoder, observer, options.history_rows, [this](const std::string& id) { done(id); }),
        guard(asio::make_work_guard(io)),
        scheduler(SchedulerLimits{options.workers, options.cpu_budget, options.max_queued}),
        costs(options.run_cost) {
    context.on_cost = [this](const std::string& id, double cpu_s, double sim_s) {
      measured(id, cpu_s, sim_s);
    };
    context.on_pace = [this](const std::string& id, double pace) { repaced(id, pace); };
    for (int i = 0; i < options.workers; ++i) threads.emplace_back([this] { io.run(); });
  }

  struct Live {
    std::shared_ptr<LiveRun> run;
    RunClass cls;
    std::string kind;  // cost_kind()
    double dt_control;
    double pace;
    std::optional<int> shown_position;  // the last queue position sent to its viewers
  };

  const EngineOptions options;
  RunContext context;
  asio::io_context io;  // before `runs`: a run's strand and timer go before the context does
  asio::executor_work_guard<asio::io_context::executor_type> guard;
  std::vector<std::thread> threads;

  mutable std::mutex mu;  // guards scheduler, costs, runs, parked
  RunScheduler scheduler;
  CostModel costs;
  std::map<std::string, Live> runs;
  std::deque<std::shared_ptr<Chain>> parked;  // chains waiting for a batch slot

  std::atomic<std::uint64_t> background_tasks{0};

  mutable std::mutex rate_mu;
  mutable SteadyClock::time_point rate_t = SteadyClock::now();
  mutable std::uint64_t rate_steps = 0;
  mutable double rate = 0.0;

  double cost_of_locked(const Live& l) const { return paced_cost(l.pace, costs.cost(l.kind, l.dt_control)); }

  /// Who the scheduler let go: their runs (the caller starts them once the mutex is free) and
  /// parked chains (posted now). Then every waiting run's viewers learn their new place.
  std::vector<std::shared_ptr<LiveRun>> woken_locked(const Wake& w) {
    std::vector<std::shared_ptr<LiveRun>> start;
    for (const auto& id : w.runs) {
      Live& l = runs.at(id);
      l.shown_position.reset();
      start.push_back(l.run);
    }
    for (int i = 0; i < w.chains && !parked.empty(); ++i) {
      post_chain(parked.front());
      parked.pop_front();
    }
    positions_locked();
    return start;
  }

  void positions_locked() {
    for (const auto& id : scheduler.queue()) {
      Live& l = runs.at(id);
      const std::optional<int> pos = scheduler.queue_position(id);
      if (pos != l.shown_position) {
        l.shown_position = pos;
        l.run->set_queue_position(pos);
      }
    }
  }

  static void start_all(const std::vector<std::shared_ptr<LiveRun>>& start) {
    for (const auto& run : start) run->start();
  }

  /// A run's end went out (on its strand): what it held goes to whoever waits.
  void done(const std::string& id) {
    std::vector<std::shared_ptr<LiveRun>> start;
    {
      std::lock_guard lock(mu);
      runs.erase(id);
      start = woken_locked(scheduler.release(id));
    }
    start_all(start);
  }

  /// A running paced run measured its chunks: its kind's cost is learned, and every paced run
  /// of that kind claims the budget by the new estimate.
  void measured(const std::string& id, double cpu_s, double sim_s) {
    std::vector<std::shared_ptr<LiveRun>> start;
    {
      std::lock_guard lock(mu);
      const auto it = runs.find(id);
      // A pace-0 run publishes far less per simulated second (frames at stream_hz of wall time
      // cover many simulated seconds): only paced runs teach what a paced run costs.
      if (it == runs.end() || it->second.cls != RunClass::paced) return;
      const std::string kind = it->second.kind;
      costs.observe(kind, cpu_s, sim_s);
      Wake all;
      for (auto& [other, l] : runs) {
        if (l.kind != kind || l.cls != RunClass::paced) continue;
        Wake w = scheduler.set_cost(other, cost_of_locked(l));
        all.runs.insert(all.runs.end(), w.runs.begin(), w.runs.end());
      }
      start = woken_locked(all);
    }
    start_all(start);
  }

  /// A pace command took effect: a paced run claims pace × its cost from now on.
  void repaced(const std::string& id, double pace) {
    std::vector<std::shared_ptr<LiveRun>> start;
    {
      std::lock_guard lock(mu);
      const auto it = runs.find(id);
      if (it == runs.end()) return;
      it->second.pace = pace;
      if (it->second.cls != RunClass::paced) return;
      start = woken_locked(scheduler.set_cost(id, cost_of_locked(it->second)));
    }
    start_all(start);
  }

  /// Posts one step of a chain that holds a batch slot; the mutex may be held.
  void post_chain(std::shared_ptr<Chain> chain) {
    asio::post(io, [this, chain = std::move(chain)] {
      context.busy.fetch_add(1);
      const ChainStep next = step_chain(*chain, context.stopping.load());
      context.busy.fetch_sub(1);
      background_tasks.fetch_add(1);
      if (next == ChainStep::more) return post_chain(chain);
      std::vector<std::shared_ptr<LiveRun>> start;
      {
        std::lock_guard lock(mu);
        if (next == ChainStep::done) {
          start = woken_locked(scheduler.chain_end());
        } else {
          Wake w;
          if (scheduler.chain_yield(w)) {
            post_chain(chain);
          } else {
            parked.push_back(chain);
          }
          start = woken_locked(w);
        }
      }
      start_all(start);
    });
  }

  Live* find_locked(const std::string& id) {
    auto it = runs.find(id);
    return it == runs.end() ? nullptr : &it->second;
  }
  std::shared_ptr<LiveRun> find(const std::string& id) {
    std::lock_guard lock(mu);
    const Live* l = find_locked(id);
    return l ? l->run : nullptr;
  }
};

RunManager::RunManager(const EngineOptions& options, const StreamEncoder& encoder, RunObserver* observer)
    : impl_(std::make_unique<Impl>(options, encoder, observer)) {}

RunManager::~RunManager() {
  shutdown();
}

bool RunManager::can_accept() const {
  std::lock_guard lock(impl_->mu);
  return impl_->scheduler.can_admit();
}

bool RunManager::can_accept(const config::RunConfig& config) const {
  const Impl::Live live{nullptr,           config.pace > 0.0 ? RunClass::paced : RunClass::batch,
                        cost_kind(config), config.dt_control,
                        config.pace,       std::nullopt};
  std::lock_guard lock(impl_->mu);
  return impl_->scheduler.can_admit(live.cls, impl_->cost_of_locked(live));
}

SubmitResult RunManager::submit(const std::string& id, const config::RunConfig& config) {
  auto run = std::make_shared<LiveRun>(impl_->io, impl_->context, id, config);
  Impl::Live live{run,
                  config.pace > 0.0 ? RunClass::paced : RunClass::batch,
                  cost_kind(config),
                  config.dt_control,
                  config.pace,
                  std::nullopt};
  {
    std::lock_guard lock(impl_->mu);
    if (impl_->runs.count(id)) return SubmitResult::duplicate;
    switch (impl_->scheduler.admit(id, live.cls, impl_->cost_of_locked(live))) {
      case Admission::refused:
        return SubmitResult::queue_full;
      case Admission::queued:
        impl_->runs.emplace(id, std::move(live));
        impl_->positions_locked();
        return SubmitResult::accepted;
      case Admission::started:
        impl_->runs.emplace(id, std::move(live));
        break;
    }
  }
  run->start();
  return SubmitResult::accepted;
}

bool RunManager::cancel(const std::string& id) {
  auto run = impl_->find(id);
  if (!run || run->fanout().finished()) return false;
  bool waiting = false;
  {
    std::lock_guard lock(impl_->mu);
    if (impl_->scheduler.slot(id) == Slot::waiting) {
      impl_->scheduler.release(id);  // leaves the queue; it held nothing, so nothing is freed
      impl_->positions_locked();
      waiting = true;
    }
  }
  run->cancel(waiting);
  return true;
}

bool RunManager::command(const std::string& id, Command cmd, std::function<void(const CommandReply&)> reply) {
  auto run = impl_->find(id);
  if (!run) return false;
  run->command(std::move(cmd), std::move(reply));
  return true;
}

bool RunManager::subscribe(const std::string& id, std::shared_ptr<StreamSubscriber> viewer) {
  auto run = impl_->find(id);
  if (!run) return false;
  run->fanout().subscribe(std::move(viewer));
  return true;
}

void RunManager::unsubscribe(const std::string& id, const StreamSubscriber* viewer) {
  if (auto run = impl_->find(id)) run->fanout().unsubscribe(viewer);
}

bool RunManager::set_internals(const std::string& id, const StreamSubscriber* viewer,
                               std::optional<control::Axis> axis) {
  auto run = impl_->find(id);
  if (!run) return false;
  run->fanout().set_internals(viewer, axis);
  return true;
}

bool RunManager::run_chain(std::function<ChainStep(bool stop)> step) {
  auto chain = std::make_shared<Chain>(std::move(step));
  std::lock_guard lock(impl_->mu);
  if (impl_->context.stopping.load()) return false;
  if (impl_->scheduler.chain_begin())
    impl_->post_chain(std::move(chain));
  else
    impl_->parked.push_back(std::move(chain));
  return true;
}

std::optional<RunSnapshot> RunManager::snapshot(const std::string& id) const {
  auto run = impl_->find(id);
  if (!run) return std::nullopt;
  return run->fanout().snapshot();
}

std::vector<LiveTrack> RunManager::tracks(double window, std::size_t max_points) const {
  std::vector<std::shared_ptr<LiveRun>> runs;
  {
    std::lock_guard lock(impl_->mu);
    runs.reserve(impl_->runs.size());
    for (const auto& [id, live] : impl_->runs) runs.push_back(live.run);
  }
  std::vector<LiveTrack> out;
  out.reserve(runs.size());
  for (const auto& run : runs)
    if (!run->fanout().finished()) out.push_back(run->fanout().track(window, max_points));
  return out;
}

std::vector<std::string> RunManager::live_ids() const {
  std::lock_guard lock(impl_->mu);
  std::vector<std::string> ids;
  for (const auto& [id, l] : impl_->runs)
    if (!l.run->fanout().finished()) ids.push_back(id);
  return ids;
}

EngineStats RunManager::stats() const {
  EngineStats s;
  std::vector<std::shared_ptr<LiveRun>> runs;
  {
    std::lock_guard lock(impl_->mu);
    const RunScheduler& sc = impl_->scheduler;
    s.queued = sc.queued();
    s.queued_paced = sc.queued_paced();
    s.queued_batch = sc.queued_batch();
    s.active = sc.active();
    s.cpu_budget = sc.limits().cpu_budget;
    s.paced_in_use = sc.paced_in_use();
    s.paced_running = sc.paced_running();
    s.batch_runs = sc.batch_runs();
    s.chains_running = sc.chains_running();
    s.chains_parked = sc.chains_parked();
    s.batch_running = s.batch_runs + s.chains_running;
    s.batch_allowed = sc.limits().workers;
    s.run_cost_prior = impl_->costs.prior();
    for (const auto& [kind, l] : impl_->costs.learned()) s.learned.push_back({kind, l.cost, l.samples});
    for (const auto& [id, l] : impl_->runs) runs.push_back(l.run);
  }
  for (const auto& run : runs) s.viewers += run->fanout().viewer_count();
  s.workers = impl_->options.workers;
  s.busy_workers = impl_->context.busy.load();
  s.total_steps = impl_->context.total_steps.load();
  s.background_tasks = impl_->background_tasks.load();
  {
    std::lock_guard lock(impl_->rate_mu);
    const auto now = SteadyClock::now();
    const double dt = std::chrono::duration<double>(now - impl_->rate_t).count();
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
    if (impl_->context.stopping.load() && impl_->threads.empty()) return;
    impl_->context.stopping.store(true);
    impl_->scheduler.stop();  // the waiting runs never held anything: they end without it
    for (const auto& [id, l] : impl_->runs) runs.push_back(l.run);
    // A parked chain is told to stop on a worker, as a running one is at its next step.
    for (auto& chain : impl_->parked) {
      impl_->scheduler.chain_dropped();
      asio::post(impl_->io, [chain] { step_chain(*chain, true); });
    }
    impl_->parked.clear();
  }
  for (const auto& run : runs) run->interrupt();
  impl_->guard.reset();
  for (auto& t : impl_->threads)
    if (t.joinable()) t.join();
  impl_->threads.clear();
}

}  // namespace octosim::engine
