#include "learning/plant_stepper.hpp"

namespace octosim::learning {

void step_plants(double h, std::span<const PlantStepItem> items) {
  for (const PlantStepItem& it : items)
    *it.state = it.plant->step(it.t, h, *it.state, it.commanded, it.lambda, *it.params, *it.dist);
}

}  // namespace octosim::learning
