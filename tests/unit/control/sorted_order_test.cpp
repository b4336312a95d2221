#include "control/fuzzy/sorted_order.hpp"

#include <gtest/gtest.h>

#include <random>

namespace octosim::control {
namespace {

class SortedOrderTest : public ::testing::Test {
 protected:
  void expect_sorted_permutation(const RuleVector& key, std::size_t m) const {
    ASSERT_EQ(order_.size(), m);
    std::array<bool, kMaxRules> seen{};
    for (std::size_t i = 0; i < m; ++i) {
      ASSERT_LT(order_.at(i), m);
      EXPECT_FALSE(seen[order_.at(i)]) << "index repeated";
      seen[order_.at(i)] = true;
      if (i > 0) {
        EXPECT_LE(key[order_.at(i - 1)], key[order_.at(i)]);
      }
    }
  }
  SortedOrder order_;
};

TEST_F(SortedOrderTest, SortsRandomKeysOfEverySize) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  RuleVector key{};
  for (std::size_t m = 1; m <= kMaxRules; ++m) {
    for (auto& k : key) k = u(rng);
    order_.update(key, m);
    expect_sorted_permutation(key, m);
  }
}

TEST_F(SortedOrderTest, ResortsFromAReversedWarmStart) {
  RuleVector key{};
  for (std::size_t l = 0; l < kMaxRules; ++l) key[l] = static_cast<double>(l);
  order_.update(key, kMaxRules);
  for (std::size_t l = 0; l < kMaxRules; ++l) key[l] = -static_cast<double>(l);
  order_.update(key, kMaxRules);
  expect_sorted_permutation(key, kMaxRules);
  EXPECT_EQ(order_.at(0), kMaxRules - 1);
}

TEST_F(SortedOrderTest, FollowsSmallDrift) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> step(0.0, 0.01);
  RuleVector key{};
  for (auto& k : key) k = step(rng);
  for (int t = 0; t < 500; ++t) {
    for (auto& k : key) k += step(rng);
    order_.update(key, kMaxRules);
    expect_sorted_permutation(key, kMaxRules);
  }
}

TEST_F(SortedOrderTest, EqualKeysKeepTheirPreviousOrder) {
  RuleVector key{};
  key[0] = 2.0;
  key[1] = 1.0;
  key[2] = 0.0;
  order_.update(key, 3);  // 2, 1, 0
  key.fill(0.0);
  order_.update(key, 3);
  EXPECT_EQ(order_.at(0), 2u);
  EXPECT_EQ(order_.at(1), 1u);
  EXPECT_EQ(order_.at(2), 0u);
}

TEST_F(SortedOrderTest, NanKeysStillGiveAPermutation) {
  RuleVector key{};
  key.fill(std::nan(""));
  key[3] = 1.0;
  order_.update(key, 10);
  std::array<bool, kMaxRules> seen{};
  for (std::size_t i = 0; i < 10; ++i) seen[order_.at(i)] = true;
  for (std::size_t i = 0; i < 10; ++i) EXPECT_TRUE(seen[i]);
}

}  // namespace
}  // namespace octosim::control
