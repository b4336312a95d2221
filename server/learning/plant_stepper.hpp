#pragma once
/// The one place where the environment's vehicles integrate their plants: every vehicle of a
/// batch (a vector environment's, or a single one's) hands its plant step to step_plants, one
/// item per vehicle, so that a batched integrator takes them together. With the sim layer's
/// batched RK4 in the tree (several vehicles per SIMD register, bit for bit the scalar step),
/// the items are its items and step_plants is it; until then, a loop of OctorotorPlant::step.

#include <span>

#include "sim/octorotor_plant.hpp"
#include "sim/plant_params.hpp"

#if __has_include("sim/plant_batch.hpp")
#include "sim/plant_batch.hpp"
#define OCTOSIM_LEARNING_BATCHED_RK4 1
#endif

namespace octosim::learning {

#ifdef OCTOSIM_LEARNING_BATCHED_RK4
using PlantStepItem = sim::BatchItem;
#else
struct PlantStepItem {
  const sim::OctorotorPlant* plant;
  const sim::PlantParams* params;
  const sim::DisturbanceSource* dist;
  double t;
  sim::Thrusts commanded;
  sim::Thrusts lambda;
  sim::PlantState* state;  // read, then overwritten with the state at t + h
};
#endif

/// One RK4 step of length h for each item: OctorotorPlant::step, bit for bit.
void step_plants(double h, std::span<const PlantStepItem> items);

/// Whether step_plants is the batched RK4 rather than the scalar loop.
bool batched_rk4();

}  // namespace octosim::learning
