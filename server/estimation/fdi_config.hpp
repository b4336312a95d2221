#pragma once
/// The fault detection and isolation block of a run (`fdi`): its parameters and every default, in
/// one place (estimation/fault_detector.hpp says what each one does).

namespace octosim::estimation {

struct FdiConfig {
  bool enabled = false;        // off: the allocator learns of a fault only from the run's config
  double threshold = 1.5;      // [rad/s²] on |e|, the unexplained angular acceleration
  double bandwidth = 50.0;     // [rad/s] of each of the residual's two first-order filters
  double persistence = 0.02;   // [s] |e| above the threshold this long before isolating
  double min_explained = 0.8;  // the share of |e|² one rotor's signature must explain
  double inertia_time = 0.3;   // [s] memory of the inertia-ratio estimate γ̂
  double refine_after = 0.15;  // [s] from an isolation to the refinement of its λ̂; 0: never refined
  // [s] the motors' first-order time constant as the detector assumes it (a prior, never the
  // plant's motor_tau); 0: the rotors give what is commanded at once
  double motor_tau_prior = 0.0;
};

}  // namespace octosim::estimation
