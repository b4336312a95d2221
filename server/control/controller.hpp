#pragma once
/// The interface every flight controller implements, and the values it exchanges.
///
/// A controller sees only what a real flight controller has: the measured state, the
/// references and its own priors (ControllerConfig::prior). It never sees the plant's true
/// parameters or the disturbances; this library does not link the plant (octosim_sim).
/// Allocation of u3..u6 onto the eight rotors and the plant stay outside it.

#include <array>
#include <cstddef>

namespace octosim::control {

/// The six subsystems of (47), in the order used by every per-axis array.
enum class Axis : std::size_t { x = 0, y = 1, z = 2, phi = 3, theta = 4, psi = 5 };
inline constexpr std::size_t kAxes = 6;
inline constexpr std::array<const char*, kAxes> kAxisNames = {"x", "y", "z", "phi", "theta", "psi"};
constexpr std::size_t idx(Axis a) {
  return static_cast<std::size_t>(a);
}

/// The measured state, in the order of docs/model.md §1:
/// x, dx, y, dy, z, dz, phi, dphi, theta, dtheta, psi, dpsi. (SI units, rad.)
struct Measurement {
  std::array<double, 12> v{};
  double pos(Axis a) const { return v[2 * idx(a)]; }
  double rate(Axis a) const { return v[2 * idx(a) + 1]; }
};

/// One reference channel at time t: value, first and second derivative.
struct AxisReference {
  double pos = 0.0;
  double vel = 0.0;
  double acc = 0.0;
};

/// The references of x, y, z, psi at time t.
struct Reference {
  AxisReference x, y, z, psi;
};

/// What a controller commands at one control step.
struct ControlOutput {
  /// u1, u2 (after the tilt limit) and u3..u6 (the allocator's input), as in (47)-(49).
  std::array<double, 6> u{};
  double phi_d = 0.0;    ///< desired roll after the command filter [rad]
  double theta_d = 0.0;  ///< desired pitch after the command filter [rad]
  /// Sliding surfaces and adaptive estimates per axis, for controllers that have them.
  std::array<double, kAxes> s{};
  std::array<double, kAxes> f_hat{};
  std::array<double, kAxes> g_hat{};
  /// The type-reduced intervals behind them, (24)-(27): F̂ = ½(f_yl + f_yr), ĝ = ½(g_yl + g_yr).
  std::array<double, kAxes> f_yl{}, f_yr{}, g_yl{}, g_yr{};
};

/// What the allocator made of u3..u6, fed back before the adaptive laws run.
struct AllocationFeedback {
  /// u3..u6 the allocated thrusts actually produce (A F), as the controller knows them.
  std::array<double, 4> achieved{};
  /// Per axis: true while a clamp or a rotor saturation limits that subsystem (spec §7).
  std::array<bool, kAxes> limited{};
};

struct SubsystemInternals;  // control/subsystem_internals.hpp

class Controller {
 public:
  virtual ~Controller() = default;
  /// Computes the control for time t. Must not allocate.
  virtual ControlOutput compute(double t, const Measurement& m, const Reference& r) = 0;
  /// Runs the adaptation (if any) for the step just computed, with what was applied.
  virtual void adapt(const AllocationFeedback& /*feedback*/) {}
  /// True when ControlOutput::s / f_hat / g_hat carry meaningful values.
  virtual bool has_estimates() const { return false; }
  /// Fills `out` with one subsystem's insides at the last step (compute() and adapt() done):
  /// false if this controller has none to show. Must not allocate and changes nothing, so a
  /// run whose internals are taken is bit for bit the run whose are not.
  virtual bool internals(Axis /*axis*/, SubsystemInternals& /*out*/) const { return false; }
};

}  // namespace octosim::control
