#include "engine/run_scheduler.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace octosim::engine {

namespace {
// Costs are sums of measured doubles: a run that fits exactly must not be refused by rounding.
constexpr double kSlack = 1e-9;
}  // namespace

RunScheduler::RunScheduler(const SchedulerLimits& limits) : limits_(limits) {
  if (limits.workers < 1) throw std::invalid_argument("RunScheduler: workers must be at least 1");
  if (!(std::isfinite(limits.cpu_budget) && limits.cpu_budget > 0.0))
    throw std::invalid_argument("RunScheduler: cpu_budget must be a positive number");
  if (limits.max_queued < 0) throw std::invalid_argument("RunScheduler: max_queued must not be negative");
}

bool RunScheduler::paced_fits(double cost) const {
  return paced_held_ == 0 || paced_used_ + cost <= limits_.cpu_budget + kSlack;
}

bool RunScheduler::can_admit() const {
  return !stopped_ && queued() < limits_.max_queued;
}

bool RunScheduler::can_admit(RunClass cls, double cost) const {
  if (stopped_) return false;
  const bool starts = cls == RunClass::paced ? paced_queue_.empty() && paced_fits(std::max(0.0, cost))
                                             : batch_queue_.empty() && free_batch_slot();
  return starts || queued() < limits_.max_queued;
}

Admission RunScheduler::admit(const std::string& id, RunClass cls, double cost) {
  if (stopped_ || entries_.count(id)) return Admission::refused;
  cost = cls == RunClass::paced ? std::max(0.0, cost) : 0.0;
  // Each class is FIFO: a run that would fit still waits behind its own class's queue.
  const bool starts = cls == RunClass::paced ? paced_queue_.empty() && paced_fits(cost)
                                             : batch_queue_.empty() && free_batch_slot();
  if (starts) {
    entries_.emplace(id, Entry{cls, cost, Slot::held});
    if (cls == RunClass::paced) {
      ++paced_held_;
      paced_used_ += cost;
    } else {
      ++batch_held_;
      last_grant_chain_ = false;
    }
    return Admission::started;
  }
  if (queued() >= limits_.max_queued) return Admission::refused;
  entries_.emplace(id, Entry{cls, cost, Slot::waiting});
  (cls == RunClass::paced ? paced_queue_ : batch_queue_).push_back(id);
  return Admission::queued;
}

Wake RunScheduler::release(const std::string& id) {
  const auto it = entries_.find(id);
  if (it == entries_.end()) return {};
  const Entry e = it->second;
  entries_.erase(it);
  if (e.slot == Slot::waiting) {
    auto& q = e.cls == RunClass::paced ? paced_queue_ : batch_queue_;
    q.erase(std::find(q.begin(), q.end(), id));
    return grant();  // the run behind it may fit where it did not
  }
  if (e.cls == RunClass::paced) {
    --paced_held_;
    paced_used_ = paced_held_ == 0 ? 0.0 : std::max(0.0, paced_used_ - e.cost);
  } else {
    --batch_held_;
  }
  return grant();
}

Wake RunScheduler::set_cost(const std::string& id, double cost) {
  const auto it = entries_.find(id);
  if (it == entries_.end() || it->second.cls != RunClass::paced) return {};
  cost = std::max(0.0, cost);
  if (it->second.slot == Slot::held) paced_used_ = std::max(0.0, paced_used_ + cost - it->second.cost);
  it->second.cost = cost;
  return grant();
}

std::vector<std::string> RunScheduler::stop() {
  stopped_ = true;
  std::vector<std::string> waiting = queue();
  for (const auto& id : waiting) entries_.erase(id);
  paced_queue_.clear();
  batch_queue_.clear();
  return waiting;
}

bool RunScheduler::prefer_chain() const {
  if (chains_held_ != batch_held_) return chains_held_ < batch_held_;
  return !last_grant_chain_;
}

Wake RunScheduler::grant() {
  Wake w;
  if (stopped_) return w;
  while (!paced_queue_.empty() && paced_fits(entries_.at(paced_queue_.front()).cost)) {
    const std::string id = std::move(paced_queue_.front());
    paced_queue_.pop_front();
    Entry& e = entries_.at(id);
    e.slot = Slot::held;
    ++paced_held_;
    paced_used_ += e.cost;
    w.runs.push_back(id);
  }
  while (free_batch_slot()) {
    const bool want_run = !batch_queue_.empty(), want_chain = chains_parked_ > 0;
    if (!want_run && !want_chain) break;
    if (want_chain && (!want_run || prefer_chain())) {
      --chains_parked_;
      ++chains_held_;
      ++w.chains;
      last_grant_chain_ = true;
    } else {
      const std::string id = std::move(batch_queue_.front());
      batch_queue_.pop_front();
      entries_.at(id).slot = Slot::held;
      ++batch_held_;
      w.runs.push_back(id);
      last_grant_chain_ = false;
    }
  }
  return w;
}

bool RunScheduler::chain_begin() {
  if (!stopped_ && free_batch_slot() && (batch_queue_.empty() || prefer_chain())) {
    ++chains_held_;
    last_grant_chain_ = true;
    return true;
  }
  ++chains_parked_;
  return false;
}

bool RunScheduler::chain_yield(Wake& wake) {
  if (batch_queue_.empty() || stopped_) return true;  // nobody waits for a slot
  --chains_held_;
  if (prefer_chain()) {
    ++chains_held_;
    last_grant_chain_ = true;
    return true;
  }
  ++chains_parked_;
  Wake w = grant();
  wake.runs.insert(wake.runs.end(), w.runs.begin(), w.runs.end());
  wake.chains += w.chains;
  return false;
}

Wake RunScheduler::chain_end() {
  if (chains_held_ > 0) --chains_held_;
  return grant();
}

void RunScheduler::chain_dropped() {
  if (chains_parked_ > 0) --chains_parked_;
}

Slot RunScheduler::slot(const std::string& id) const {
  const auto it = entries_.find(id);
  return it == entries_.end() ? Slot::released : it->second.slot;
}

std::optional<int> RunScheduler::queue_position(const std::string& id) const {
  const auto it = entries_.find(id);
  if (it == entries_.end() || it->second.slot != Slot::waiting) return std::nullopt;
  const auto& q = it->second.cls == RunClass::paced ? paced_queue_ : batch_queue_;
  const int base = it->second.cls == RunClass::paced ? 0 : queued_paced();
  return base + 1 + static_cast<int>(std::find(q.begin(), q.end(), id) - q.begin());
}

std::vector<std::string> RunScheduler::queue() const {
  std::vector<std::string> all(paced_queue_.begin(), paced_queue_.end());
  all.insert(all.end(), batch_queue_.begin(), batch_queue_.end());
  return all;
}

}  // namespace octosim::engine
