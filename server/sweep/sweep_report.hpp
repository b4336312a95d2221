#pragma once
/// A sweep's results, read from the store: the aggregates (per controller, between controllers,
/// the worst flights) and the three views of `octosim sweep report` (text, CSV, JSON), which the
/// REST API serves as well.
///
/// Which flights count: a metric's distribution is over the controller's completed flights
/// whose value is defined (a diverged flight's metrics cover only the time it flew); the success
/// rate is over all its recorded flights (diverged and crashed ones are failures); a paired
/// difference is over the cases both controllers completed with both values defined. Values are
/// summed in (case, controller) order, so the same flights give the same bits.
///
/// CSV, one row per flight in (case, controller) order: case, controller, one column per case
/// parameter (its pointer as the header; the value as JSON), status, success (1/0), one column
/// per metric (shortest round-trip text, empty when undefined), error. Deterministic: the same
/// flights give the same bytes, however they were sharded and merged.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "sweep/sweep_plan.hpp"
#include "sweep/sweep_repository.hpp"
#include "sweep/sweep_stats.hpp"

namespace octosim::sweep {

/// The diverged and grounded flights by the judge's cause (sim/flight_verdict.hpp, true plant),
/// read from each flight's error (its status reason).
struct CauseCounts {
  std::int64_t infeasible = 0, saturated = 0, grounded = 0, unstable = 0, unknown = 0;
};

struct ControllerAggregate {
  std::string label;
  std::int64_t flights = 0, completed = 0, diverged = 0, grounded = 0, crashed = 0, successes = 0;
  CauseCounts causes;
  double success_rate = 0.0;
  Interval success_ci{0.0, 0.0};  // Wilson 95 %
  std::vector<Summary> metrics;   // in the spec's metric order
  // Per metric, the completed flights whose run report lacks it (fdi/* without fdi.enabled,
  // estimation/* without an estimator) or holds null (settling_time/x without a step): left out
  // of its summary and counted here, so an absent metric reads as absent, not as few flights.
  std::vector<std::int64_t> missing;
};

/// Controller a's values minus controller b's (a < b), per metric.
struct PairAggregate {
  int a = 0, b = 0;
  std::vector<PairedDifference> metrics;
};

struct WorstFlight {
  std::int64_t case_index = 0;
  int controller_index = 0;
  FlightStatus status = FlightStatus::completed;
  std::optional<double> value;  // of the ranking metric
  double sim_time = 0.0;
  nlohmann::json params;
  std::optional<std::string> error;
};

struct AggregateOptions {
  int worst_metric = 0;  // index into the spec's metrics
  std::size_t worst_n = 10;
};

struct SweepAggregates {
  std::vector<std::string> metrics;
  std::vector<ControllerAggregate> controllers;
  std::vector<PairAggregate> pairs;
  int worst_metric = 0;
  /// Crashed flights first, then diverged (earliest first), then grounded, then completed by the metric,
  /// largest first; ties by case, controller.
  std::vector<WorstFlight> worst;
  std::int64_t flights_recorded = 0;
};

/// One pass over the sweep's flights.
SweepAggregates aggregate_sweep(SweepRepository& repo, const SweepRecord& sweep, const SweepPlan& plan,
                                const AggregateOptions& options = {});

/// The plan of a stored sweep (its flights not validated again). Throws std::invalid_argument
/// when the stored spec does not read back (a build that does not know one of its fields).
SweepPlan stored_plan(const SweepRecord& sweep);

nlohmann::json to_json(const SweepRecord& sweep);
nlohmann::json to_json(const SweepAggregates& aggregates, const SweepPlan& plan);
nlohmann::json to_json(const FlightRecord& flight, const SweepPlan& plan);

/// A number as the text report's tables show it, for people: kTableDigits significant digits
/// in fixed notation for magnitudes in [1e-4, 1e9) (123456 reads 123456, 0.00123456 reads
/// 0.001235), exponent notation beyond them only; "-" for NaN. The CSV and JSON keep every digit.
inline constexpr int kTableDigits = 4;
std::string table_number(double x);

/// The text summary of `octosim sweep report`.
std::string format_report(const SweepRecord& sweep, const SweepPlan& plan, const SweepAggregates& aggregates);
/// The CSV's header line and one flight's line (each with its "\n"), for a body streamed in
/// chunks: page through SweepRepository::page_flights and append csv_row of each.
std::string csv_header(const SweepPlan& plan);
void append_csv_row(std::string& out, const SweepPlan& plan, const FlightRecord& flight);
/// CSV, streamed flight by flight (see above).
void write_csv(SweepRepository& repo, const SweepRecord& sweep, const SweepPlan& plan, std::ostream& out);
/// {"sweep": ..., "aggregates": ..., "cases": [...]}, the cases streamed one per line.
void write_json(SweepRepository& repo, const SweepRecord& sweep, const SweepPlan& plan,
                const SweepAggregates& aggregates, std::ostream& out);

}  // namespace octosim::sweep
