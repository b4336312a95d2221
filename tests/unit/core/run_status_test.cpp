#include "core/run_status.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace octosim {
namespace {

TEST(RunStatusTest, EveryStatusRoundTripsThroughItsName) {
  std::set<std::string> names;
  for (RunStatus s : kAllRunStatuses) {
    const std::string name = to_string(s);
    names.insert(name);
    ASSERT_EQ(parse_run_status(name), s) << name;
  }
  EXPECT_EQ(names.size(), kAllRunStatuses.size());  // no two statuses share a name
}

TEST(RunStatusTest, NamesAreTheContractsNames) {
  EXPECT_STREQ(to_string(RunStatus::queued), "queued");
  EXPECT_STREQ(to_string(RunStatus::interrupted), "interrupted");
  EXPECT_FALSE(parse_run_status("paused").has_value());  // pausing is a flag, not a status
  EXPECT_FALSE(parse_run_status("Completed").has_value());
  EXPECT_FALSE(parse_run_status("").has_value());
}

TEST(RunStatusTest, OnlyQueuedAndRunningAreUnfinished) {
  for (RunStatus s : kAllRunStatuses)
    EXPECT_EQ(is_finished(s), s != RunStatus::queued && s != RunStatus::running) << to_string(s);
}

}  // namespace
}  // namespace octosim
