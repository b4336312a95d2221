// The scheduler driving a simulated worker pool on a fake clock, as RunManager drives the real
// one: `workers` threads taking ~2 ms tasks from one FIFO (the io_context), paced runs waking on
// timers, a sweep's chains yielding at each landed flight, pace-0 runs as chains of chunks.
#include <gtest/gtest.h>

#include <algorithm>
#include <deque>
#include <map>
#include <string>
#include <vector>

#include "engine/run_scheduler.hpp"

namespace octosim::engine {
namespace {

using Micros = long long;

struct Task {
  enum Kind { paced, batch, chain } kind;
  std::string id;  // paced and batch runs
  int index = -1;  // a chain's
  Micros ready_at = 0;
};

class Pool {
 public:
  Pool(int workers, RunScheduler& sched) : sched_(sched), free_at_(static_cast<std::size_t>(workers), 0) {}

  static constexpr Micros kChunk = 2000;          // a batch chunk / chain step
  static constexpr Micros kPacedChunk = 100;      // a paced run's chunk (stepping + a frame)
  static constexpr Micros kPacedPeriod = 16'000;  // a paced run wakes at 2 × 30 Hz
  static constexpr int kStepsPerFlight = 135;     // a `paper` flight: ≈ 0.27 s in 2 ms steps
  static constexpr int kChunksPerBatchRun = 150;

  void start_run(const std::string& id, bool paced_run) {
    if (paced_run) {
      timers_.emplace(now_ + 1, id);
    } else {
      batch_left_[id] = kChunksPerBatchRun;
      push({Task::batch, id, -1, now_});
    }
  }
  void begin_chain(int c) {
    chain_steps_[c] = 0;
    if (sched_.chain_begin())
      push({Task::chain, "", c, now_});
    else
      parked_.push_back(c);
  }

  /// Runs until `until`, or until nothing is left to do.
  void run(Micros until) {
    while (now_ < until) {
      while (!timers_.empty() && timers_.begin()->first <= now_) {
        push({Task::paced, timers_.begin()->second, -1, timers_.begin()->first});
        timers_.erase(timers_.begin());
      }
      bool started = false;
      for (std::size_t w = 0; w < free_at_.size() && !ready_.empty(); ++w) {
        if (free_at_[w] > now_) continue;
        Task t = ready_.front();
        ready_.pop_front();
        if (t.kind == Task::paced) max_paced_wait = std::max(max_paced_wait, now_ - t.ready_at);
        free_at_[w] = now_ + (t.kind == Task::paced ? kPacedChunk : kChunk);
        running_.emplace(free_at_[w] * 64 + static_cast<Micros>(w), t);
        started = true;
      }
      max_batch_holders = std::max(max_batch_holders, sched_.batch_runs() + sched_.chains_running());
      if (started) continue;
      Micros next = until;
      if (!running_.empty()) next = std::min(next, running_.begin()->first / 64);
      if (!timers_.empty()) next = std::min(next, timers_.begin()->first);
      if (running_.empty() && timers_.empty() && ready_.empty()) return;
      now_ = std::max(now_ + 1, next);
      while (!running_.empty() && running_.begin()->first / 64 <= now_) {
        const Task t = running_.begin()->second;
        running_.erase(running_.begin());
        finish(t);
      }
    }
  }

  Micros now() const { return now_; }
  Micros max_paced_wait = 0;
  int max_batch_holders = 0;
  int flights_landed = 0;
  std::map<std::string, Micros> batch_done_at;
  std::vector<Micros> flight_landed_at;

 private:
  void push(Task t) {
    t.ready_at = now_;
    ready_.push_back(std::move(t));
  }
  void wake(const Wake& w) {
    for (const auto& id : w.runs) start_run(id, id[0] == 'p');
    for (int i = 0; i < w.chains && !parked_.empty(); ++i) {
      push({Task::chain, "", parked_.front(), now_});
      parked_.pop_front();
    }
  }
  void finish(const Task& t) {
    switch (t.kind) {
      case Task::paced:
        timers_.emplace(now_ + kPacedPeriod, t.id);
        break;
      case Task::batch:
        if (--batch_left_[t.id] > 0) {
          push(t);
        } else {
          batch_done_at[t.id] = now_;
          wake(sched_.release(t.id));
        }
        break;
      case Task::chain:
        if (++chain_steps_[t.index] < kStepsPerFlight) {
          push(t);
          break;
        }
        chain_steps_[t.index] = 0;
        ++flights_landed;
        flight_landed_at.push_back(now_);
        Wake w;
        if (sched_.chain_yield(w))
          push(t);
        else
          parked_.push_back(t.index);
        wake(w);
        break;
    }
  }

