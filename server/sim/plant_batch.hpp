#pragma once
/// Many vehicles' plant steps at once: OctorotorPlant::step for a batch of independent vehicles,
/// several per SIMD register (one vehicle per lane), with the same bits as the scalar step.
///
/// Each lane performs the scalar step's IEEE operations in the scalar step's order (the build has
/// no FMA contraction, -ffp-contract=off, and no reassociation), so a lane's result is the scalar
/// result bit for bit. sin and cos have no exact vector form (a vector polynomial would differ
/// from libm in the last bit), so each lane calls libm's, as the scalar step does; everything
/// else (the mixer (49), Ω̄, the equations (47)-(48), the motor lag, the RK4 sums) is vectorised.
/// Items the vector path does not cover (batch_vectorisable false) are stepped by the scalar
/// step inside step_batch, so the contract holds for every item.

#include <span>

#include "sim/octorotor_plant.hpp"

namespace octosim::sim {

struct BatchItem {
  const OctorotorPlant* plant;
  const PlantParams* params;
  const DisturbanceSource* dist;
  double t;
  Thrusts commanded;
  Thrusts lambda;
  PlantState* state;  ///< distinct for every item of a batch
};

/// Which vector width step_batch uses: `best` is the widest the CPU has (AVX-512F, else AVX2,
/// else the portable 128-bit pairs), or portable under OCTOSIM_SIMD=portable. Every width gives
/// the same bits; tests and benchmarks name one.
enum class BatchWidth { best, portable, avx2, avx512 };

/// Whether the vector path covers these parameters: the thrust rotor model (with or without a
/// motor lag) and none of the air's effects. Other items take the scalar step.
bool batch_vectorisable(const PlantParams& p);

/// Whether this CPU can run `width` (best and portable always).
bool batch_width_available(BatchWidth width);

/// Vehicles per vector at `width` (best: the width it picks).
int batch_lanes(BatchWidth width);

/// One RK4 step of length h for every item, in place: bit for bit
/// *state = plant->step(t, h, *state, commanded, lambda, *params, *dist) (a NaN stays a NaN; its
/// payload bits are the CPU's). Each item's disturbance is asked at its three stage times in the
/// scalar step's order. Allocates nothing; safe to call from several threads on distinct items.
void step_batch(double h, std::span<const BatchItem> items);

/// The same at a given width; std::invalid_argument if the CPU lacks it (batch_width_available).
void step_batch(double h, std::span<const BatchItem> items, BatchWidth width);

}  // namespace octosim::sim
