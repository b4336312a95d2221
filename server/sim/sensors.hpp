#pragma once
/// What the controller measures: the true state, or with seeded Gaussian noise, a bias and a
/// delay (docs/model.md §3 `sensors`). Telemetry always keeps the true state.

#include <array>
#include <random>
#include <vector>

#include "sim/sensors/suite_config.hpp"
#include "sim/state.hpp"

namespace octosim::sim {

struct SensorConfig {
  std::array<double, kRigidBodyStates> noise_std{};  // per state, same units as the state
  std::array<double, kRigidBodyStates> bias{};
  double delay = 0.0;  // [s], rounded to whole control steps
  // The realistic suites (sim/sensors/suite_config.hpp); the fields above are the ideal model's.
  SensorSuiteModel model = SensorSuiteModel::ideal;
  GnssGrade gnss_grade = GnssGrade::rtk;
  ImuConfig imu;
  GnssConfig gnss;
  MocapConfig mocap;
  BaroConfig baro;
  MagConfig mag;
};

class SensorModel {
 public:
  SensorModel(const SensorConfig& config, double dt_control, unsigned long long seed);
  /// The measurement the controller sees at this control step. Does not allocate.
  RigidState measure(const RigidState& truth);
  bool ideal() const { return ideal_; }

 private:
  SensorConfig config_;
  bool ideal_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::vector<RigidState> ring_;  // sized once, delay + 1 entries
  std::size_t head_ = 0;
  std::size_t filled_ = 0;
};

}  // namespace octosim::sim
