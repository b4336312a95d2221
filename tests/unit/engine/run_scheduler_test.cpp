#include "engine/run_scheduler.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace octosim::engine {
namespace {

// Thirty `paper` runs at pace 1 measure ≈ 0.009 CPU-s per simulated second each (frames and
// wake-ups included) on two workers.
constexpr double kPaperCost = 0.009;

std::string nth(const char* prefix, int i) {
  return prefix + std::to_string(i);
}

TEST(RunSchedulerTest, AHundredPacedPaperRunsFitInTwoWorkersAndTheNextThatDoesNotQueues) {
  RunScheduler s({.workers = 2, .cpu_budget = 1.6, .max_queued = 64});
  for (int i = 0; i < 100; ++i)
    ASSERT_EQ(s.admit(nth("p", i), RunClass::paced, kPaperCost), Admission::started) << i;
  EXPECT_NEAR(s.paced_in_use(), 0.9, 1e-12);
  // A fast paced run claiming 0.7 cores fits exactly (1.6 in all); one more paper run does not.
  EXPECT_EQ(s.admit("fast", RunClass::paced, 0.7), Admission::started);
  EXPECT_EQ(s.admit("late", RunClass::paced, kPaperCost), Admission::queued);
  EXPECT_EQ(s.queue_position("late"), 1);
  EXPECT_EQ(s.paced_running(), 101);
  // Releasing one paper run makes room: the waiting one starts.
  const Wake w = s.release("p7");
  EXPECT_EQ(w.runs, std::vector<std::string>{"late"});
  EXPECT_EQ(s.slot("late"), Slot::held);
  EXPECT_EQ(s.queue_position("late"), std::nullopt);
  EXPECT_NEAR(s.paced_in_use(), 1.6, 1e-9);
}

TEST(RunSchedulerTest, ARunCostlierThanTheWholeBudgetStillRunsAlone) {
  RunScheduler s({.workers = 1, .cpu_budget = 0.5, .max_queued = 4});
  EXPECT_EQ(s.admit("big", RunClass::paced, 1.0), Admission::started);
  EXPECT_EQ(s.admit("small", RunClass::paced, 0.01), Admission::queued);
  EXPECT_EQ(s.release("big").runs, std::vector<std::string>{"small"});
}

TEST(RunSchedulerTest, PaceZeroRunsAreLimitedToTheWorkersWhateverThePacedLoad) {
  RunScheduler s({.workers = 2, .cpu_budget = 1.6, .max_queued = 64});
  for (int i = 0; i < 30; ++i)
    ASSERT_EQ(s.admit(nth("p", i), RunClass::paced, kPaperCost), Admission::started);
  EXPECT_EQ(s.admit("b0", RunClass::batch, 0), Admission::started);
  EXPECT_EQ(s.admit("b1", RunClass::batch, 0), Admission::started);
  EXPECT_EQ(s.admit("b2", RunClass::batch, 0), Admission::queued);
  EXPECT_EQ(s.batch_runs(), 2);
  // Paced runs do not wait behind queued batch runs, and go ahead of them in the queue.
  EXPECT_EQ(s.admit("p30", RunClass::paced, kPaperCost), Admission::started);
  EXPECT_EQ(s.admit("huge", RunClass::paced, 1.0), Admission::started);  // 0.279 + 1.0 ≤ 1.6
  EXPECT_EQ(s.admit("huge2", RunClass::paced, 1.0), Admission::queued);
  EXPECT_EQ(s.queue_position("huge2"), 1);
  EXPECT_EQ(s.queue_position("b2"), 2);
  EXPECT_EQ(s.queue(), (std::vector<std::string>{"huge2", "b2"}));
  // A batch slot frees: the batch run starts, the paced one still waits for budget.
  EXPECT_EQ(s.release("b0").runs, std::vector<std::string>{"b2"});
  EXPECT_EQ(s.queue_position("huge2"), 1);
}

TEST(RunSchedulerTest, EachClassIsFifoAndPositionsFollowTheQueue) {
  RunScheduler s({.workers = 1, .cpu_budget = 0.1, .max_queued = 5});
  ASSERT_EQ(s.admit("running", RunClass::paced, 0.1), Admission::started);
  ASSERT_EQ(s.admit("batch", RunClass::batch, 0), Admission::started);
  EXPECT_EQ(s.admit("b1", RunClass::batch, 0), Admission::queued);
  EXPECT_EQ(s.admit("p1", RunClass::paced, 0.05), Admission::queued);
  EXPECT_EQ(s.admit("p2", RunClass::paced, 0.01), Admission::queued);  // fits alone, but behind p1
  EXPECT_EQ(s.admit("b2", RunClass::batch, 0), Admission::queued);
  EXPECT_EQ(s.queue(), (std::vector<std::string>{"p1", "p2", "b1", "b2"}));
  EXPECT_EQ(s.queue_position("b2"), 4);
  EXPECT_EQ(s.release("p1").runs, std::vector<std::string>{});  // a waiting run leaves: p2 still does not fit
  EXPECT_EQ(s.queue_position("p2"), 1);
  EXPECT_EQ(s.queue_position("b1"), 2);
  EXPECT_EQ(s.admit("x", RunClass::batch, 0), Admission::queued);
  EXPECT_EQ(s.admit("y", RunClass::batch, 0), Admission::queued);
  EXPECT_FALSE(s.can_admit());
  EXPECT_EQ(s.admit("z", RunClass::batch, 0), Admission::refused);        // five waiting: full
  EXPECT_EQ(s.admit("running", RunClass::paced, 0), Admission::refused);  // already admitted
}

TEST(RunSchedulerTest, AWaitingRunLeavingLetsACheaperOneBehindItStart) {
  RunScheduler s({.workers = 1, .cpu_budget = 1.0, .max_queued = 8});
  ASSERT_EQ(s.admit("a", RunClass::paced, 0.9), Admission::started);
  ASSERT_EQ(s.admit("big", RunClass::paced, 0.5), Admission::queued);
  ASSERT_EQ(s.admit("small", RunClass::paced, 0.05), Admission::queued);  // FIFO: behind big
  EXPECT_EQ(s.release("big").runs, std::vector<std::string>{"small"});
}

TEST(RunSchedulerTest, APaceChangeChangesTheBudgetInUseAndNeverPreempts) {
  RunScheduler s({.workers = 2, .cpu_budget = 1.0, .max_queued = 8});
  ASSERT_EQ(s.admit("a", RunClass::paced, 0.3), Admission::started);
  ASSERT_EQ(s.admit("b", RunClass::paced, 0.3), Admission::started);
  ASSERT_EQ(s.admit("c", RunClass::paced, 0.5), Admission::queued);
  EXPECT_TRUE(s.set_cost("a", 0.9).runs.empty());  // over the budget now: nobody is stopped
  EXPECT_NEAR(s.paced_in_use(), 1.2, 1e-12);
  EXPECT_EQ(s.slot("b"), Slot::held);
  EXPECT_EQ(s.set_cost("a", 0.1).runs, std::vector<std::string>{"c"});  // slower: c fits
  EXPECT_NEAR(s.paced_in_use(), 0.9, 1e-12);
  s.release("a");
  s.release("b");
  s.release("c");
  EXPECT_EQ(s.paced_in_use(), 0.0);
  EXPECT_TRUE(s.set_cost("nobody", 1.0).runs.empty());
}

TEST(RunSchedulerTest, ASweepAndBatchRunsShareTheSlotsFairly) {
  RunScheduler s({.workers = 2, .cpu_budget = 1.6, .max_queued = 64});
  ASSERT_TRUE(s.chain_begin());  // the sweep's two chains take both slots
  ASSERT_TRUE(s.chain_begin());
  EXPECT_EQ(s.admit("b0", RunClass::batch, 0), Admission::queued);
  EXPECT_EQ(s.admit("b1", RunClass::batch, 0), Admission::queued);
  Wake w;
  EXPECT_FALSE(s.chain_yield(w));  // a flight landed: its slot goes to b0
  EXPECT_EQ(w.runs, std::vector<std::string>{"b0"});
  Wake none;
  EXPECT_TRUE(s.chain_yield(none));  // one each: the other chain keeps its slot
  EXPECT_TRUE(none.runs.empty());
  EXPECT_EQ(s.chains_running(), 1);
  EXPECT_EQ(s.chains_parked(), 1);
  // b0 ends: one chain and b1 wait; the sweep holds one, batch runs none: b1.
  EXPECT_EQ(s.release("b0").runs, std::vector<std::string>{"b1"});
  // b1 ends, nobody else waits: the parked chain resumes.
  const Wake r = s.release("b1");
  EXPECT_TRUE(r.runs.empty());
  EXPECT_EQ(r.chains, 1);
  EXPECT_EQ(s.chains_running(), 2);
}

TEST(RunSchedulerTest, WithOneWorkerASweepAndBatchRunsTakeTurns) {
  RunScheduler s({.workers = 1, .cpu_budget = 0.8, .max_queued = 64});
  ASSERT_EQ(s.admit("b0", RunClass::batch, 0), Admission::started);
  EXPECT_FALSE(s.chain_begin());  // parked behind b0
  ASSERT_EQ(s.admit("b1", RunClass::batch, 0), Admission::queued);
  const Wake first = s.release("b0");  // b0 was served last: the chain's turn
  EXPECT_EQ(first.chains, 1);
  EXPECT_TRUE(first.runs.empty());
  Wake w;
  EXPECT_FALSE(s.chain_yield(w));  // a flight landed: b1's turn
  EXPECT_EQ(w.runs, std::vector<std::string>{"b1"});
  EXPECT_EQ(s.release("b1").chains, 1);
  Wake alone;
  EXPECT_TRUE(s.chain_yield(alone));  // nobody waits: it keeps going
  EXPECT_TRUE(s.chain_end().runs.empty());
  EXPECT_EQ(s.chains_running(), 0);
}

TEST(RunSchedulerTest, StopReleasesTheWaitingRunsAndStartsNoMore) {
  RunScheduler s({.workers = 1, .cpu_budget = 0.1, .max_queued = 4});
  s.admit("a", RunClass::paced, 0.1);
  s.admit("b", RunClass::batch, 0);
  s.admit("c", RunClass::batch, 0);
  s.admit("d", RunClass::paced, 0.1);
  EXPECT_EQ(s.stop(), (std::vector<std::string>{"d", "c"}));
  EXPECT_EQ(s.queued(), 0);
  EXPECT_EQ(s.active(), 2);  // a and b still hold theirs
  EXPECT_EQ(s.admit("e", RunClass::paced, 0), Admission::refused);
  EXPECT_FALSE(s.can_admit());
  EXPECT_FALSE(s.chain_begin());
  // Every run is then ended once, waiting or not: only what was held is given back.
  for (const char* id : {"a", "b", "c", "d"}) EXPECT_TRUE(s.release(id).runs.empty()) << id;
  EXPECT_EQ(s.active(), 0);
  EXPECT_EQ(s.paced_in_use(), 0.0);
}

TEST(RunSchedulerTest, ReleasingTwiceOrAnUnknownIdChangesNothing) {
  RunScheduler s({.workers = 1, .cpu_budget = 1.0, .max_queued = 4});
  s.admit("a", RunClass::batch, 0);
  s.admit("b", RunClass::batch, 0);
  EXPECT_EQ(s.release("a").runs, std::vector<std::string>{"b"});
  EXPECT_TRUE(s.release("a").runs.empty());
  EXPECT_TRUE(s.release("nobody").runs.empty());
  EXPECT_EQ(s.batch_runs(), 1);
  EXPECT_EQ(s.queued(), 0);
}

TEST(RunSchedulerConstructionTest, ImpossibleLimitsThrow) {
  EXPECT_THROW(RunScheduler({.workers = 0, .cpu_budget = 1, .max_queued = 4}), std::invalid_argument);
  EXPECT_THROW(RunScheduler({.workers = 1, .cpu_budget = 0, .max_queued = 4}), std::invalid_argument);
  EXPECT_THROW(RunScheduler({.workers = 1, .cpu_budget = 1, .max_queued = -1}), std::invalid_argument);
}

}  // namespace
}  // namespace octosim::engine
