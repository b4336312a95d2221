#pragma once
/// core: the few names every layer shares. A run's status (api/openapi.yaml, GET /api/runs/{id}) is
/// named here once and used as it is by the engine, the store, the service and the wire.
/// Pausing is not a status: a paused run is `running` with its `paused` flag set.

#include <array>
#include <optional>
#include <string_view>

namespace octosim {

/// `grounded`: the flight ran to its end but rests on the ground with the reference above it
/// (engine/flight_verdict.hpp), an outcome of its own rather than `completed`.
enum class RunStatus { queued, running, completed, diverged, grounded, cancelled, failed, interrupted };

inline constexpr std::array<RunStatus, 8> kAllRunStatuses = {
    RunStatus::queued,   RunStatus::running,   RunStatus::completed, RunStatus::diverged,
    RunStatus::grounded, RunStatus::cancelled, RunStatus::failed,    RunStatus::interrupted};

/// "queued", "running", ... as on the wire and in the database.
const char* to_string(RunStatus s);
/// The status named `name`, or nullopt.
std::optional<RunStatus> parse_run_status(std::string_view name);
/// queued and running are unfinished; every other status is final.
constexpr bool is_finished(RunStatus s) {
  return s != RunStatus::queued && s != RunStatus::running;
}

}  // namespace octosim
