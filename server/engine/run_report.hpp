#pragma once
/// JSON views of a run's results, shared by the command line and the server.

#include <nlohmann/json_fwd.hpp>
#include <string>

#include "engine/simulation.hpp"
#include "sim/metrics.hpp"

namespace octosim::engine {

nlohmann::json metrics_to_json(const sim::Metrics& m);

/// Runs a whole config headless (as fast as possible), streaming rows to `sink` (may be null),
/// and fills the wall-time metrics.
struct HeadlessResult {
  RunOutcome outcome;
  sim::Metrics metrics;
  std::vector<FlightEvent> events;
};
HeadlessResult run_headless(const config::RunConfig& config, TelemetrySink* sink);

/// CPU time consumed by the calling thread so far [s].
double thread_cpu_seconds();

}  // namespace octosim::engine
