#include "engine/run_scheduler.hpp"

#include <algorithm>
#include <stdexcept>

namespace octosim::engine {

RunScheduler::RunScheduler(int max_active, int max_queued)
    : max_active_(max_active), max_queued_(max_queued) {
  if (max_active < 1) throw std::invalid_argument("RunScheduler: max_active must be at least 1");
  if (max_queued < 0) throw std::invalid_argument("RunScheduler: max_queued must not be negative");
}

bool RunScheduler::can_admit() const {
  return !stopped_ && (active_ < max_active_ || queued() < max_queued_);
}

Admission RunScheduler::admit(const std::string& id) {
  if (stopped_ || slots_.count(id)) return Admission::refused;
  if (active_ < max_active_) {
    slots_.emplace(id, Slot::held);
    ++active_;
    return Admission::started;
  }
  if (queued() < max_queued_) {
    slots_.emplace(id, Slot::waiting);
    queue_.push_back(id);
    return Admission::queued;
  }
  return Admission::refused;
}

std::optional<std::string> RunScheduler::release(const std::string& id) {
  const auto it = slots_.find(id);
  if (it == slots_.end()) return std::nullopt;
  const Slot was = it->second;
  slots_.erase(it);
  if (was == Slot::waiting) {
    queue_.erase(std::find(queue_.begin(), queue_.end(), id));
    return std::nullopt;
  }
  --active_;
  if (stopped_ || queue_.empty()) return std::nullopt;
  std::string next = std::move(queue_.front());
  queue_.pop_front();
  slots_[next] = Slot::held;
  ++active_;
  return next;
}

std::vector<std::string> RunScheduler::stop() {
  stopped_ = true;
  std::vector<std::string> waiting(queue_.begin(), queue_.end());
  for (const auto& id : waiting) slots_.erase(id);
  queue_.clear();
  return waiting;
}

Slot RunScheduler::slot(const std::string& id) const {
  const auto it = slots_.find(id);
  return it == slots_.end() ? Slot::released : it->second;
}

}  // namespace octosim::engine
