#include "sim/battery.hpp"

#include <algorithm>
#include <cmath>

namespace octosim::sim {

double cell_open_circuit_voltage(double soc) {
  const double s = std::clamp(soc, 0.0, 1.0);
  return -1.031 * std::exp(-35.0 * s) + 3.685 + s * (0.2156 + s * (-0.1178 + s * 0.3201));
}

Battery::Battery(const BatteryConfig& c)
    : config_(c),
      soc_(c.initial_soc),
      resistance_(c.cells * c.cell_resistance),
      full_voltage_(c.cells * cell_open_circuit_voltage(1.0)) {}

double Battery::open_circuit_voltage() const {
  // A pack whose charge is spent gives nothing: past the curve's knee its voltage collapses and
  // the ESCs cut out. Without this an empty pack would go on delivering power from no charge.
  if (soc_ <= 0.0) return 0.0;
  return config_.cells * cell_open_circuit_voltage(soc_);
}

BatteryDraw Battery::draw(double power) const {
  const double ocv = open_circuit_voltage();
  BatteryDraw d;
  if (power <= 0.0) {
    d.voltage = ocv;
    return d;
  }
  const double disc = ocv * ocv - 4.0 * resistance_ * power;
  if (disc <= 0.0) {  // beyond the maximum power point: the pack gives what it can, OCV²/4R
    d.current = ocv / (2.0 * resistance_);
    d.limited = true;
  } else {
    // (OCV − √disc) / 2R loses digits when R P ≪ OCV²: the same root as 2P / (OCV + √disc).
    d.current = 2.0 * power / (ocv + std::sqrt(disc));
  }
  d.voltage = ocv - d.current * resistance_;
  return d;
}

void Battery::discharge(const BatteryDraw& d, double dt) {
  // The last step of a pack draws only the charge that is left [C], not a whole step's.
  const double charge = 3600.0 * config_.capacity, drawn = d.current * dt, left = soc_ * charge;
  if (drawn <= left) {
    soc_ = std::max(0.0, soc_ - drawn / charge);
    energy_ += d.voltage * d.current * dt;
  } else {
    soc_ = 0.0;
    energy_ += d.voltage * left;
  }
}

double Battery::thrust_scale(double voltage) const {
  const double r = std::clamp(voltage / full_voltage_, 0.0, 1.0);
  return r * r;
}

}  // namespace octosim::sim
