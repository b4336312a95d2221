#include "sim/sensors.hpp"

#include <cmath>

namespace octosim::sim {

SensorModel::SensorModel(const SensorConfig& config, double dt_control, unsigned long long seed)
    : config_(config), rng_(seed) {
  const auto delay_steps = static_cast<std::size_t>(std::llround(config.delay / dt_control));
  ring_.assign(delay_steps + 1, RigidState::Zero());
  ideal_ = delay_steps == 0;
  for (int i = 0; i < kRigidBodyStates; ++i)
    ideal_ = ideal_ && config.noise_std[i] == 0.0 && config.bias[i] == 0.0;
}

RigidState SensorModel::measure(const RigidState& truth) {
  if (ideal_) return truth;
  RigidState m = truth;
  for (int i = 0; i < kRigidBodyStates; ++i) {
    m[i] += config_.bias[i];
    if (config_.noise_std[i] > 0.0) m[i] += config_.noise_std[i] * normal_(rng_);
  }
  ring_[head_] = m;
  head_ = (head_ + 1) % ring_.size();
  if (filled_ < ring_.size()) ++filled_;
  // Until the delay line has filled, the controller sees the oldest sample it has.
  const std::size_t oldest = filled_ < ring_.size() ? 0 : head_;
  return ring_[oldest];
}

}  // namespace octosim::sim
