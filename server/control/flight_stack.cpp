#include "control/flight_stack.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace octosim::control {

namespace {

double sample_rate(double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) throw std::invalid_argument("FlightStack: dt must be positive");
  return 1.0 / dt;
}

/// The low-pass of one config field, its error naming that field.
Biquad field_lowpass(const char* field, double cutoff, double fs) {
  try {
    return Biquad::lowpass(cutoff, fs);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("controller.stack.") + field + ": " + e.what());
  }
}

/// A filter whose frequency is 0 is off: it adds no stage, so it costs nothing and changes no bit.
void add_lowpass(std::array<Biquad, 4>& stages, int& n, const char* field, double cutoff, double fs) {
  if (cutoff != 0.0) stages[n++] = field_lowpass(field, cutoff, fs);
}

}  // namespace

void FlightStack::Chain::reset(double x) {
  for (int i = 0; i < n; ++i) stages[i].reset(x);
}

double FlightStack::Chain::apply(double x) {
  for (int i = 0; i < n; ++i) x = stages[i].apply(x);
  return x;
}

FlightStack::FlightStack(std::unique_ptr<Controller> law, const FlightStackConfig& c, double dt_control,
                         const Prior& prior)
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
  if (c.disturbance_cutoff != 0.0) {
    dist_filter_.fill(field_lowpass("disturbance_cutoff", c.disturbance_cutoff, fs));
    observer_ = true;
    dt_ = dt_control;
    mass_ = prior.mass;
    g_ = prior.g;
    limit_ = c.disturbance_limit;
  }
}

void FlightStack::adapt(const AllocationFeedback& feedback) {
  last_thrust_ = feedback.achieved[0];
  have_thrust_ = true;
  law_->adapt(feedback);
}

// The acceleration the measured velocities show over the last step, less what the thrust explains
// at the attitude of that step. Horizontally the thrust's own size is taken from the same
// measurement (the specific force along the body's z axis), so the estimate is the specific force
// across that axis (wind, drag) and owes nothing to the prior mass: an estimate scaled by a wrong
// mass would feed the law's own tilt back through the attitude loop's lag. Vertically the achieved
// thrust over the prior mass: what it does not explain includes a mass the prior does not know.
void FlightStack::observe(const Measurement& m) {
  if (have_last_ && have_thrust_) {
    const double ph = last_.pos(Axis::phi), th = last_.pos(Axis::theta), ps = last_.pos(Axis::psi);
    const double cf = std::cos(ph), sf = std::sin(ph), ct = std::cos(th), st = std::sin(th);
    const double cp = std::cos(ps), sp = std::sin(ps);
    const std::array<double, 3> b3 = {cf * st * cp + sf * sp, cf * st * sp - sf * cp, cf * ct};
    std::array<double, 3> f{};  // specific force [m/s²], inertial, z up
    for (int i = 0; i < 3; ++i) f[i] = (m.v[2 * i + 1] - last_.v[2 * i + 1]) / dt_;
    f[2] += g_;
    const double along = f[0] * b3[0] + f[1] * b3[1] + f[2] * b3[2];
    const std::array<double, 3> unexplained = {f[0] - along * b3[0], f[1] - along * b3[1],
                                               f[2] - last_thrust_ / mass_ * cf * ct};
    for (int i = 0; i < 3; ++i) dist_[i] = std::clamp(dist_filter_[i].apply(unexplained[i]), -limit_, limit_);
  }
  last_ = m;
  have_last_ = true;
}

ControlOutput FlightStack::compute(double t, const Measurement& m, const Reference& r) {
  filtered_ = m;
  if (!started_) {  // start every filter where the vehicle is, not at a jump from rest
    for (std::size_t i = 0; i < kAxes; ++i) chains_[i].reset(m.v[2 * i + 1]);
    started_ = true;
  }
  for (std::size_t i = 0; i < kAxes; ++i) filtered_.v[2 * i + 1] = chains_[i].apply(m.v[2 * i + 1]);
  if (!observer_) return law_->compute(t, filtered_, r);
  observe(m);
  Reference fed = r;  // the law is asked for the reference's acceleration less the disturbance
  fed.x.acc -= dist_[0];
  fed.y.acc -= dist_[1];
  fed.z.acc -= dist_[2];
  return law_->compute(t, filtered_, fed);
}

std::unique_ptr<Controller> with_flight_stack(std::unique_ptr<Controller> law,
                                              const FlightStackConfig& config, double dt_control,
                                              const Prior& prior) {
  if (!config.enabled) return law;
  return std::make_unique<FlightStack>(std::move(law), config, dt_control, prior);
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
