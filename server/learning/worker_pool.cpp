#include "learning/worker_pool.hpp"

namespace octosim::learning {

WorkerPool::WorkerPool(int threads) {
  for (int i = 1; i < threads; ++i) workers_.emplace_back([this, i] { work(i); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard lock(mu_);
    stop_ = true;
  }
  start_.notify_all();
  for (auto& t : workers_) t.join();
}

void WorkerPool::run_erased(int chunks, void* ctx, Fn fn) {
  if (chunks <= 1 || workers_.empty()) {
    for (int c = 0; c < chunks; ++c) fn(ctx, c);
    return;
  }
  {
    std::lock_guard lock(mu_);
    ctx_ = ctx;
    fn_ = fn;
    chunks_ = chunks;
    pending_ = chunks - 1;
    error_ = nullptr;
    ++generation_;
  }
  start_.notify_all();
  std::exception_ptr mine;
  try {
    fn(ctx, 0);
  } catch (...) {
    mine = std::current_exception();
  }
  std::unique_lock lock(mu_);
  done_.wait(lock, [this] { return pending_ == 0; });
  if (mine) std::rethrow_exception(mine);
  if (error_) std::rethrow_exception(error_);
}

void WorkerPool::work(int index) {
  long long seen = 0;
  for (;;) {
    void* ctx;
    Fn fn;
    {
      std::unique_lock lock(mu_);
      start_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      if (index >= chunks_) continue;
      ctx = ctx_;
      fn = fn_;
    }
    std::exception_ptr err;
    try {
      fn(ctx, index);
    } catch (...) {
      err = std::current_exception();
    }
    std::lock_guard lock(mu_);
    if (err && !error_) error_ = err;
    if (--pending_ == 0) done_.notify_one();
  }
}

}  // namespace octosim::learning
