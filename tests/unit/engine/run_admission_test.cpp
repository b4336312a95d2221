// The engine admitting runs by the CPU they need, with real threads: paced runs start at once
// beside batch work, a queued run's viewers see their place, a pace command re-prices a run.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "engine/run_manager.hpp"
#include "engine/run_report.hpp"
#include "unit/engine/engine_test_util.hpp"

namespace octosim::engine {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;
using testing::parse;
using testing::TestEncoder;
using testing::wait_until;

struct Starts final : RunObserver {
  std::mutex mu;
  std::set<std::string> started, finished;
  void on_started(const std::string& id) override {
    std::lock_guard l(mu);
    started.insert(id);
  }
  void on_rows(const std::string&, std::vector<double>, int) override {}
  void on_event(const std::string&, const FlightEvent&) override {}
  void on_progress(const std::string&, double, double) override {}
  void on_finished(const std::string& id, const RunEnd&, std::vector<double>, int) override {
    std::lock_guard l(mu);
    finished.insert(id);
  }
  std::size_t count_started() {
    std::lock_guard l(mu);
    return started.size();
  }
  bool has_finished(const std::string& id) {
    std::lock_guard l(mu);
    return finished.count(id) > 0;
  }
};

struct Viewer final : StreamSubscriber {
  std::mutex mu;
  std::vector<json> messages;
  void deliver(StreamMessage m) override {
    std::lock_guard l(mu);
    messages.push_back(json::parse(*m.text));
  }
  std::vector<json> copy() {
    std::lock_guard l(mu);
    return messages;
  }
};

/// Busy work of about 2 ms on the calling thread's CPU clock.
void spin_2ms() {
  const double t0 = thread_cpu_seconds();
  while (thread_cpu_seconds() - t0 < 0.002) {
  }
}

TEST(RunAdmissionTest, ThirtyPacedRunsStartAtOnceBesidePaceZeroRunsAndASweepChain) {
  Starts rec;
  TestEncoder encoder;
  RunManager mgr({.workers = 2}, encoder, &rec);
  // A sweep-like chain on both workers: 2 ms steps, yielding every 50, until told to stop.
  std::atomic<bool> stop_chain{false};
  std::atomic<long long> chain_steps{0};
  std::atomic<int> chains_left{2};
  for (int c = 0; c < 2; ++c)
    ASSERT_TRUE(mgr.run_chain([&, n = 0](bool stop) mutable {
      if (stop || stop_chain.load()) {
        --chains_left;
        return ChainStep::done;
      }
      spin_2ms();
      ++chain_steps;
      return ++n % 50 == 0 ? ChainStep::yield : ChainStep::more;
    }));
  const config::RunConfig batch = parse(json{{"scenario", "paper"}, {"duration", 3600}});
  for (int i = 0; i < 4; ++i) ASSERT_EQ(mgr.submit("b" + std::to_string(i), batch), SubmitResult::accepted);
  ASSERT_TRUE(wait_until([&] { return rec.count_started() >= 1 && chain_steps.load() > 10; }, 10s));

  const config::RunConfig paced = parse(json{{"scenario", "paper"}, {"duration", 2}, {"pace", 1}});
  for (int i = 0; i < 30; ++i) {
    ASSERT_EQ(mgr.submit("p" + std::to_string(i), paced), SubmitResult::accepted);
    const EngineStats s = mgr.stats();
    EXPECT_EQ(s.queued_paced, 0) << "p" << i << " had to wait";
    EXPECT_LE(s.batch_running, 2);
  }
  // All thirty run beside the batch work (none waited for a slot: checked above), and finish.
  ASSERT_TRUE(wait_until(
      [&] {
        std::lock_guard l(rec.mu);
        int n = 0;
        for (int i = 0; i < 30; ++i) n += rec.started.count("p" + std::to_string(i)) ? 1 : 0;
        return n == 30;
      },
      5s));
  const EngineStats during = mgr.stats();
  EXPECT_EQ(during.batch_running, 2);  // a batch run and a chain, or two of one kind
  EXPECT_GT(during.paced_in_use, 0.0);
  EXPECT_LE(during.paced_in_use, during.cpu_budget);
  const long long steps_before = chain_steps.load();
  ASSERT_TRUE(wait_until(
      [&] {
        for (int i = 0; i < 30; ++i)
          if (!rec.has_finished("p" + std::to_string(i))) return false;
        return true;
      },
      30s));
  EXPECT_GT(chain_steps.load(), steps_before);  // the sweep flew on meanwhile
  // The paced runs taught the engine their kind's cost.
  const EngineStats after = mgr.stats();
  ASSERT_FALSE(after.learned.empty());
  EXPECT_GT(after.learned.front().cpu_per_sim_second, 0.0);
  stop_chain = true;
  for (int i = 0; i < 4; ++i) mgr.cancel("b" + std::to_string(i));
  ASSERT_TRUE(wait_until([&] { return chains_left.load() == 0; }, 10s));
}

TEST(RunAdmissionTest, AQueuedRunsViewersSeeTheirPlaceAndItUpdates) {
  Starts rec;
  TestEncoder encoder;
  // One paced run at a time: the prior says a run costs a whole core, the budget is half of one.
  RunManager mgr({.workers = 1, .cpu_budget = 0.5, .run_cost = 1.0, .max_queued = 8}, encoder, &rec);
  const config::RunConfig slow =
      parse(json{{"scenario", "hover"}, {"controller", {{"type", "pid"}}}, {"pace", 1.0}});
  for (const char* id : {"a", "b", "c"}) ASSERT_EQ(mgr.submit(id, slow), SubmitResult::accepted);
  EXPECT_EQ(mgr.snapshot("b")->queue_position, 1);
  EXPECT_EQ(mgr.snapshot("c")->queue_position, 2);
  auto viewer = std::make_shared<Viewer>();
  ASSERT_TRUE(mgr.subscribe("c", viewer));
  ASSERT_TRUE(mgr.cancel("b"));
  ASSERT_TRUE(wait_until([&] { return viewer->copy().size() >= 2; }, 5s));
  const auto m = viewer->copy();
  EXPECT_EQ(m[0]["type"], "hello");
  EXPECT_EQ(m[0]["queue_position"], 2);
  EXPECT_EQ(m[1]["type"], "frame");
  EXPECT_EQ(m[1]["queue_position"], 1);
  EXPECT_TRUE(m[1]["rows"].empty());
  EXPECT_EQ(mgr.snapshot("c")->queue_position, 1);
  EXPECT_EQ(mgr.snapshot("a")->queue_position, std::nullopt);
  // a ends: c starts, and its snapshot has no place in the queue any more.
  ASSERT_TRUE(mgr.cancel("a"));
  ASSERT_TRUE(
      wait_until([&] { return mgr.snapshot("c") && mgr.snapshot("c")->status == RunStatus::running; }, 5s));
  EXPECT_EQ(mgr.snapshot("c")->queue_position, std::nullopt);
}

TEST(RunAdmissionTest, APaceCommandRepricesTheRunInTheBudget) {
  Starts rec;
  TestEncoder encoder;
  RunManager mgr({.workers = 1, .cpu_budget = 0.8, .run_cost = 0.01}, encoder, &rec);
  ASSERT_EQ(mgr.submit("p", parse(json{{"scenario", "paper"}, {"pace", 1.0}})), SubmitResult::accepted);
  const double at_pace_1 = mgr.stats().paced_in_use;
  EXPECT_NEAR(at_pace_1, 0.01, 1e-12);  // paper flies at dt_control = 1 ms: the prior as it is
  std::atomic<bool> acked{false};
  ASSERT_TRUE(mgr.command("p", Command{"x", PaceCommand{3.0}}, [&](const CommandReply& r) { acked = r.ok; }));
  ASSERT_TRUE(wait_until([&] { return acked.load(); }));
  EXPECT_NEAR(mgr.stats().paced_in_use, 0.03, 1e-12);
  ASSERT_TRUE(mgr.cancel("p"));
  ASSERT_TRUE(wait_until([&] { return mgr.stats().paced_running == 0; }, 5s));
  EXPECT_EQ(mgr.stats().paced_in_use, 0.0);
}

}  // namespace
}  // namespace octosim::engine
