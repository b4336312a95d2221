#pragma once
/// Scheduled changes to the plant during a flight: parametric variations and rotor faults.

namespace octosim::sim {

/// From time t the plant's mass is mass_scale × nominal and its inertias inertia_scale × nominal
/// (§4: the paper's test uses 1.5 and 1.75 at t = 60 s). The controller is not told.
struct Variation {
  double t = 60.0;
  double mass_scale = 1.0;
  double inertia_scale = 1.0;
};

/// From time t rotor `rotor` (1..8) produces `effectiveness` × its thrust (§3 rotor faults).
struct Fault {
  double t = 30.0;
  int rotor = 3;
  double effectiveness = 0.0;
  bool known_to_allocator = true;
};

}  // namespace octosim::sim
