#pragma once
/// One flight: the plant, the allocator, the sensors, the controller and the metrics, stepped
/// at dt_control with the plant integrated at dt_plant under a zero-order hold (§8).
///
/// The step loop allocates nothing and takes no lock; live commands (setpoint, gust, fault,
/// mass) are applied between steps by the caller, at the next control step.

#include <memory>
#include <string>
#include <vector>

#include "config/run_config.hpp"
#include "control/controller.hpp"
#include "control/subsystem_internals.hpp"
#include "core/run_status.hpp"
#include "engine/navigation.hpp"
#include "engine/power_flow.hpp"
#include "engine/telemetry.hpp"
#include "estimation/fault_detector.hpp"
#include "sim/disturbances.hpp"
#include "sim/esc.hpp"
#include "sim/feasibility.hpp"
#include "sim/flight_verdict.hpp"
#include "sim/metrics.hpp"
#include "sim/octorotor_plant.hpp"
#include "sim/reference.hpp"
#include "sim/sensors.hpp"
#include "sim/thrust_allocator.hpp"

namespace octosim::engine {

/// How a flight ends by itself: running until then, completed, diverged or grounded (never another
/// status).
struct RunOutcome {
  RunStatus status = RunStatus::running;
  double t = 0.0;      // simulated time reached [s]
  std::string reason;  // why a run diverged or was grounded, with the verdict's cause
};

/// Something that happened in flight, with its simulation time.
struct FlightEvent {
  double t;
  std::string kind;  // "variation", "fault", "gust", "mass", "setpoint", "fault_detected", "fault_estimate",
                     // "infeasible", "battery"
  std::string detail;  // human-readable
};

class Simulation {
 public:
  explicit Simulation(const config::RunConfig& config);
  ~Simulation();

  /// Advances up to `max_steps` control steps; rows recorded every `record_every` steps go to
  /// `sink` (may be null). Returns the outcome so far.
  const RunOutcome& advance(long long max_steps, TelemetrySink* sink);

  bool finished() const { return outcome_.status != RunStatus::running; }
  const RunOutcome& outcome() const { return outcome_; }
  double time() const { return static_cast<double>(step_) * dt_control_; }
  /// Where the flight stopped: the plant step that diverged, else time(). Every output that
  /// reports a run's end (the CLI's t_end, the server's sim_time, the stream's end) reads this.
  double end_time() const { return finished() ? outcome_.t : time(); }
  long long step_index() const { return step_; }
  long long total_steps() const { return total_steps_; }
  bool has_estimates() const { return controller_->has_estimates(); }
  /// One subsystem's insides at the last control step advanced (step_index() − 1, at
  /// t = (step_index() − 1) · dt_control): false before the first step or when the controller
  /// has none. Reads only; the flight goes on bit for bit as if it had not been asked.
  bool internals(control::Axis axis, control::SubsystemInternals& out) const {
    return step_ > 0 && controller_->internals(axis, out);
  }
  double dt_control() const { return dt_control_; }
  /// The true plant state after the last step advanced (sim/state.hpp), for a caller stepping it.
  const sim::PlantState& plant_state() const { return state_; }
  /// The sensors and the estimator the controller flies on.
  const Navigation& navigation() const { return nav_; }
  /// The allocator, with what it knows of the rotors (faults, the air's prior).
  const sim::ThrustAllocator& allocator() const { return allocator_; }
  /// The fault detector (fdi.enabled), null otherwise.
  const estimation::FaultDetector* fault_detector() const { return fdi_ ? &*fdi_ : nullptr; }

  /// Metrics so far (the wall-time fields are the caller's to fill).
  sim::Metrics metrics() const;
  const std::vector<FlightEvent>& events() const { return events_; }

  // Live commands, applied from the next control step.
  void command_setpoint(const std::array<double, 4>& target, double blend);
  void command_gust(const std::array<double, 3>& accel, double duration);
  void command_fault(int rotor, double effectiveness, bool known_to_allocator);
  void command_mass(double scale);
  /// Records something the caller did (pause, resume, pace) at the current simulation time.
  void note_event(std::string kind, std::string detail);

 private:
  void apply_scheduled(double t);
  void record(double t, const sim::Thrusts& applied, const sim::Thrusts& commanded,
              const control::ControlOutput& out, const sim::ReferenceSample& ref, TelemetrySink* sink);
  bool check_divergence(double t);
  // The judge (sim/flight_verdict.hpp), with the plant's truth: simulation_verdict.cpp.
  void judge(double t, const sim::ReferenceSample& ref, const sim::AllocationResult& alloc);
  void judge_end();
  void detect_faults(double t, const sim::Thrusts& commanded);
  void note_fault(double t, double effectiveness);
  // The battery's events: the rotors' thrust limit can no longer hold the weight; the pack is empty.
  void check_battery(double t);

  config::RunConfig config_;
  sim::OctorotorPlant plant_;
  sim::ThrustAllocator allocator_;
  sim::Disturbances disturbances_;
  sim::Reference reference_;
  Navigation nav_;  // the sensors, and the estimator when one runs
  std::unique_ptr<control::Controller> controller_;
  sim::MetricsAccumulator metrics_acc_;

  sim::PlantParams params_;  // in force now
  sim::PlantState state_;
  sim::Thrusts lambda_ = sim::Thrusts::Ones();
  double dt_control_, dt_plant_;
  int substeps_;
  long long step_ = 0;
  long long total_steps_;
  sim::Esc esc_;  // plant.esc_rate_hz: holds the command between its ticks
  std::size_t next_variation_ = 0, next_fault_ = 0, next_gust_ = 0;
  std::vector<sim::Gust> scheduled_gusts_;  // the config's, by start time: each an event when it starts
  RunOutcome outcome_;
  std::vector<FlightEvent> events_;
  std::array<double, control::kAxes> last_ghat_{};
  TelemetryRow row_;
  // The detector's model of the coaxial air, when the allocator is told the interference; before
  // fdi_, which refers to it.
  std::unique_ptr<estimation::RotorAirModel> fdi_air_;
  std::optional<estimation::FaultDetector> fdi_;  // fdi.enabled
  sim::FdiMetrics fdi_metrics_;
  std::optional<double> first_fault_t_;  // when a rotor first lost effectiveness
  sim::WrenchCapacity capacity_;         // of the true plant: A, λ, thrust_max
  sim::FlightJudge judge_;
  bool judged_end_ = false;                             // the verdict is in outcome_.reason
  PowerFlow power_;                                     // the rotors' power, and the battery when one flies
  std::optional<HoverEndurance> hover_;                 // on a battery: its hover endurance (a metric)
  bool battery_short_ = false, battery_empty_ = false;  // the battery events, once each
};

}  // namespace octosim::engine
