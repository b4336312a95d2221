#include "engine/run_scheduler.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace octosim::engine {
namespace {

class RunSchedulerTest : public ::testing::Test {
 protected:
  RunScheduler sched_{2, 2};  // two slots, two places in the queue
};

TEST_F(RunSchedulerTest, AdmitsIntoSlotsThenTheQueueThenRefuses) {
  EXPECT_EQ(sched_.admit("a"), Admission::started);
  EXPECT_EQ(sched_.admit("b"), Admission::started);
  EXPECT_EQ(sched_.admit("c"), Admission::queued);
  EXPECT_TRUE(sched_.can_admit());
  EXPECT_EQ(sched_.admit("d"), Admission::queued);
  EXPECT_FALSE(sched_.can_admit());
  EXPECT_EQ(sched_.admit("e"), Admission::refused);
  EXPECT_EQ(sched_.active(), 2);
  EXPECT_EQ(sched_.queued(), 2);
  EXPECT_EQ(sched_.slot("a"), Slot::held);
  EXPECT_EQ(sched_.slot("c"), Slot::waiting);
  EXPECT_EQ(sched_.slot("e"), Slot::released);
}

TEST_F(RunSchedulerTest, AnIdAlreadyAdmittedIsRefused) {
  EXPECT_EQ(sched_.admit("a"), Admission::started);
  EXPECT_EQ(sched_.admit("a"), Admission::refused);
  EXPECT_EQ(sched_.active(), 1);
}

TEST_F(RunSchedulerTest, AReleasedSlotGoesToTheOldestWaitingRun) {
  sched_.admit("a");
  sched_.admit("b");
  sched_.admit("c");
  sched_.admit("d");
  EXPECT_EQ(sched_.release("b"), "c");
  EXPECT_EQ(sched_.slot("b"), Slot::released);
  EXPECT_EQ(sched_.slot("c"), Slot::held);
  EXPECT_EQ(sched_.active(), 2);
  EXPECT_EQ(sched_.queued(), 1);
  EXPECT_EQ(sched_.release("a"), "d");
  EXPECT_EQ(sched_.release("c"), std::nullopt);  // nobody waits
  EXPECT_EQ(sched_.active(), 1);
}

TEST_F(RunSchedulerTest, CancellingAWaitingRunFreesNoSlot) {
  sched_.admit("a");
  sched_.admit("b");
  sched_.admit("c");
  sched_.admit("d");
  EXPECT_EQ(sched_.release("c"), std::nullopt);  // c leaves the queue; the slots are unchanged
  EXPECT_EQ(sched_.active(), 2);
  EXPECT_EQ(sched_.queued(), 1);
  EXPECT_EQ(sched_.release("a"), "d");  // d, not c, gets the next slot
  EXPECT_EQ(sched_.active(), 2);
}

TEST_F(RunSchedulerTest, ReleasingTwiceOrAnUnknownIdChangesNothing) {
  sched_.admit("a");
  sched_.admit("b");
  sched_.admit("c");
  EXPECT_EQ(sched_.release("a"), "c");
  EXPECT_EQ(sched_.release("a"), std::nullopt);
  EXPECT_EQ(sched_.release("nobody"), std::nullopt);
  EXPECT_EQ(sched_.active(), 2);
  EXPECT_EQ(sched_.queued(), 0);
}

TEST_F(RunSchedulerTest, StopReleasesTheWaitingRunsAndStartsNoMore) {
  sched_.admit("a");
  sched_.admit("b");
  sched_.admit("c");
  sched_.admit("d");
  EXPECT_EQ(sched_.stop(), (std::vector<std::string>{"c", "d"}));
  EXPECT_EQ(sched_.queued(), 0);
  EXPECT_EQ(sched_.active(), 2);  // a and b still hold theirs
  EXPECT_EQ(sched_.admit("e"), Admission::refused);
  EXPECT_FALSE(sched_.can_admit());
  // Every run is then ended once, waiting or not: only the held slots are given back.
  for (const char* id : {"a", "b", "c", "d"}) EXPECT_EQ(sched_.release(id), std::nullopt) << id;
  EXPECT_EQ(sched_.active(), 0);
}

TEST_F(RunSchedulerTest, AnEmptyQueueStillStartsRunsInFreeSlots) {
  RunScheduler no_queue(1, 0);
  EXPECT_EQ(no_queue.admit("a"), Admission::started);
  EXPECT_EQ(no_queue.admit("b"), Admission::refused);
  no_queue.release("a");
  EXPECT_EQ(no_queue.admit("b"), Admission::started);
}

TEST(RunSchedulerConstructionTest, ImpossibleLimitsThrow) {
  EXPECT_THROW(RunScheduler(0, 4), std::invalid_argument);
  EXPECT_THROW(RunScheduler(1, -1), std::invalid_argument);
}

}  // namespace
}  // namespace octosim::engine
