#include "http/rate_limiter.hpp"

#include <gtest/gtest.h>

namespace octosim::http {
namespace {

using namespace std::chrono_literals;

class RateLimiterTest : public ::testing::Test {
 protected:
  RateLimiter::Clock::time_point t0 = RateLimiter::Clock::now();
};

TEST_F(RateLimiterTest, BurstThenRefusedWithRetryAfter) {
  RateLimiter limiter(10.0, 30.0);
  for (int i = 0; i < 30; ++i) EXPECT_TRUE(limiter.take("a", t0).allowed) << i;
  const auto d = limiter.take("a", t0);
  EXPECT_FALSE(d.allowed);
  EXPECT_EQ(d.retry_after_s, 1);
}

TEST_F(RateLimiterTest, RefillsAtTheRate) {
  RateLimiter limiter(10.0, 30.0);
  for (int i = 0; i < 30; ++i) limiter.take("a", t0);
  EXPECT_FALSE(limiter.take("a", t0 + 50ms).allowed);
  EXPECT_TRUE(limiter.take("a", t0 + 100ms).allowed);
  EXPECT_FALSE(limiter.take("a", t0 + 100ms).allowed);
  // A long pause gives back the burst, not more.
  for (int i = 0; i < 30; ++i) EXPECT_TRUE(limiter.take("a", t0 + 1h).allowed);
  EXPECT_FALSE(limiter.take("a", t0 + 1h).allowed);
}

TEST_F(RateLimiterTest, ClientsAreIndependent) {
  RateLimiter limiter(1.0, 1.0);
  EXPECT_TRUE(limiter.take("a", t0).allowed);
  EXPECT_FALSE(limiter.take("a", t0).allowed);
  EXPECT_TRUE(limiter.take("b", t0).allowed);
}

TEST_F(RateLimiterTest, SlowRateRetryAfterRoundsUp) {
  RateLimiter limiter(0.25, 1.0);
  EXPECT_TRUE(limiter.take("a", t0).allowed);
  EXPECT_EQ(limiter.take("a", t0).retry_after_s, 4);
}

TEST_F(RateLimiterTest, ZeroRateIsOff) {
  RateLimiter limiter(0.0, 1.0);
  EXPECT_FALSE(limiter.enabled());
  for (int i = 0; i < 1000; ++i) EXPECT_TRUE(limiter.take("a", t0).allowed);
}

TEST_F(RateLimiterTest, ClientTableIsBounded) {
  RateLimiter limiter(1.0, 1.0, 3);
  for (int i = 0; i < 100; ++i) limiter.take("c" + std::to_string(i), t0 + std::chrono::seconds(i));
  // The newest client is still remembered (and empty).
  EXPECT_FALSE(limiter.take("c99", t0 + 99s).allowed);
}

}  // namespace
}  // namespace octosim::http
