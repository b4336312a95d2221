#include "engine/run_manager.hpp"

#include <algorithm>
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <chrono>
#include <cstdio>
#include <map>
#include <mutex>
#include <thread>

#include "engine/live_run.hpp"
#include "engine/run_scheduler.hpp"

namespace octosim::engine {

namespace asio = boost::asio;
using SteadyClock = std::chrono::steady_clock;

namespace {
EngineOptions resolved(EngineOptions o) {
  if (o.workers <= 0) o.workers = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (o.max_active <= 0) o.max_active = 4 * o.workers;
  o.max_queued = std::max(0, o.max_queued);
  return o;
}
}  // namespace

struct RunManager::Impl {
  Impl(const EngineOptions& o, const StreamEncoder& encoder, RunObserver* observer)
      : options(resolved(o)),
        context(encoder, observer, options.history_rows, [this](const std::string& id) { done(id); }),
        guard(asio::make_work_guard(io)),
        scheduler(options.max_active, options.max_queued) {
    for (int i = 0; i < options.workers; ++i) threads.emplace_back([this] { io.run(); });
  }

  const EngineOptions options;
  RunContext context;
  asio::io_context io;  // before `runs`: a run's strand and timer go before the context does
  asio::executor_work_guard<asio::io_context::executor_type> guard;
  std::vector<std::thread> threads;

  mutable std::mutex mu;  // guards scheduler, runs
  RunScheduler scheduler;
  std::map<std::string, std::shared_ptr<LiveRun>> runs;

  std::atomic<std::uint64_t> background_tasks{0};

  mutable std::mutex rate_mu;
  mutable SteadyClock::time_point rate_t = SteadyClock::now();
  mutable std::uint64_t rate_steps = 0;
  mutable double rate = 0.0;

  /// A run's end went out (on its strand): its slot, if it held one, goes to the next run.
  void done(const std::string& id) {
    std::shared_ptr<LiveRun> next;
    {
      std::lock_guard lock(mu);
      runs.erase(id);
      if (auto next_id = scheduler.release(id)) next = runs.at(*next_id);
    }
    if (next) next->start();
  }

  std::shared_ptr<LiveRun> find(const std::string& id) const {
    std::lock_guard lock(mu);
    auto it = runs.find(id);
    return it == runs.end() ? nullptr : it->second;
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

SubmitResult RunManager::submit(const std::string& id, const config::RunConfig& config) {
  auto run = std::make_shared<LiveRun>(impl_->io, impl_->context, id, config);
  {
    std::lock_guard lock(impl_->mu);
    if (impl_->runs.count(id)) return SubmitResult::duplicate;
    switch (impl_->scheduler.admit(id)) {
      case Admission::refused:
        return SubmitResult::queue_full;
      case Admission::queued:
        impl_->runs.emplace(id, run);
        return SubmitResult::accepted;
      case Admission::started:
        impl_->runs.emplace(id, run);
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
      impl_->scheduler.release(id);  // leaves the queue; it held no slot, so none is freed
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

bool RunManager::post_task(std::function<void()> task) {
  if (impl_->context.stopping.load()) return false;
  asio::post(impl_->io, [this, task = std::move(task)] {
    impl_->context.busy.fetch_add(1);
    try {
      task();
    } catch (const std::exception& e) {  // a worker thread must not die of it
      std::fprintf(stderr, "octosim engine: a background task failed: %s\n", e.what());
    }
    impl_->context.busy.fetch_sub(1);
    impl_->background_tasks.fetch_add(1);
  });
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
    for (const auto& [id, run] : impl_->runs) runs.push_back(run);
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
  for (const auto& [id, run] : impl_->runs)
    if (!run->fanout().finished()) ids.push_back(id);
  return ids;
}

EngineStats RunManager::stats() const {
  EngineStats s;
  std::vector<std::shared_ptr<LiveRun>> runs;
  {
    std::lock_guard lock(impl_->mu);
    s.queued = impl_->scheduler.queued();
    s.active = impl_->scheduler.active();
    for (const auto& [id, run] : impl_->runs) runs.push_back(run);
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
    impl_->scheduler.stop();  // the waiting runs never held a slot: they end without one
    for (const auto& [id, run] : impl_->runs) runs.push_back(run);
  }
  for (const auto& run : runs) run->interrupt();
  impl_->guard.reset();
  for (auto& t : impl_->threads)
    if (t.joinable()) t.join();
  impl_->threads.clear();
}

}  // namespace octosim::engine
