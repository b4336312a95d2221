#include "engine/power_flow.hpp"

#include <algorithm>

#include "config/validate_power.hpp"
#include "sim/coaxial_split.hpp"
#include "sim/coaxial_x_effectiveness.hpp"

namespace octosim::engine {

namespace {
constexpr double kEnduranceStep = 0.1;       // [s]
constexpr double kEnduranceLimit = 86400.0;  // [s]: a day of hover is "endless"

// The plant's coaxial interference, when it is on: the power's induced-power factors follow it.
std::optional<sim::CoaxialPairParams> interference_of(const config::RunConfig& c) {
  if (!c.plant.air.coaxial.enabled) return std::nullopt;
  return c.plant.air.pair();
}
}  // namespace

PowerFlow::PowerFlow(const config::RunConfig& c)
    : config_(c),
      power_(config::rotor_power_params(c)),
      mixer_(sim::coaxial_x_effectiveness(c.plant.arm, c.plant.drag / c.plant.lift)),
      pair_(interference_of(c)),
      thrust_limit_(c.plant.thrust_max) {
  if (c.battery.enabled) {
    battery_.emplace(c.battery);
    draw_ = battery_->draw(0.0);
    min_voltage_ = draw_.voltage;
    thrust_limit_ = c.plant.thrust_max * battery_->thrust_scale(draw_.voltage);
  }
}

sim::Thrusts PowerFlow::split(const sim::Effectiveness& a, const sim::Thrusts& known_lambda,
                              const sim::Thrusts& allocated, double thrust_max) const {
  if (pair_) return sim::min_power_split_coaxial(a, known_lambda, allocated, *pair_, thrust_max).thrust;
  const sim::Effectiveness known = a * known_lambda.asDiagonal();
  return sim::min_power_split(known, allocated, sim::Thrusts::Ones(), thrust_max).thrust;
}

double PowerFlow::load(const sim::Thrusts& applied) {
  if (pair_) kappa_ = sim::coaxial_kappa(applied, *pair_);
  power_w_ = power_.total_electrical(applied, kappa_);
  if (battery_) {
    draw_ = battery_->draw(power_w_);
    min_voltage_ = std::min(min_voltage_, draw_.voltage);
    max_current_ = std::max(max_current_, draw_.current);
  }
  return power_w_;
}

void PowerFlow::discharge(double dt) {
  if (!battery_) return;
  battery_->discharge(draw_, dt);
  thrust_limit_ = config_.plant.thrust_max * battery_->thrust_scale(draw_.voltage);
}

int PowerFlow::write_columns(double* out) const {
  out[0] = power_w_;
  out[1] = draw_.current;
  out[2] = draw_.voltage;
  out[3] = battery_->energy_delivered();
  out[4] = battery_->soc();
  out[5] = thrust_limit_;
  return kBatteryColumns;
}

std::optional<HoverEndurance> PowerFlow::hover_endurance(double mass) const {
  if (!battery_) return std::nullopt;
  const double weight = mass * config_.plant.g;
  sim::Thrusts hover = sim::Thrusts::Constant(weight / sim::kRotors);
  // The rotors' commands: what the thrust limit bounds (with the interference, more than the thrust).
  sim::Thrusts command = pair_ ? sim::coaxial_commands(hover, *pair_) : hover;
  if (config_.power.split == sim::SplitMode::min_power) {
    if (pair_) {
      // Equal thrusts' commands, split; priced as load() prices them, at the thrusts they give.
      command = split(mixer_, sim::Thrusts::Ones(), command, config_.plant.thrust_max);
      hover = sim::coaxial_thrusts(command, *pair_);
    } else {
      hover = command = split(mixer_, sim::Thrusts::Ones(), hover, config_.plant.thrust_max);
    }
  }
  const sim::Thrusts kappa = pair_ ? sim::coaxial_kappa(hover, *pair_) : sim::Thrusts::Ones();
  HoverEndurance e;
  e.power = power_.total_electrical(hover, kappa);
  sim::Battery b(config_.battery);
  for (long long k = 0; k * kEnduranceStep < kEnduranceLimit; ++k) {
    const sim::BatteryDraw d = b.draw(e.power);
    // The hover ends when the thrust limit at the sagging voltage can no longer hold the weight
    // with the rotors' own thrusts (the most loaded rotor at its limit), or the pack is empty.
    if (d.limited || b.soc() <= 0.0 ||
        config_.plant.thrust_max * b.thrust_scale(d.voltage) < command.maxCoeff())
      break;
    b.discharge(d, kEnduranceStep);
    e.time = static_cast<double>(k + 1) * kEnduranceStep;
  }
  return e;
}

}  // namespace octosim::engine
