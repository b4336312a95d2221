#include "store/run_id.hpp"

#include <gtest/gtest.h>

#include <set>

namespace octosim::store {
namespace {

TEST(RunIdTest, ShapeIsSixteenBase32Characters) {
  const std::string id = new_run_id();
  EXPECT_EQ(id.size(), kRunIdLength);
  EXPECT_TRUE(is_valid_run_id(id)) << id;
  EXPECT_FALSE(is_valid_run_id("0123456789abcdeU"));  // upper case
  EXPECT_FALSE(is_valid_run_id("0123456789abcdei"));  // i is not Crockford
  EXPECT_FALSE(is_valid_run_id("short"));
  EXPECT_FALSE(is_valid_run_id("../../etc/passwd"));
}

TEST(RunIdTest, StrictlyIncreasingWithinOneProcess) {
  std::string prev = new_run_id();
  std::set<std::string> seen{prev};
  for (int i = 0; i < 20000; ++i) {  // many per millisecond
    const std::string id = new_run_id();
    ASSERT_LT(prev, id);
    seen.insert(id);
    prev = id;
  }
  EXPECT_EQ(seen.size(), 20001u);
}

TEST(RunIdTest, SortsAsCreationTime) {
  EXPECT_LT(make_run_id(1'700'000'000'000, (1u << 30) - 1), make_run_id(1'700'000'000'001, 0));
  EXPECT_LT(make_run_id(999, 5), make_run_id(1'000'000'000'000, 0));
  EXPECT_EQ(make_run_id(0, 0), "0000000000000000");
  EXPECT_EQ(make_run_id(31, 33), "000000000z000011");
}

}  // namespace
}  // namespace octosim::store
