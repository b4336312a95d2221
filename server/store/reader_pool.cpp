#include "store/reader_pool.hpp"

#include <algorithm>

namespace octosim::store {

ReaderPool::ReaderPool(std::filesystem::path path, std::size_t max_connections, OpenOptions options)
    : path_(std::move(path)), max_(std::max<std::size_t>(max_connections, 1)), options_(options) {
  options_.read_only = true;
}

ReaderPool::Lease ReaderPool::acquire() {
  std::unique_lock lock(mutex_);
  returned_.wait(lock, [&] { return !idle_.empty() || open_ < max_; });
  if (!idle_.empty()) {
    std::unique_ptr<Slot> slot = std::move(idle_.back());
    idle_.pop_back();
    return Lease(*this, std::move(slot));
  }
  ++open_;  // reserve the place, open outside the lock
  lock.unlock();
  try {
    return Lease(*this, std::make_unique<Slot>(Database::open_reader(path_, options_)));
  } catch (...) {
    lock.lock();
    --open_;
    lock.unlock();
    returned_.notify_one();
    throw;
  }
}

void ReaderPool::release(std::unique_ptr<Slot> slot) {
  {
    std::lock_guard lock(mutex_);
    idle_.push_back(std::move(slot));
  }
  returned_.notify_one();
}

std::size_t ReaderPool::open_connections() const {
  std::lock_guard lock(mutex_);
  return open_;
}

}  // namespace octosim::store
