#pragma once
/// What the controller flies on, one control step at a time: with `sensors.model = ideal` and
/// `estimator.type = none`, the ideal sensors' state (sim::SensorModel, exactly as before); with an
/// imu_* sensor suite and `ekf`, the error-state EKF's estimate from the sensors' readings
/// (estimation/error_state_kf.hpp). The controller never sees the true state then.
///
/// The EKF starts at step 0 from the readings alone, as a flight controller does on the pad: the
/// roll and pitch that level the accelerometer's specific force, the magnetometer's heading, the
/// position fix taken at rest before take-off (its latency does not matter at rest), velocity 0.
/// Its initial covariance is what those measurements leave: σ² of the fix, (σ_b² + σ_n²)/g² of the
/// tilt with its correlation to the accelerometer bias (levelling takes the bias for tilt), the
/// heading's σ², and the turn-on σ² of the biases.
///
/// Later, fault detection reads the filter's bias-corrected accelerations from filter() and the
/// allocator's effectiveness matrix from the simulation.

#include <memory>
#include <optional>

#include "config/run_config.hpp"
#include "control/controller.hpp"
#include "estimation/error_state_kf.hpp"
#include "estimation/output_predictor.hpp"
#include "sim/metrics.hpp"
#include "sim/sensors.hpp"
#include "sim/sensors/sensor_suite.hpp"

namespace octosim::engine {

class Navigation {
 public:
  explicit Navigation(const config::RunConfig& config);

  /// The controller's view of control step `step` (called once per step, in order) from the
  /// plant's true rigid state. Does not allocate.
  void measure(long long step, const sim::RigidState& truth, control::Measurement& out);

  /// True when an estimator runs (the rows then carry the navigation columns).
  bool estimating() const { return static_cast<bool>(kf_); }
  /// Writes the navigation columns of this step (engine/telemetry.hpp) at `v`; returns how many.
  int write_columns(double* v) const;
  /// The estimation metrics so far (runs with an estimator only).
  std::optional<sim::EstimationMetrics> metrics() const;
  /// The filter, for what reads its accelerations (null without an estimator).
  const estimation::ErrorStateKf* filter() const { return kf_.get(); }

 private:
  void initialize(const sim::SensorReadings& r);
  void accumulate(long long step, const sim::RigidState& truth);

  double dt_;
  sim::SensorModel ideal_;
  std::optional<sim::SensorSuite> suite_;
  std::unique_ptr<estimation::ErrorStateKf> kf_;
  std::optional<estimation::OutputPredictor> output_;  // when any of its τ is not 0
  sim::SensorConfig sensors_;
  double g_;
  // The measurement noise the filter assumes (the suite's, bounded below).
  sim::Vec3 position_std_ = sim::Vec3::Zero();
  double velocity_std_ = 0.0, baro_std_ = 0.0, heading_std_ = 0.0;
  sim::RigidState last_out_ = sim::RigidState::Zero();
  double last_nees_ = 0.0;
  // Accumulators of the estimation metrics.
  std::array<double, 3> sum_sq_p_{};
  double sum_sq_v_ = 0.0, sum_sq_att_ = 0.0, max_p_ = 0.0, max_att_ = 0.0;
  long long n_ = 0;
  long long nees_every_ = 1;
  double nees_sum_ = 0.0;
  long long nees_n_ = 0, nees_inside_ = 0;
};

/// The 95 % quantiles of χ²(k) (Wilson-Hilferty: within 0.3 % of the exact ones for k ≥ 15).
std::array<double, 2> chi_square_95(double k);

}  // namespace octosim::engine
