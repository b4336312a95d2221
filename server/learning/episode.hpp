#pragma once
/// One vehicle's episodes: the plant (with the config's motor model and ESC), its disturbances
/// (wind, torque, gusts, scheduled faults and mass variations), the sensors and estimator
/// (engine::Navigation) when the observation or the controller needs them, and the control
/// between the action and the rotors (action level, env_options.hpp). Nothing allocates in a
/// step; a reset rebuilds the vehicle from its episode's config.
///
/// A step is cut into phases so that a batch (vehicle_batch.hpp) integrates every vehicle's
/// plant in one call: begin(action); then per control step control(), per plant substep
/// substep_item() → step_plants → after_substep(), end_control(); then finish().
///
/// Observation (EnvSetup::kObservation = 16): x, ẋ, y, ẏ, z, ż [m, m/s], φ, φ̇, θ, θ̇, ψ, ψ̇
/// [rad, rad/s] (the true state, or the controller's measurement), then x − x_ref, y − y_ref,
/// z − z_ref [m] and ψ − ψ_ref wrapped to (−π, π] [rad], the reference (the config's) at the
/// time reached.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "learning/env_setup.hpp"
#include "learning/plant_stepper.hpp"

namespace octosim::learning {

struct Vehicle;  // episode.cpp

class Episode {
 public:
  explicit Episode(const EnvSetup& setup);
  ~Episode();
  Episode(Episode&&) noexcept;
  Episode& operator=(Episode&&) noexcept;

  /// Starts the episode of `seed` (its config: EnvSetup::episode_config) and writes its first
  /// observation. @throws SetupError when its draws give a config the parser refuses.
  void reset(std::uint64_t seed, double* obs);

  void begin(const double* action);
  void control();
  bool running() const { return !ended_; }
  PlantStepItem substep_item(int substep);
  void after_substep();
  void end_control();
  void finish(double* obs, double& reward, bool& terminated, bool& truncated);

  int substeps() const { return substeps_; }
  double dt_plant() const { return dt_plant_; }
  double time() const;
  long long steps() const { return env_steps_; }
  /// Why the last episode ended ("" while it runs, "truncated" at max_episode_steps).
  const char* reason() const { return reason_; }
  /// The true rigid-body state and the rotor states (sim/state.hpp).
  const sim::PlantState& state() const;

 private:
  void observe(double* obs);
  void end(const char* reason) {
    ended_ = true;
    reason_ = reason;
  }

  const EnvSetup* setup_;
  std::unique_ptr<Vehicle> v_;
  int substeps_ = 1;
  double dt_plant_ = 0.0;
  bool ended_ = false;
  const char* reason_ = "";  // a literal: ending an episode allocates nothing
  long long env_steps_ = 0;
};

}  // namespace octosim::learning
