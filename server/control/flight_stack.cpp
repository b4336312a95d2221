#include "control/flight_stack.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace octosim::control {

namespace {

double sample_rate(double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) throw std::invalid_argument("FlightStack: dt must be positive");
  return 1.0 / dt;
}

/// A filter whose frequency is 0 is off: it adds no stage, so it costs nothing and changes no bit.
void add_lowpass(std::array<Biquad, 4>& stages, int& n, const char* field, double cutoff, double fs) {
  if (cutoff == 0.0) return;
  try {
    stages[n++] = Biquad::lowpass(cutoff, fs);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("controller.stack.") + field + ": " + e.what());
  }
}

}  // namespace

void FlightStack::Chain::reset(double x) {
  for (int i = 0; i < n; ++i) stages[i].reset(x);
}

double FlightStack::Chain::apply(double x) {
  for (int i = 0; i < n; ++i) x = stages[i].apply(x);
  return x;
}

FlightStack::FlightStack(std::unique_ptr<Controller> law, const FlightStackConfig& c, double dt_control)
    : law_(std::move(law)) {
  if (!law_) throw std::invalid_argument("FlightStack: needs a law to wrap");
  const double fs = sample_rate(dt_control);
  Chain gyro, velocity;
  if (c.gyro_notch_freq != 0.0) {
    try {
      gyro.stages[gyro.n++] = Biquad::notch(c.gyro_notch_freq, c.gyro_notch_bandwidth, fs);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("controller.stack.gyro_notch_freq: ") + e.what());
    }
  }
  add_lowpass(gyro.stages, gyro.n, "gyro_cutoff", c.gyro_cutoff, fs);
  add_lowpass(gyro.stages, gyro.n, "dterm_cutoff", c.dterm_cutoff, fs);
  Chain yaw = gyro;
  add_lowpass(yaw.stages, yaw.n, "yaw_cutoff", c.yaw_cutoff, fs);
  add_lowpass(velocity.stages, velocity.n, "velocity_cutoff", c.velocity_cutoff, fs);
  for (Axis a : {Axis::x, Axis::y, Axis::z}) chains_[idx(a)] = velocity;
  for (Axis a : {Axis::phi, Axis::theta}) chains_[idx(a)] = gyro;
  chains_[idx(Axis::psi)] = yaw;
}

ControlOutput FlightStack::compute(double t, const Measurement& m, const Reference& r) {
  filtered_ = m;
  if (!started_) {  // start every filter where the vehicle is, not at a jump from rest
    for (std::size_t i = 0; i < kAxes; ++i) chains_[i].reset(m.v[2 * i + 1]);
    started_ = true;
  }
  for (std::size_t i = 0; i < kAxes; ++i) filtered_.v[2 * i + 1] = chains_[i].apply(m.v[2 * i + 1]);
  return law_->compute(t, filtered_, r);
}

std::unique_ptr<Controller> with_flight_stack(std::unique_ptr<Controller> law,
                                              const FlightStackConfig& config, double dt_control) {
  if (!config.enabled) return law;
  return std::make_unique<FlightStack>(std::move(law), config, dt_control);
}

ControllerConfig with_boundary_layer(const ControllerConfig& config) {
  if (!config.stack.enabled) return config;
  ControllerConfig out = config;
  for (std::size_t i = 0; i < kAxes; ++i) {
    const double k = config.stack.boundary_scale[i];
    if (!(k > 0.0) || !std::isfinite(k))
      throw std::invalid_argument(std::string("controller.stack.boundary_scale[") + kAxisNames[i] +
                                  "]: must be positive and finite");
    out.adaptive.axes[i].beta *= k;
    out.smc.axes[i].beta *= k;
  }
  out.smc.switching = Switching::sat;
  return out;
}

}  // namespace octosim::control
