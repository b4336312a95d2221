#pragma once
/// A flight's power: what the rotors' thrusts cost (sim/rotor_power.hpp) and, with
/// battery.enabled, the battery that pays it (sim/battery.hpp), stepped once per control step.
///
/// Every run computes the power, for the energy metric; only a run on a battery has a voltage,
/// a thrust limit that follows it, a state of charge and the battery telemetry columns.

#include <optional>

#include "config/run_config.hpp"
#include "engine/telemetry.hpp"
#include "sim/battery.hpp"
#include "sim/coaxial_pair.hpp"
#include "sim/coaxial_x_effectiveness.hpp"
#include "sim/rotor_power.hpp"
#include "sim/state.hpp"

namespace octosim::engine {

/// A steady hover's figures on the run's battery (docs/model.md "Power and the battery").
struct HoverEndurance {
  double power = 0.0;  // electrical power of the hover [W]
  double time = 0.0;   // how long it lasts [s]
};

class PowerFlow {
 public:
  explicit PowerFlow(const config::RunConfig& c);

  bool on_battery() const { return battery_.has_value(); }
  /// The rotors' thrust limit in force [N]: plant.thrust_max, or on a battery its share at the
  /// last terminal voltage (at t = 0: the open-circuit voltage).
  double thrust_limit() const { return thrust_limit_; }
  /// The induced-power factors κ_j of the rotors at the last load() (1: isolated rotors).
  const sim::Thrusts& kappa() const { return kappa_; }
  /// The coaxial pairs' interference model the power follows, null when it is off.
  const sim::CoaxialPairParams* interference() const { return pair_ ? &*pair_ : nullptr; }
  /// The least-power split of the commands `allocated` (power.split = min_power) within
  /// [0, thrust_max]: `a` the mixer of (49) before any known effectiveness, `known_lambda` the
  /// faults the allocator knows of (sim/coaxial_split.hpp; with the coaxial interference on, in
  /// command space, the wrench the plant produces held).
  sim::Thrusts split(const sim::Effectiveness& a, const sim::Thrusts& known_lambda,
                     const sim::Thrusts& allocated, double thrust_max) const;
  const sim::RotorPower& rotor_power() const { return power_; }

  /// The electrical power [W] of the applied thrusts at this step, and on a battery the current
  /// and terminal voltage it draws now (the state of charge is not yet touched).
  double load(const sim::Thrusts& applied);
  /// On a battery: draws the last load() for dt [s] and moves the thrust limit to its terminal
  /// voltage (what the next step's rotors can give).
  void discharge(double dt);

  /// The last step's power [W] and, on a battery, its draw and the state after it.
  double power() const { return power_w_; }
  const sim::BatteryDraw& draw() const { return draw_; }
  const sim::Battery* battery() const { return battery_ ? &*battery_ : nullptr; }
  /// Writes the kBatteryColumns of a battery run's row after load(), before discharge(): P, I, V
  /// now, the energy delivered and the state of charge up to now, the thrust limit in force now.
  int write_columns(double* out) const;

  double min_voltage() const { return min_voltage_; }
  double max_current() const { return max_current_; }

  /// How long a hover of a vehicle of `mass` [kg] lasts on a fresh copy of the run's battery from
  /// battery.initial_soc: equal thrusts m g / 8 (or the min_power split of them), until the
  /// rotors' thrust limit at the sagging voltage can no longer hold m g or the pack is empty.
  /// Null without a battery.
  std::optional<HoverEndurance> hover_endurance(double mass) const;

 private:
  config::RunConfig config_;
  sim::RotorPower power_;
  sim::Effectiveness mixer_;  // A of (49), for the hover's split
  std::optional<sim::Battery> battery_;
  std::optional<sim::CoaxialPairParams> pair_;
  sim::Thrusts kappa_ = sim::Thrusts::Ones();
  double thrust_limit_;
  double power_w_ = 0.0;
  sim::BatteryDraw draw_;
  double min_voltage_ = 0.0, max_current_ = 0.0;
};

}  // namespace octosim::engine
