#include "learning/plant_stepper.hpp"

namespace octosim::learning {

void step_plants(double h, std::span<const PlantStepItem> items) {
#ifdef OCTOSIM_LEARNING_BATCHED_RK4
  sim::step_batch(h, items);
#else
  for (const PlantStepItem& it : items)
    *it.state = it.plant->step(it.t, h, *it.state, it.commanded, it.lambda, *it.params, *it.dist);
#endif
}

bool batched_rk4() {
#ifdef OCTOSIM_LEARNING_BATCHED_RK4
  return true;
#else
  return false;
#endif
}

}  // namespace octosim::learning
