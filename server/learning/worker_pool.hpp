#pragma once
/// A small fixed pool of threads that run one job in chunks and wait for all of them: a vector
/// environment's step splits its vehicles over it. The caller's thread runs chunk 0, so a pool
/// of one thread starts none. run() allocates nothing.

#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace octosim::learning {

class WorkerPool {
 public:
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }

  /// Calls f(c) for c in [0, chunks) (chunks ≤ size()), chunk c on thread c; returns when all are
  /// done. An exception in a chunk is rethrown here (the first one's).
  template <class F>
  void run(int chunks, F& f) {
    run_erased(chunks, &f, [](void* p, int c) { (*static_cast<F*>(p))(c); });
  }

 private:
  using Fn = void (*)(void*, int);
  void run_erased(int chunks, void* ctx, Fn fn);
  void work(int index);

  std::vector<std::thread> workers_;
  std::mutex mu_;
  std::condition_variable start_, done_;
  long long generation_ = 0;
  int chunks_ = 0, pending_ = 0;
  void* ctx_ = nullptr;
  Fn fn_ = nullptr;
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace octosim::learning
