#pragma once
/// One flight of a sweep (case k, controller c), pure computation: flown whole (fly_flight, as
/// `octosim run` flies a config), or in steps (FlightInFlight, as a server's engine flies it:
/// a few ms of it per task, so that paced runs' chunks interleave). Both give the same flight
/// bit for bit: the Simulation is the same however its steps are cut.
///
/// It diverging is a result (FlightStatus::diverged); an exception while building or flying it
/// is FlightStatus::crashed with its message.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "store/records.hpp"
#include "sweep/sweep_plan.hpp"
#include "sweep/sweep_repository.hpp"

namespace octosim::engine {
class Simulation;
}

namespace octosim::sweep {

/// A flight's kept telemetry, stored as an ordinary run (runs, telemetry_chunks, events, metrics).
struct KeptRun {
  store::RunRecord run;  // id, name, scenario, controller, normalised config, columns, build
  store::TelemetryChunk rows;
  std::vector<store::EventRecord> events;
  store::RunFinish finish;  // status, reason, every metric, sim_time
};

struct FlownFlight {
  FlightRecord record;
  std::optional<KeptRun> kept;  // when the spec keeps this flight's telemetry
};

struct FlyOptions {
  const std::atomic<bool>* cancel = nullptr;  // stops the flight within engine::kCancelCheckSteps
  std::string version;                        // of kept runs
  std::string git_commit;
};

/// Flies flight (case k, controller c). nullopt when `cancel` stopped it (nothing to record).
std::optional<FlownFlight> fly_flight(const SweepPlan& plan, std::int64_t k, int c,
                                      const FlyOptions& options = {});

/// A flight flown a few steps at a time: advance() until it says the flight is over, then land().
class FlightInFlight {
 public:
  /// Builds the flight (a bad case is over at once, as crashed).
  FlightInFlight(const SweepPlan& plan, std::int64_t k, int c, const FlyOptions& options);
  ~FlightInFlight();
  FlightInFlight(const FlightInFlight&) = delete;
  FlightInFlight& operator=(const FlightInFlight&) = delete;

  /// Flies up to `steps` control steps: true once the flight is over.
  bool advance(long long steps);
  bool over() const;
  /// The flight's record (and kept run): once, after advance() said it is over.
  FlownFlight land();

 private:
  struct State;
  std::unique_ptr<State> s_;
};

}  // namespace octosim::sweep
