#pragma once
/// The estimator block of a run (`estimator`): which state estimator the controller flies on,
/// and its defaults, in one place.

namespace octosim::estimation {

/// `none`: the controller sees the sensors' state directly (the `ideal` sensors, as the paper);
/// `ekf`: the error-state EKF of estimation/error_state_kf.hpp on the imu_* sensor suites.
enum class EstimatorType { none, ekf };

struct EstimatorConfig {
  EstimatorType type = EstimatorType::none;
};

}  // namespace octosim::estimation
