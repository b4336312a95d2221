#include "learning/worker_pool.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

namespace octosim::learning {
namespace {

TEST(WorkerPool, RunsItsChunksAtOnceOnThreadsOfTheirOwn) {
  WorkerPool pool(2);
  ASSERT_EQ(pool.size(), 2);
  for (int round = 0; round < 50; ++round) {  // the pool is reused, as a vector env's steps reuse it
    std::atomic<int> arrived{0};
    std::array<std::thread::id, 2> ids;
    std::array<bool, 2> met{};
    auto job = [&](int c) {
      ids[static_cast<std::size_t>(c)] = std::this_thread::get_id();
      ++arrived;
      // Each chunk waits for the other: run one after the other, neither would see it arrive.
      const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
      while (arrived.load() < 2 && std::chrono::steady_clock::now() < until) std::this_thread::yield();
      met[static_cast<std::size_t>(c)] = arrived.load() == 2;
    };
    pool.run(2, job);
    EXPECT_TRUE(met[0] && met[1]) << "round " << round;
    EXPECT_EQ(ids[0], std::this_thread::get_id());  // chunk 0 is the caller's
    EXPECT_NE(ids[1], ids[0]);
  }
}

TEST(WorkerPool, RethrowsAChunksException) {
  WorkerPool pool(2);
  auto job = [](int c) {
    if (c == 1) throw std::runtime_error("chunk 1 failed");
  };
  EXPECT_THROW(pool.run(2, job), std::runtime_error);
  int runs = 0;
  auto count = [&](int) { ++runs; };
  pool.run(1, count);  // still usable, and a single chunk runs on the caller
  EXPECT_EQ(runs, 1);
}

}  // namespace
}  // namespace octosim::learning
