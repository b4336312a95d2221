#pragma once
/// A subsystem's insides at one control step of a flight (issue 14): the snapshot of
/// control/subsystem_internals.hpp with the step it was taken at, and a finished run's
/// snapshot at any step by flying its config again (runs are deterministic).

#include <optional>
#include <string>
#include <string_view>

#include "config/run_config.hpp"
#include "control/controller.hpp"
#include "control/subsystem_internals.hpp"
#include "engine/simulation.hpp"
#include "engine/telemetry.hpp"

namespace octosim::engine {

/// One snapshot with where it was taken. Fixed size: no allocation to take or to copy.
struct InternalsSnapshot {
  control::ControllerType controller = control::ControllerType::it2_adaptive;
  long long step = 0;  ///< control-step index
  double t = 0.0;      ///< step · dt_control, the t of that step's telemetry row
  control::SubsystemInternals in{};
};

/// The axis of its name ("x", "y", "z", "phi", "theta", "psi").
std::optional<control::Axis> axis_from_name(std::string_view name);

/// Takes the snapshot of the last step `sim` advanced: false before the first step or when its
/// controller has none.
bool take_internals(const Simulation& sim, control::ControllerType controller, control::Axis axis,
                    InternalsSnapshot& out);

/// The control step whose t is nearest `t` (t = step · dt_control).
long long step_at(const config::RunConfig& config, double t);

/// A re-flight of `config` up to and including control step `step`.
struct Reflight {
  bool reached = false;             ///< the flight got to `step` (else it ended before: `outcome`)
  RunOutcome outcome;               ///< how the flight stands after it
  InternalsSnapshot snapshot;       ///< when reached and the controller has internals
  bool has_snapshot = false;        ///< the controller shows internals
  std::optional<TelemetryRow> row;  ///< the last row recorded at or before `step`
};
Reflight fly_to_step(const config::RunConfig& config, long long step, control::Axis axis);

/// A re-flight that goes on: fly_to() one step, then a later one (or the same one, for another
/// axis) without flying from the start again, as a replay moving forward asks.
class ReflightCursor {
 public:
  explicit ReflightCursor(const config::RunConfig& config);
  /// The last step flown, −1 before any.
  long long last_step() const { return sim_.step_index() - 1; }
  /// Flies on to `step` and takes its snapshot. @throws std::logic_error if step < last_step().
  Reflight fly_to(long long step, control::Axis axis);

 private:
  struct LastRow final : TelemetrySink {
    std::optional<TelemetryRow> kept;
    void row(const TelemetryRow& r) override { kept = r; }
  };
  control::ControllerType controller_;
  Simulation sim_;
  LastRow rows_;
};

}  // namespace octosim::engine
