#pragma once
/// The one place where the environment's vehicles integrate their plants: every vehicle of a
/// batch (a vector environment's, or a single one's) hands its plant step to step_plants, one
/// item per vehicle, and the sim layer's batched RK4 (sim/plant_batch.hpp: several vehicles per
/// SIMD register, bit for bit OctorotorPlant::step) takes them together.

#include <span>

#include "sim/plant_batch.hpp"

namespace octosim::learning {

using PlantStepItem = sim::BatchItem;

/// One RK4 step of length h for each item: OctorotorPlant::step, bit for bit.
inline void step_plants(double h, std::span<const PlantStepItem> items) {
  sim::step_batch(h, items);
}

}  // namespace octosim::learning
