#pragma once
/// The ground and the box a flight (engine::Simulation) and an environment's episode
/// (learning::Episode) both fly in (docs/model.md §3 ground, §8).

#include <algorithm>

#include "sim/state.hpp"

namespace octosim::engine {

/// |x|, |y|, |z| beyond this [m] is a flight lost.
inline constexpr double kBoundingBox = 1000.0;

/// The plane z = 0 holds the vehicle: below it, z is put back on it, ż may only rise and the
/// horizontal speed stops (friction while resting). True when it touched. Whether a touchdown is a
/// crash is the caller's to judge, from ż before the contact.
inline bool hold_on_ground(sim::PlantState& s) {
  if (!(s[sim::kZ] < 0.0)) return false;
  s[sim::kZ] = 0.0;
  s[sim::kDz] = std::max(s[sim::kDz], 0.0);
  s[sim::kDx] = 0.0;
  s[sim::kDy] = 0.0;
  return true;
}

}  // namespace octosim::engine
