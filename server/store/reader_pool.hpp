#pragma once
/// Read connections for any thread: a small pool of read-only connections (WAL readers never
/// wait for the writer). `with(f)` borrows one for the duration of `f(RunRepository&)`, opening
/// a new connection while fewer than max_connections exist, else waiting for one to be returned.

#include <condition_variable>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

#include "store/database.hpp"
#include "store/run_repository.hpp"

namespace octosim::store {

class ReaderPool {
  struct Slot {
    explicit Slot(Database d) : db(std::move(d)), repo(db) {}
    Database db;
    RunRepository repo;
  };

 public:
  /// The database must exist and be migrated (open the writer first). Connections are opened
  /// lazily; a failure to open throws StoreError from with()/acquire().
  explicit ReaderPool(std::filesystem::path path, std::size_t max_connections = 4, OpenOptions options = {});
  ReaderPool(const ReaderPool&) = delete;
  ReaderPool& operator=(const ReaderPool&) = delete;

  /// A borrowed connection, returned to the pool on destruction.
  class Lease {
   public:
    Lease(ReaderPool& pool, std::unique_ptr<Slot> slot) : pool_(&pool), slot_(std::move(slot)) {}
    Lease(Lease&&) noexcept = default;
    Lease& operator=(Lease&&) = delete;
    ~Lease() {
      if (slot_) pool_->release(std::move(slot_));
    }
    RunRepository& repo() { return slot_->repo; }
    Database& db() { return slot_->db; }

   private:
    ReaderPool* pool_;
    std::unique_ptr<Slot> slot_;
  };

  Lease acquire();

  /// Runs f(RunRepository&) on a borrowed connection and returns its result; exceptions reach
  /// the caller.
  template <class F>
  decltype(auto) with(F&& f) {
    Lease lease = acquire();
    return std::forward<F>(f)(lease.repo());
  }

  std::size_t open_connections() const;

 private:
  void release(std::unique_ptr<Slot> slot);

  std::filesystem::path path_;
  std::size_t max_;
  OpenOptions options_;
  mutable std::mutex mutex_;
  std::condition_variable returned_;
  std::vector<std::unique_ptr<Slot>> idle_;
  std::size_t open_ = 0;  // idle + leased
};

}  // namespace octosim::store
