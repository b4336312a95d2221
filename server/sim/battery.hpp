#pragma once
/// A battery pack of series cells, each an open-circuit voltage behind an internal resistance
/// (docs/model.md "Power and the battery").
///
/// The cell's open-circuit voltage as a function of its state of charge s is the fit Chen and
/// Rincón-Mora published for a polymer lithium-ion cell (IEEE Trans. Energy Conversion 21(2),
/// 2006, its open-circuit fit): OCV(s) = −1.031 e^{−35 s} + 3.685 + 0.2156 s − 0.1178 s² + 0.3201 s³ [V]
/// (4.10 V full, 2.65 V empty). Its RC transients are left out: the resistance is the pack's
/// whole sag. A load of power P draws the current I that solves V = OCV − I R and I V = P:
///   I = (OCV − √(OCV² − 4 R P)) / (2R),
/// the smaller root (the other is the far side of the pack's maximum power OCV² / 4R, which a
/// larger load is clamped to). The charge falls by I dt: ds/dt = −I / (3600 C).
/// At s = 0 the charge is spent and the pack gives no voltage, so no power and no thrust.
///
/// The rotors' thrust limit follows the voltage: a rotor's top speed is proportional to the
/// voltage its ESC can apply (the motor's speed constant K_v, losses neglected) and its thrust to
/// the speed squared, so F_max(V) = thrust_max · (V / V_full)², with V_full the full pack's
/// open-circuit voltage, at which plant.thrust_max is taken to be rated.

namespace octosim::sim {

struct BatteryConfig {
  bool enabled = false;                 // off: an endless supply at no voltage (the paper's)
  int cells = 4;                        // in series (4S)
  double capacity = 5.0;                // [Ah]
  double cell_resistance = 0.005;       // [Ω] per cell: a healthy high-rate LiPo cell, 3-8 mΩ
  double initial_soc = 1.0;             // state of charge at t = 0
  bool allocator_knows_voltage = true;  // the allocator's thrust limit follows the measured voltage
};

/// OCV(s) of one cell [V], s clamped to [0, 1].
double cell_open_circuit_voltage(double soc);

struct BatteryDraw {
  double current = 0.0;  // [A]
  double voltage = 0.0;  // at the terminals [V]
  bool limited = false;  // the load asked more than the pack's maximum power OCV² / 4R
};

class Battery {
 public:
  explicit Battery(const BatteryConfig& c);

  /// The current and terminal voltage for an electrical load of `power` [W] now.
  BatteryDraw draw(double power) const;
  /// Draws `current` [A] for `dt` [s]: the charge falls, the energy delivered V I dt accrues.
  void discharge(const BatteryDraw& d, double dt);

  double soc() const { return soc_; }
  double open_circuit_voltage() const;                   // the pack's [V]
  double resistance() const { return resistance_; }      // the pack's [Ω]
  double full_voltage() const { return full_voltage_; }  // the pack's OCV at s = 1 [V]
  double energy_delivered() const { return energy_; }    // ∫ V I dt [J]
  /// (V / V_full)², at most 1: the share of plant.thrust_max a rotor can give at terminal voltage V.
  double thrust_scale(double voltage) const;

 private:
  BatteryConfig config_;
  double soc_;
  double resistance_;
  double full_voltage_;
  double energy_ = 0.0;
};

}  // namespace octosim::sim
