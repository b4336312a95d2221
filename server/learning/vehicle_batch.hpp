#pragma once
/// n vehicles stepped together: one call steps them all, split over a fixed pool of threads
/// (each thread its own contiguous vehicles), and there a tile of kTile vehicles at a time, each
/// plant step of a tile's vehicles in one step_plants call. The observations, rewards and flags live in
/// arrays the batch owns (n × 16, n, n, n), written in place. A vehicle whose episode ended at the last step
/// is reset at the next one instead of stepped (Gymnasium 1.x's next-step autoreset): its action is ignored,
/// its observation is the new episode's first, its reward 0 and its flags false.
///
/// Vehicle i's episodes are those of a single environment reset with seeds[i]: episode k has
/// episode_seed(seeds[i], k). Vehicles share nothing but the setup, so a batch is bit for bit
/// its vehicles flown one by one, whatever the number of threads.

#include <cstdint>
#include <memory>
#include <vector>

#include "learning/episode.hpp"
#include "learning/worker_pool.hpp"

namespace octosim::learning {

class VehicleBatch {
 public:
  VehicleBatch(std::shared_ptr<const EnvSetup> setup, int n, int threads);

  int size() const { return static_cast<int>(episodes_.size()); }
  const EnvSetup& setup() const { return *setup_; }

  /// Resets vehicle i with seeds[i] (its episode 0), for every i.
  void reset(const std::uint64_t* seeds);
  /// Resets vehicle i's next episode (k + 1) for every i.
  void reset_next();
  /// One environment step of every vehicle: actions n × action_size, row-major.
  void step(const double* actions);

  const double* obs() const { return obs_.data(); }
  const double* reward() const { return reward_.data(); }
  const bool* terminated() const { return terminated_.get(); }
  const bool* truncated() const { return truncated_.get(); }
  const Episode& episode(int i) const { return episodes_[static_cast<std::size_t>(i)]; }
  /// The seed of vehicle i's current episode.
  std::uint64_t current_seed(int i) const;

 private:
  /// Vehicles per plant-step call: what one batched RK4 call takes (SIMD lanes), few enough that
  /// their state stays in cache over a step.
  static constexpr int kTile = 8;
  void step_range(int begin, int end, const double* actions);
  void step_tile(const int* tile, int n, PlantStepItem* items);
  void reset_vehicle(int i);
  int chunks() const;
  template <class F>
  void for_chunks(F&& f);

  std::shared_ptr<const EnvSetup> setup_;
  std::vector<Episode> episodes_;
  std::vector<std::uint64_t> seeds_, episode_index_;
  std::unique_ptr<bool[]> needs_reset_, terminated_, truncated_;
  std::vector<double> obs_, reward_;
  std::vector<PlantStepItem> items_;  // a slot per vehicle, each thread filling its own range
  std::vector<int> live_;             // the same: the indices of the vehicles still flying
  WorkerPool pool_;
};

}  // namespace octosim::learning
