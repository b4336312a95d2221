#pragma once
/// What the allocator made of u3..u6, as a flight (engine::Simulation) and an environment's
/// position level (learning::Episode) hand it back to the controller before it adapts.

#include "control/controller.hpp"
#include "sim/thrust_allocator.hpp"

namespace octosim::engine {

/// The achieved u3..u6, and each axis limited as its row is: x, y and z by the thrust's, φ, θ, ψ
/// by their moments'.
inline control::AllocationFeedback allocation_feedback(const sim::AllocationResult& r) {
  using control::Axis;
  control::AllocationFeedback fb;
  for (int i = 0; i < 4; ++i) fb.achieved[static_cast<std::size_t>(i)] = r.achieved[i];
  fb.limited[control::idx(Axis::z)] = r.limited[0];
  fb.limited[control::idx(Axis::x)] = r.limited[0];
  fb.limited[control::idx(Axis::y)] = r.limited[0];
  fb.limited[control::idx(Axis::phi)] = r.limited[1];
  fb.limited[control::idx(Axis::theta)] = r.limited[2];
  fb.limited[control::idx(Axis::psi)] = r.limited[3];
  return fb;
}

}  // namespace octosim::engine