  RunScheduler& sched_;
  Micros now_ = 0;
  std::vector<Micros> free_at_;
  std::deque<Task> ready_;
  std::multimap<Micros, Task> running_;  // by (end time × 64 + worker)
  std::multimap<Micros, std::string> timers_;
  std::deque<int> parked_;
  std::map<std::string, int> batch_left_;
  std::map<int, int> chain_steps_;
};

TEST(RunSchedulerSimTest, PacedChunksWaitBoundedWhileASweepAndBatchRunsBothProgress) {
  RunScheduler sched({.workers = 2, .cpu_budget = 1.6, .max_queued = 64});
  Pool pool(2, sched);
  pool.begin_chain(0);  // a sweep flying on both workers first
  pool.begin_chain(1);
  for (int i = 0; i < 4; ++i) {
    const std::string id = "b" + std::to_string(i);
    if (sched.admit(id, RunClass::batch, 0) == Admission::started) pool.start_run(id, false);
  }
  EXPECT_EQ(sched.queued_batch(), 4);  // both slots are the sweep's
  for (int i = 0; i < 100; ++i) {
    const std::string id = "p" + std::to_string(i);
    ASSERT_EQ(sched.admit(id, RunClass::paced, 0.009), Admission::started) << id;
    pool.start_run(id, true);
  }
  pool.run(5'000'000);  // 5 s of fake time

  // A paced chunk waits behind at most one ~2 ms task per worker, plus other paced chunks.
  EXPECT_LE(pool.max_paced_wait, 2 * Pool::kChunk + 100 * Pool::kPacedChunk);
  EXPECT_LE(pool.max_batch_holders, 2);
  // Every batch run finished, one at a time beside the sweep, and the sweep kept landing
  // flights all along: some landed before the last batch run ended.
  ASSERT_EQ(pool.batch_done_at.size(), 4u);
  Micros last_batch = 0;
  for (const auto& [id, t] : pool.batch_done_at) last_batch = std::max(last_batch, t);
  const auto during = std::count_if(pool.flight_landed_at.begin(), pool.flight_landed_at.end(),
                                    [&](Micros t) { return t < last_batch; });
  // Four runs of 150 chunks on one slot take ≈ 1.2 s; the sweep's slot lands a flight each
  // 0.27 s meanwhile (plus paced chunks' share).
  EXPECT_GE(during, 3);
  EXPECT_GT(pool.flights_landed, during);  // and both chains fly once the batch runs are done
  EXPECT_EQ(sched.chains_running(), 2);
  EXPECT_EQ(sched.batch_runs(), 0);
}

TEST(RunSchedulerSimTest, ASweepStartedBehindBatchRunsGetsASlotWhenOneFrees) {
  RunScheduler sched({.workers = 2, .cpu_budget = 1.6, .max_queued = 64});
  Pool pool(2, sched);
  for (int i = 0; i < 6; ++i) {
    const std::string id = "b" + std::to_string(i);
    if (sched.admit(id, RunClass::batch, 0) == Admission::started) pool.start_run(id, false);
  }
  pool.begin_chain(0);
  pool.begin_chain(1);
  EXPECT_EQ(sched.chains_parked(), 2);
  pool.run(1'000'000);
  // After the first batch runs ended (150 chunks ≈ 0.3 s), the sweep holds one slot, batch
  // runs the other, not all six batch runs first.
  EXPECT_GE(pool.flights_landed, 1);
  EXPECT_LT(pool.batch_done_at.size(), 6u);
  EXPECT_EQ(sched.chains_running(), 1);
  EXPECT_EQ(sched.batch_runs(), 1);
}

}  // namespace
}  // namespace octosim::engine
