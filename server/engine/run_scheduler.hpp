#pragma once
/// Which runs advance now and which wait, by the work they need rather than by their count.
/// Pure bookkeeping, no threads and no lock: RunManager calls it under its own mutex.
///
/// Two classes of work share the `workers` threads:
/// - paced runs (pace > 0) sleep between chunks and hold no thread while they wait for wall
///   time. Each claims its cost (cores: pace × CPU per simulated second, at most 1, see
///   cost_model.hpp) of the CPU budget (workers × the utilisation fraction). A paced run starts
///   when the paced runs admitted so far plus its own cost fit in the budget (or when no paced
///   run holds any: one costlier than the whole budget still runs, alone).
/// - batch work keeps a thread busy for as long as it lasts: pace-0 runs and background chains
///   (a sweep's flights). At most `workers` of them at once (the batch slots). A batch run holds
///   its slot until it ends; a chain holds one between its yield points (each landed flight).
///   Fair share when both want slots: a free slot goes to the kind holding fewer, and on a tie
///   to the kind not served last; a chain at its yield point gives its slot up by the same rule.
///   So a sweep keeps half the slots (at least one) while batch runs wait, and batch runs get
///   the rest; with one worker they take turns (a flight, a run, a flight...).
/// Every chain and run cuts its work into ~2 ms chunks re-posted to the shared FIFO, so a paced
/// chunk waits behind at most one chunk per busy thread, whatever the batch load.
///
/// The queue: paced runs ahead of batch runs, each in arrival order (a paced run that fits never
/// waits behind a batch run); at most max_queued in all, then refused. A pace command changes a
/// running paced run's cost (set_cost); nothing is ever preempted, so the budget in use may go
/// over the budget until runs end. A batch run re-paced stays in its batch slot.

#include <deque>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

namespace octosim::engine {

enum class Slot { waiting, held, released };

enum class Admission { started, queued, refused };

enum class RunClass { paced, batch };

struct SchedulerLimits {
  int workers = 1;          // batch slots
  double cpu_budget = 0.8;  // [cores] for paced runs
  int max_queued = 64;
};

/// Who may go now, after a change: runs to start, parked chains to resume.
struct Wake {
  std::vector<std::string> runs;
  int chains = 0;
};

class RunScheduler {
 public:
  /// @throws std::invalid_argument if workers < 1, cpu_budget is not positive, or max_queued < 0.
  explicit RunScheduler(const SchedulerLimits& limits);

  /// Whether the queue has room: any run would be admitted now (started or queued).
  bool can_admit() const;
  /// Whether a run of `cls` costing `cost` would be admitted now (it may start though the
  /// queue is full).
  bool can_admit(RunClass cls, double cost) const;
  /// A new run of `cls` costing `cost` cores (paced; ignored for batch): `started` (start it),
  /// `queued`, or `refused` (queue full, stopped, or the id already admitted).
  Admission admit(const std::string& id, RunClass cls, double cost);
  /// The run is over (finished, or cancelled while waiting): what it held goes to whoever waits.
  /// An id already released, or never admitted, changes nothing.
  Wake release(const std::string& id);
  /// A paced run's cost changed (a pace command, a better cost estimate): held or waiting.
  Wake set_cost(const std::string& id, double cost);
  /// No more starts: every waiting run is released (it held nothing) and returned, in queue
  /// order; held runs keep what they hold until released.
  std::vector<std::string> stop();

  // Background chains (anonymous: RunManager keeps the parked ones).
  /// A new chain: true if it holds a batch slot now, false if it is parked.
  bool chain_begin();
  /// A running chain at a yield point: true if it keeps its slot; false if it is parked and its
  /// slot went to `wake`.
  bool chain_yield(Wake& wake);
  /// A running chain ended: its slot goes to whoever waits.
  Wake chain_end();
  /// A parked chain ended without running again (the engine stops).
  void chain_dropped();

  Slot slot(const std::string& id) const;
  /// 1-based place in the queue (paced runs first), nullopt when not waiting.
  std::optional<int> queue_position(const std::string& id) const;
  /// The waiting runs, in queue order.
  std::vector<std::string> queue() const;

  const SchedulerLimits& limits() const { return limits_; }
  double paced_in_use() const { return paced_used_; }  // [cores]
  int paced_running() const { return paced_held_; }
  int batch_runs() const { return batch_held_; }
  int chains_running() const { return chains_held_; }
  int chains_parked() const { return chains_parked_; }
  int active() const { return paced_held_ + batch_held_; }
  int queued_paced() const { return static_cast<int>(paced_queue_.size()); }
  int queued_batch() const { return static_cast<int>(batch_queue_.size()); }
  int queued() const { return queued_paced() + queued_batch(); }
  bool stopped() const { return stopped_; }

 private:
  struct Entry {
    RunClass cls;
    double cost;
    Slot slot;
  };
  bool paced_fits(double cost) const;
  bool free_batch_slot() const { return batch_held_ + chains_held_ < limits_.workers; }
  bool prefer_chain() const;  // both kinds want a free slot: does a chain get it?
  Wake grant();

  SchedulerLimits limits_;
  double paced_used_ = 0.0;
  int paced_held_ = 0, batch_held_ = 0, chains_held_ = 0, chains_parked_ = 0;
  bool last_grant_chain_ = false;
  bool stopped_ = false;
  std::deque<std::string> paced_queue_, batch_queue_;  // waiting, oldest first
  std::unordered_map<std::string, Entry> entries_;     // waiting or held
};

}  // namespace octosim::engine
