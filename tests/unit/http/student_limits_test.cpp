#include "http/student_limits.hpp"

#include <gtest/gtest.h>

#include <set>

namespace octosim::http {
namespace {

using namespace std::chrono_literals;

class StudentLimitsTest : public ::testing::Test {
 protected:
  StudentLimits::Clock::time_point t0 = StudentLimits::Clock::now();
  std::set<std::string> live;  // what the engine says is queued or flying
  std::function<bool(const std::string&)> is_live = [this](const std::string& id) {
    return live.count(id) > 0;
  };
  // Reserves and creates run `id` for `who`.
  bool launch(StudentLimits& l, const std::string& who, const std::string& id,
              StudentLimits::Clock::time_point t) {
    if (!l.reserve(who, is_live, t).allowed) return false;
    l.created(who, id);
    live.insert(id);
    return true;
  }
};

TEST_F(StudentLimitsTest, LiveRunsAtOnceUntilOneEnds) {
  StudentLimits l(3, 0);
  EXPECT_TRUE(launch(l, "ada", "r1", t0));
  EXPECT_TRUE(launch(l, "ada", "r2", t0));
  EXPECT_TRUE(launch(l, "ada", "r3", t0));
  const auto d = l.reserve("ada", is_live, t0);
  EXPECT_FALSE(d.allowed);
  EXPECT_EQ(d.retry_after_s, StudentLimits::kLiveRetryAfterS);
  EXPECT_NE(d.detail.find("3 runs live at once"), std::string::npos) << d.detail;
  EXPECT_NE(d.detail.find("one must end first"), std::string::npos) << d.detail;
  EXPECT_TRUE(launch(l, "bob", "b1", t0));  // each student their own
  live.erase("r2");                         // ended (or was cancelled, by anyone)
  EXPECT_TRUE(launch(l, "ada", "r4", t0));
  EXPECT_FALSE(l.reserve("ada", is_live, t0).allowed);
}

TEST_F(StudentLimitsTest, AReservationHoldsItsPlaceUntilAnswered) {
  StudentLimits l(1, 0);
  ASSERT_TRUE(l.reserve("ada", is_live, t0).allowed);
  EXPECT_FALSE(l.reserve("ada", is_live, t0).allowed);  // two POSTs at once: one place
  l.not_created("ada");                                 // e.g. the queue was full
  EXPECT_TRUE(l.reserve("ada", is_live, t0).allowed);
}

TEST_F(StudentLimitsTest, RunsPerMinuteInASlidingWindow) {
  StudentLimits l(0, 3);
  EXPECT_TRUE(launch(l, "ada", "r1", t0));
  EXPECT_TRUE(launch(l, "ada", "r2", t0 + 10s));
  EXPECT_TRUE(launch(l, "ada", "r3", t0 + 20s));
  const auto d = l.reserve("ada", is_live, t0 + 30s);
  EXPECT_FALSE(d.allowed);
  EXPECT_EQ(d.retry_after_s, 30);  // r1 leaves the window at t0 + 60 s
  EXPECT_NE(d.detail.find("3 runs per minute"), std::string::npos) << d.detail;
  EXPECT_NE(d.detail.find("retry in 30 s"), std::string::npos) << d.detail;
  EXPECT_FALSE(l.reserve("ada", is_live, t0 + 59s).allowed);
  EXPECT_TRUE(launch(l, "ada", "r4", t0 + 60s));
  EXPECT_FALSE(l.reserve("ada", is_live, t0 + 61s).allowed);
  EXPECT_TRUE(launch(l, "bob", "b1", t0 + 61s));
}

TEST_F(StudentLimitsTest, ARunNotCreatedDoesNotCountAgainstTheMinute) {
  StudentLimits l(0, 1);
  ASSERT_TRUE(l.reserve("ada", is_live, t0).allowed);
  l.not_created("ada");
  EXPECT_TRUE(launch(l, "ada", "r1", t0));
  EXPECT_FALSE(l.reserve("ada", is_live, t0).allowed);
}

TEST_F(StudentLimitsTest, ZeroTurnsALimitOff) {
  StudentLimits l(0, 0);
  for (int i = 0; i < 100; ++i) EXPECT_TRUE(launch(l, "ada", "r" + std::to_string(i), t0));
}

}  // namespace
}  // namespace octosim::http
