#pragma once
/// Which runs hold one of the `max_active` slots (advanced now) and which wait in the bounded
/// FIFO queue of `max_queued`. Pure bookkeeping, no threads and no lock: RunManager calls it
/// under its own mutex.
///
/// Each admitted run has one explicit slot state: `waiting` (queued), `held` (it may run), then
/// `released` (gone from the scheduler). A run gives a slot back only if it holds one, so
/// cancelling a queued run or stopping the engine never frees a slot that was not taken.

#include <deque>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

namespace octosim::engine {

enum class Slot { waiting, held, released };

enum class Admission { started, queued, refused };

class RunScheduler {
 public:
  /// @throws std::invalid_argument if max_active < 1 or max_queued < 0.
  RunScheduler(int max_active, int max_queued);

  /// Whether admit() would accept a run now.
  bool can_admit() const;
  /// A new run: `started` (it holds a slot: start it), `queued` (waiting), or `refused` (the
  /// queue is full, the scheduler is stopped, or the id is already admitted).
  Admission admit(const std::string& id);
  /// The run is over (finished, or cancelled while waiting): a held slot goes to the first
  /// waiting run, whose id is returned (start it); a waiting run just leaves the queue. An id
  /// already released, or never admitted, changes nothing.
  std::optional<std::string> release(const std::string& id);
  /// No more starts: every waiting run is released (they never held a slot) and returned, in
  /// queue order; held runs keep their slot until they release it.
  std::vector<std::string> stop();

  /// `released` for an id the scheduler does not hold or queue.
  Slot slot(const std::string& id) const;
  int active() const { return active_; }
  int queued() const { return static_cast<int>(queue_.size()); }
  bool stopped() const { return stopped_; }

 private:
  int max_active_, max_queued_;
  int active_ = 0;  // runs whose slot is held
  bool stopped_ = false;
  std::deque<std::string> queue_;                // waiting, oldest first
  std::unordered_map<std::string, Slot> slots_;  // waiting or held
};

}  // namespace octosim::engine
