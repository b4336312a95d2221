#pragma once
/// What a flight (engine::Simulation) and an environment's episode (learning::Episode) start from
/// and schedule alike: the plant's and the reference's starting points, the config's faults and
/// variations in time order, and the parameters a variation puts in force.

#include <algorithm>
#include <array>
#include <vector>

#include "config/run_config.hpp"
#include "sim/flight_events.hpp"
#include "sim/plant_params.hpp"
#include "sim/reference.hpp"
#include "sim/state.hpp"

namespace octosim::engine {

/// x, y, z, ψ of the initial state, where the reference starts.
inline std::array<double, sim::kRefAxes> reference_start(const config::RunConfig& c) {
  const auto& v = c.initial_state.v;
  return {v[sim::kX], v[sim::kY], v[sim::kZ], v[sim::kPsi]};
}

/// The plant's state at t = 0: the config's initial state, and in the rotor-speed model with a
/// lag the armed rotors turning at idle (omega_min).
inline sim::PlantState initial_plant_state(const config::RunConfig& c) {
  sim::PlantState s = sim::PlantState::Zero();
  for (int i = 0; i < sim::kRigidBodyStates; ++i) s[i] = c.initial_state.v[i];
  if (c.plant.rotor_model == sim::RotorModel::speed && c.plant.rotor_tau > 0.0)
    s.tail<sim::kRotors>().setConstant(c.plant.omega_min);
  return s;
}

/// A scheduled list (variations, faults, gusts) in time order (stable: equal times keep the
/// config's order), so a schedule walks it once.
template <class Scheduled>
void sort_by_time(std::vector<Scheduled>& v) {
  std::stable_sort(v.begin(), v.end(), [](const Scheduled& a, const Scheduled& b) { return a.t < b.t; });
}

/// The config's variations and faults in time order.
inline void sort_schedule(config::RunConfig& c) {
  sort_by_time(c.variations);
  sort_by_time(c.faults);
}

/// The parameters in force from variation v on: the nominal mass and inertias scaled.
inline void apply_variation(const sim::PlantParams& nominal, const sim::Variation& v, sim::PlantParams& p) {
  p.mass = nominal.mass * v.mass_scale;
  p.Ix = nominal.Ix * v.inertia_scale;
  p.Iy = nominal.Iy * v.inertia_scale;
  p.Iz = nominal.Iz * v.inertia_scale;
}

}  // namespace octosim::engine
