#pragma once
/// Run metrics accumulated over every control step (docs/model.md §10).

#include <array>
#include <limits>
#include <optional>

#include "sim/flight_verdict.hpp"
#include "sim/reference.hpp"
#include "sim/state.hpp"

namespace octosim::sim {

/// Tracked channels of the metrics: x, y, z, ψ against the reference, φ, θ against φ_d, θ_d.
enum MetricAxis : int { kMx = 0, kMy, kMz, kMpsi, kMphi, kMtheta, kMetricAxes };
inline constexpr const char* kMetricAxisNames[kMetricAxes] = {"x", "y", "z", "psi", "phi", "theta"};

/// How well the estimator (estimator.type = ekf) knew the state it flew on: errors of the
/// estimate against the truth, and its consistency. NEES ε = δxᵀ P⁻¹ δx of the 15 inertial error
/// states (position, velocity, attitude, gyroscope and accelerometer biases), sampled once a
/// second (t = 1, 2, ... s: the 1 kHz errors are far from independent). A consistent filter has
/// ε ~ χ²(15): `nees_mean` should lie in `nees_mean_bounds` (the 95 % interval of χ²(15 N) / N
/// for N samples), and about 95 % of the samples in the per-sample interval [6.26, 27.49].
struct EstimationMetrics {
  std::array<double, 3> position_rmse{};  // x, y, z [m]
  double position_rmse_3d = 0.0;          // √(mean |δp|²) [m]
  double position_max_error = 0.0;        // max |δp| [m]
  double velocity_rmse_3d = 0.0;          // [m/s]
  double attitude_rmse = 0.0;             // √(mean angle(q̂⁻¹ q)²) [rad]
  double attitude_max_error = 0.0;        // [rad]
  double nees_mean = 0.0;
  std::array<double, 2> nees_mean_bounds{};
  double nees_in_bounds = 0.0;  // fraction of the samples within the χ²(15) 95 % interval
  long long nees_samples = 0;
};

/// What fault detection (fdi.enabled) found: its first isolation of a rotor that was faulty then,
/// how long after the first rotor fault it came, the detector's last λ̂ of that rotor, how many
/// isolations it made and how many of them named a rotor that was healthy then (false alarms).
struct FdiMetrics {
  std::optional<int> detected_rotor;      // 1-based
  std::optional<double> detected_at;      // [s]
  std::optional<double> detection_delay;  // [s] from the first fault; null without one
  std::optional<double> lambda_hat;       // the final estimate of detected_rotor's effectiveness
  int detections = 0;                     // isolations (refinements not counted)
  int false_alarms = 0;
};

/// A run on a battery (battery.enabled): what it drew, and how long a hover of the vehicle lasts
/// on it (docs/model.md "Power and the battery").
struct BatteryMetrics {
  double hover_power = 0.0;       // electrical power of a steady hover at plant.mass [W]
  double hover_endurance = 0.0;   // how long that hover lasts from battery.initial_soc [s]
  double soc_end = 0.0;           // state of charge at the end of the run
  double energy_delivered = 0.0;  // ∫ V I dt the pack delivered [J]
  double min_voltage = 0.0;       // lowest terminal voltage [V]
  double max_current = 0.0;       // highest current [A]
};

/// The windows that leave the take-off transient out of some figures.
inline constexpr double kMaxErrorFrom = 5.0;      // [s]: max_abs_error over t >= 5 s
inline constexpr double kThrustWindowFrom = 1.0;  // [s]: min/max thrust over t >= 1 s
/// A figure whose window the run ended before (NaN: null in JSON, "-" in tables, and never a
/// pass of a threshold).
inline constexpr double kNotMeasured = std::numeric_limits<double>::quiet_NaN();

struct Metrics {
  std::array<double, kMetricAxes> rmse{}, iae{}, ise{}, itae{}, max_abs_error{};
  std::array<std::optional<double>, kMetricAxes> settling_time{}, overshoot{};
  double max_tilt = 0.0;
  double min_thrust = 0.0, max_thrust = 0.0;  // over t >= 1 s
  double chattering = 0.0;                    // mean |F_j(k) − F_j(k−1)| [N], applied F
  // Where the chattering starts and what reaches the air: of the allocator's commanded thrusts
  // and of the applied ones (the same value as `chattering`, named for the pair).
  double chattering_commanded = 0.0;            // mean |F_c,j(k) − F_c,j(k−1)| [N]
  double chattering_applied = 0.0;              // mean |F_j(k) − F_j(k−1)| [N]
  double thrust_mean = 0.0;                     // mean over steps of Σ F_j, applied [N] (hovering: m g)
  double thrust_rms_from_hover = 0.0;           // √(mean over steps and rotors of (F_j − m g / 8)²) [N]
  double saturation_fraction = 0.0;             // fraction of steps with a rotor at a limit
  double effort = 0.0;                          // ∫ΣF² dt [N² s]
  double energy = 0.0;                          // ∫ Σ_j P_j dt [J], P_j the electrical power of rotor j
  std::array<std::optional<double>, 6> ghat{};  // final ĝ per subsystem (x, y, z, φ, θ, ψ)
  std::optional<EstimationMetrics> estimation;  // runs with an estimator only
  std::optional<FdiMetrics> fdi;                // runs with fdi.enabled only
  std::optional<BatteryMetrics> battery;        // runs with battery.enabled only
  std::optional<VerdictMetrics> verdict;        // the judge's (sim/flight_verdict.hpp), every flight
  long long steps = 0;
  // The timing figures, filled by whoever flew the run (engine/), each under one name in every
  // output. A paced or paused run spends most of its wall time waiting: the wall clock and the
  // stepping time differ, and both are worth knowing.
  double wall_time_s = 0.0;      // wall clock [s] from the flight's start to its end, waits included
  double compute_time_s = 0.0;   // wall clock [s] spent stepping it (≤ wall_time_s)
  double cpu_time_s = 0.0;       // CPU time [s] the thread(s) stepping it consumed meanwhile
  double realtime_factor = 0.0;  // simulated time ÷ wall_time_s (about the pace of a paced run)
};

/// Everything one control step contributes.
struct StepSample {
  double t;
  std::array<double, kMetricAxes> measured;  // x, y, z, ψ, φ, θ
  std::array<double, kMetricAxes> desired;   // x_d, y_d, z_d, ψ_d, φ_d, θ_d
  double cos_tilt;        // cos φ cos θ: the tilt is its arccosine (taken once, for the largest)
  const Thrusts* thrust;  // applied
  bool saturated;
  const Thrusts* commanded = nullptr;  // the allocator's; null: the applied
  double hover_thrust = 0.0;           // m g / 8 of the mass in force [N]
  double power = 0.0;                  // Σ_j electrical power of the applied thrusts [W]
};

class MetricsAccumulator {
 public:
  /// `steps` per channel, for the settling time and overshoot (x, y, z, ψ).
  MetricsAccumulator(double dt_control, const std::array<std::optional<StepInfo>, kRefAxes>& steps);
  void add(const StepSample& s);
  Metrics finish() const;

 private:
  double dt_;
  std::array<std::optional<StepInfo>, kRefAxes> steps_;
  std::array<double, kMetricAxes> sum_sq_{}, sum_abs_{}, sum_t_abs_{}, max_abs_{};
  std::array<double, kRefAxes> last_outside_{};  // last time outside the 2 % band after the step
  std::array<double, kRefAxes> peak_{};          // largest excursion past the final value
  std::array<bool, kRefAxes> reached_{}, inside_{};
  double min_cos_tilt_ = 1.0, min_thrust_ = 0.0, max_thrust_ = 0.0;
  bool have_thrust_window_ = false, have_error_window_ = false;
  double chatter_sum_ = 0.0, chatter_cmd_sum_ = 0.0;
  long long chatter_n_ = 0;
  double thrust_sum_ = 0.0, hover_dev_sq_ = 0.0;
  long long saturated_steps_ = 0;
  double effort_ = 0.0, energy_ = 0.0;
  Thrusts prev_ = Thrusts::Zero(), prev_cmd_ = Thrusts::Zero();
  long long steps_n_ = 0;
};

}  // namespace octosim::sim
