#include "learning/vehicle_batch.hpp"

#include <algorithm>

namespace octosim::learning {

VehicleBatch::VehicleBatch(std::shared_ptr<const EnvSetup> setup, int n, int threads)
    : setup_(std::move(setup)),
      seeds_(static_cast<std::size_t>(n), setup_->base().seed),
      episode_index_(static_cast<std::size_t>(n), 0),
      needs_reset_(new bool[static_cast<std::size_t>(n)]()),
      terminated_(new bool[static_cast<std::size_t>(n)]()),
      truncated_(new bool[static_cast<std::size_t>(n)]()),
      obs_(static_cast<std::size_t>(n) * EnvSetup::kObservation, 0.0),
      reward_(static_cast<std::size_t>(n), 0.0),
      items_(static_cast<std::size_t>(n)),
      live_(static_cast<std::size_t>(n)),
      pool_(std::max(1, std::min(threads, n))) {
  episodes_.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) episodes_.emplace_back(*setup_);
}

int VehicleBatch::chunks() const {
  return std::min(pool_.size(), size());
}

template <class F>
void VehicleBatch::for_chunks(F&& f) {
  const int c = chunks(), n = size();
  auto job = [&](int chunk) {
    const int b = static_cast<int>(static_cast<long long>(n) * chunk / c);
    const int e = static_cast<int>(static_cast<long long>(n) * (chunk + 1) / c);
    f(b, e);
  };
  pool_.run(c, job);
}

std::uint64_t VehicleBatch::current_seed(int i) const {
  const auto u = static_cast<std::size_t>(i);
  return episode_seed(seeds_[u], episode_index_[u]);
}

void VehicleBatch::reset_vehicle(int i) {
  const auto u = static_cast<std::size_t>(i);
  episodes_[u].reset(current_seed(i), &obs_[u * EnvSetup::kObservation]);
  reward_[u] = 0.0;
  terminated_[u] = truncated_[u] = needs_reset_[u] = false;
}

void VehicleBatch::reset(const std::uint64_t* seeds) {
  std::copy_n(seeds, size(), seeds_.begin());
  std::fill(episode_index_.begin(), episode_index_.end(), 0);
  for_chunks([this](int b, int e) {
    for (int i = b; i < e; ++i) reset_vehicle(i);
  });
}

void VehicleBatch::reset_next() {
  for (auto& k : episode_index_) ++k;
  for_chunks([this](int b, int e) {
    for (int i = b; i < e; ++i) reset_vehicle(i);
  });
}

void VehicleBatch::step(const double* actions) {
  for_chunks([this, actions](int b, int e) { step_range(b, e, actions); });
}

void VehicleBatch::step_range(int begin, int end, const double* actions) {
  const int na = setup_->action_size();
  int* live = live_.data() + begin;
  int n_live = 0;
  for (int i = begin; i < end; ++i) {
    const auto u = static_cast<std::size_t>(i);
    if (needs_reset_[u]) {
      ++episode_index_[u];
      try {
        reset_vehicle(i);
      } catch (...) {  // the next call tries this episode again, as a single environment would
        --episode_index_[u];
        throw;
      }
      continue;
    }
    episodes_[u].begin(actions + u * static_cast<std::size_t>(na));
    live[n_live++] = i;
  }
  // A tile at a time through the whole step: its vehicles stay in cache from one control step to
  // the next, and still hand their plant steps over together.
  for (int k = 0; k < n_live; k += kTile)
    step_tile(live + k, std::min(kTile, n_live - k), items_.data() + begin);
  for (int k = 0; k < n_live; ++k) {
    const auto u = static_cast<std::size_t>(live[k]);
    bool term = false, trunc = false;
    episodes_[u].finish(&obs_[u * EnvSetup::kObservation], reward_[u], term, trunc);
    terminated_[u] = term;
    truncated_[u] = trunc;
    needs_reset_[u] = term || trunc;
  }
}

void VehicleBatch::step_tile(const int* tile, int n, PlantStepItem* items) {
  const int control_steps = setup_->options().control_steps;
  // Every vehicle of a setup steps on the same clock (EnvSetup refuses draws of dt).
  const int substeps = episodes_[static_cast<std::size_t>(tile[0])].substeps();
  const double h = episodes_[static_cast<std::size_t>(tile[0])].dt_plant();
  auto ep = [&](int k) -> Episode& { return episodes_[static_cast<std::size_t>(tile[k])]; };
  for (int c = 0; c < control_steps; ++c) {
    for (int k = 0; k < n; ++k)
      if (ep(k).running()) ep(k).control();
    for (int s = 0; s < substeps; ++s) {
      int m = 0;
      for (int k = 0; k < n; ++k)
        if (ep(k).running()) items[m++] = ep(k).substep_item(s);
      if (m == 0) return;
      step_plants(h, std::span<const PlantStepItem>(items, static_cast<std::size_t>(m)));
      for (int k = 0; k < n; ++k)
        if (ep(k).running()) ep(k).after_substep();
    }
    for (int k = 0; k < n; ++k)
      if (ep(k).running()) ep(k).end_control();
  }
}

}  // namespace octosim::learning
