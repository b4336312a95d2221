#pragma once
/// The one place where the environment's vehicles integrate their plants: every vehicle of a
/// batch (a vector environment's, or a single one's) hands its plant step to step_plants, one
/// item per vehicle, so a batched integrator can take them together. The fields are those of a
/// batched RK4 step's items, so that one can replace the loop.

#include <span>

#include "sim/octorotor_plant.hpp"
#include "sim/plant_params.hpp"

namespace octosim::learning {

struct PlantStepItem {
  const sim::OctorotorPlant* plant;
  const sim::PlantParams* params;
  const sim::DisturbanceSource* dist;
  double t;
  sim::Thrusts commanded;
  sim::Thrusts lambda;
  sim::PlantState* state;  // read, then overwritten with the state at t + h
};

/// One RK4 step of length h for each item: OctorotorPlant::step, bit for bit.
void step_plants(double h, std::span<const PlantStepItem> items);

}  // namespace octosim::learning
