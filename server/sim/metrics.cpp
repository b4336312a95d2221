#include "sim/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace octosim::sim {

namespace {
constexpr double kSettlingBand = 0.02;

double wrap(double a) {
  constexpr double kPi = std::numbers::pi;
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}
}  // namespace

MetricsAccumulator::MetricsAccumulator(double dt_control,
                                       const std::array<std::optional<StepInfo>, kRefAxes>& steps)
    : dt_(dt_control), steps_(steps) {
  for (int i = 0; i < kRefAxes; ++i) last_outside_[i] = steps_[i] ? steps_[i]->t_start : 0.0;
}

void MetricsAccumulator::add(const StepSample& s) {
  if (s.t >= kMaxErrorFrom) have_error_window_ = true;
  for (int i = 0; i < kMetricAxes; ++i) {
    double e = s.measured[i] - s.desired[i];
    if (i == kMpsi) e = wrap(e);
    const double ae = std::abs(e);
    sum_sq_[i] += e * e;
    sum_abs_[i] += ae * dt_;
    sum_t_abs_[i] += s.t * ae * dt_;
    if (s.t >= kMaxErrorFrom) max_abs_[i] = std::max(max_abs_[i], ae);
  }
  for (int i = 0; i < kRefAxes; ++i) {
    if (!steps_[i] || s.t < steps_[i]->t_start) continue;
    const StepInfo& st = *steps_[i];
    const double size = st.to - st.from;
    double e = s.measured[i] - st.to;
    if (i == kRefPsi) e = wrap(e);
    reached_[i] = true;
    inside_[i] = std::abs(e) <= kSettlingBand * std::abs(size);
    if (!inside_[i]) last_outside_[i] = s.t;
    peak_[i] = std::max(peak_[i], e * (size > 0 ? 1.0 : -1.0));
  }
  min_cos_tilt_ = std::min(min_cos_tilt_, s.cos_tilt);  // arccos falls: the largest tilt
  const Thrusts& f = *s.thrust;
  if (s.t >= kThrustWindowFrom) {
    if (!have_thrust_window_) {
      min_thrust_ = f.minCoeff();
      max_thrust_ = f.maxCoeff();
      have_thrust_window_ = true;
    } else {
      min_thrust_ = std::min(min_thrust_, f.minCoeff());
      max_thrust_ = std::max(max_thrust_, f.maxCoeff());
    }
  }
  const Thrusts& fc = s.commanded ? *s.commanded : f;
  if (steps_n_ > 0) {
    chatter_sum_ += (f - prev_).cwiseAbs().sum();
    chatter_cmd_sum_ += (fc - prev_cmd_).cwiseAbs().sum();
    chatter_n_ += kRotors;
  }
  prev_ = f;
  prev_cmd_ = fc;
  thrust_sum_ += f.sum();
  hover_dev_sq_ += (f.array() - s.hover_thrust).square().sum();
  if (s.saturated) ++saturated_steps_;
  effort_ += f.squaredNorm() * dt_;
  energy_ += s.power * dt_;
  ++steps_n_;
}

Metrics MetricsAccumulator::finish() const {
  Metrics m;
  const double n = std::max<long long>(steps_n_, 1);
  for (int i = 0; i < kMetricAxes; ++i) {
    m.rmse[i] = std::sqrt(sum_sq_[i] / n);
    m.iae[i] = sum_abs_[i];
    m.ise[i] = sum_sq_[i] * dt_;
    m.itae[i] = sum_t_abs_[i];
    m.max_abs_error[i] = have_error_window_ ? max_abs_[i] : kNotMeasured;
  }
  for (int i = 0; i < kRefAxes; ++i) {
    if (!steps_[i] || !reached_[i]) continue;
    const StepInfo& st = *steps_[i];
    const int mi = i;  // x, y, z, ψ share indices with MetricAxis
    // Still outside the band at the end: the run never settled, so there is no settling time.
    if (inside_[i]) m.settling_time[mi] = last_outside_[i] - st.t_start;
    m.overshoot[mi] = std::max(0.0, peak_[i]) / std::abs(st.to - st.from);
  }
  m.max_tilt = std::acos(std::clamp(min_cos_tilt_, -1.0, 1.0));
  m.min_thrust = have_thrust_window_ ? min_thrust_ : kNotMeasured;
  m.max_thrust = have_thrust_window_ ? max_thrust_ : kNotMeasured;
  m.chattering = chatter_n_ > 0 ? chatter_sum_ / static_cast<double>(chatter_n_) : 0.0;
  m.chattering_applied = m.chattering;
  m.chattering_commanded = chatter_n_ > 0 ? chatter_cmd_sum_ / static_cast<double>(chatter_n_) : 0.0;
  m.thrust_mean = thrust_sum_ / n;
  m.thrust_rms_from_hover = std::sqrt(hover_dev_sq_ / (n * kRotors));
  m.saturation_fraction = static_cast<double>(saturated_steps_) / n;
  m.effort = effort_;
  m.energy = energy_;
  m.steps = steps_n_;
  return m;
}

}  // namespace octosim::sim
