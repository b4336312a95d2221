#pragma once
/// The sweep service: sweeps created from a spec (issue 12), flown one at a time in the order
/// they came, on the engine's worker pool, recorded through the store's writer; read (progress,
/// aggregates, flights paged and sorted), cancelled, deleted, exported as CSV, imported from a
/// sweep file made by `octosim sweep run` / `merge`.
///
/// Sharing the pool: a sweep's flights are engine tasks (RunManager::post_task), each one
/// flight posting the next behind whatever else waits, at most `workers` at once; an interactive
/// run's next chunk therefore waits for one flight at most (a `paper` flight is ≈ 0.25 s).
///
/// Nothing is lost when the server stops or dies: each batch of landed flights is committed as
/// it lands, a sweep that stop() interrupts is written back as queued, and start() resumes every
/// sweep a previous process left queued or running (its recorded flights are not flown again).
///
/// Threads: as RunService, every call returns at once and replies from the service's executor.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "engine/run_manager.hpp"
#include "service/outcome.hpp"
#include "service/owner.hpp"
#include "service/sweep_progress.hpp"
#include "store/store.hpp"
#include "sweep/sweep_report.hpp"
#include "sweep/sweep_runner.hpp"

namespace octosim::service {

struct SweepServiceOptions {
  int workers = 1;                                   // flights in the air at once
  std::int64_t max_cases = sweep::kDefaultMaxCases;  // a spec asking for more is refused
  int max_queued = 32;                               // sweeps waiting behind the one flying
  int threads = 1;                                   // the executor's (validation, reads)
  std::string version = "0";
  std::string git_commit = "unknown";
  std::filesystem::path import_dir;      // where an imported file is written first; empty: the temp dir
  std::filesystem::path migrations_dir;  // the store's; empty: store::find_migrations_dir()
};

struct SweepView {
  sweep::SweepRecord record;
  SweepProgressView progress;
};

struct SweepDetail {
  SweepView sweep;
  std::optional<sweep::SweepPlan> plan;              // of the stored spec
  std::optional<sweep::SweepAggregates> aggregates;  // when asked for
};

struct CreatedSweep {
  SweepView sweep;
};

struct FlightPageView {
  sweep::FlightPage page;
  std::optional<sweep::SweepPlan> plan;
};

struct FlightView {
  sweep::FlightRecord flight;
  std::optional<sweep::SweepPlan> plan;
};

/// A CSV download in progress: the next case to read.
class SweepCsvPull {
 private:
  friend class SweepService;
  std::string sweep_id;
  std::optional<sweep::SweepPlan> plan;
  std::int64_t next_case = 0;
  bool header_sent = false;
};

struct ImportedSweep {
  std::vector<std::string> ids;  // sweeps created or added to
  std::int64_t flights_added = 0;
};

class SweepService {
 public:
  template <class T>
  using Reply = std::function<void(Outcome<T>)>;

  SweepService(SweepServiceOptions options, engine::RunManager& engine, store::Store& store);
  ~SweepService();  // stop()
  SweepService(const SweepService&) = delete;
  SweepService& operator=(const SweepService&) = delete;

  /// Starts flying: first the sweeps a previous process left queued or running, oldest first.
  void start();
  /// Stops flying: the sweep in the air is written back as queued (it resumes at the next
  /// start), its landed flights committed; waits for the executor. Before the engine stops.
  void stop();

  /// Validates the spec (every flight, as a run config) and queues the sweep. Invalid: the
  /// fields (JSON Pointers into the spec) and why.
  /// `owner`: who the sweep is recorded as belonging to (empty: nobody).
  void create(nlohmann::json spec, Owner owner, Reply<CreatedSweep> reply);
  void create(nlohmann::json spec, Reply<CreatedSweep> reply) {
    create(std::move(spec), Owner{}, std::move(reply));
  }
  /// The sweep's owner as stored (empty: none); not_found when there is no such sweep.
  void owner(std::string id, Reply<Owner> reply);
  void list(Reply<std::vector<SweepView>> reply);
  /// With its aggregates when asked: the worst flights ranked by metric `worst_by` (one of the
  /// sweep's metrics; empty: its first; else an "invalid-parameter" Problem), `worst_n` of them.
  void get(std::string id, bool with_aggregates, std::string worst_by, std::size_t worst_n,
           Reply<SweepDetail> reply);
  /// The progress alone: cheap (no flight read for a live sweep).
  void progress(std::string id, Reply<SweepProgressView> reply);
  /// A page of flights, sorted by metric `sort_by` (one of the sweep's metrics; empty: by case),
  /// of one controller when `controller` names one (its label or its index; empty: every one).
  /// A parameter refused is Problem code "invalid-parameter" with the parameter's name as its
  /// field's pointer.
  void flights(std::string id, sweep::FlightQuery query, std::string sort_by, std::string controller,
               Reply<FlightPageView> reply);
  /// Flight (case, controller), the controller by label or index.
  void flight(std::string id, std::int64_t case_index, std::string controller, Reply<FlightView> reply);
  /// The status it had (queued or running); conflict when it is over.
  void cancel(std::string id, Reply<RunStatus> reply);
  /// Conflict while it is queued or running (cancel it first).
  void remove(std::string id, Reply<bool> reply);

  void open_csv(std::string id, Reply<std::shared_ptr<SweepCsvPull>> reply);
  /// The next piece of the CSV (the header, then up to 1000 flights); `last` with the last.
  void pull_csv(std::shared_ptr<SweepCsvPull> pull,
                std::function<void(Outcome<std::string>, bool last)> piece);

  /// Merges the sweeps of a sweep database file (its bytes) into the server's store.
  void import(std::string bytes, Reply<ImportedSweep> reply);

  /// Calls `f` on the executor after `delay` (a stream's next look at the progress).
  void after(std::chrono::milliseconds delay, std::function<void()> f);

  const SweepServiceOptions& options() const { return options_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  SweepServiceOptions options_;
};

}  // namespace octosim::service
