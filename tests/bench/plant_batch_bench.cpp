// The plant's RK4 step for n vehicles: n scalar steps against one step_batch at each width, on
// one thread. The counter vehicle_steps/s is what the batched environment's plant can give.
// Vehicles differ in state, mass and inertia; the disturbance is the paper's wind (sin and cos
// per stage, like the plant's own) or none, as an environment without wind has.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <vector>

#include "sim/disturbances.hpp"
#include "sim/plant_batch.hpp"

namespace octosim {
namespace {

struct Fleet {
  std::vector<sim::PlantParams> params;
  std::vector<std::unique_ptr<sim::OctorotorPlant>> plants;
  std::vector<sim::PlantState> states;
  std::vector<sim::BatchItem> items;
  std::unique_ptr<sim::Disturbances> dist;

  Fleet(int n, bool wind, bool lag) : params(n), states(n) {
    sim::DisturbanceConfig dc;
    if (wind) {
      dc.wind = sim::WindModel::paper;
      dc.torque = sim::TorqueModel::paper;
    }
    dist = std::make_unique<sim::Disturbances>(dc, 1e-3, 1);
    for (int i = 0; i < n; ++i) {
      sim::PlantParams& p = params[i];
      p.mass *= 1.0 + 0.01 * (i % 7);
      p.Ix *= 1.0 + 0.02 * (i % 5);
      p.motor_tau = lag ? 0.02 : 0.0;
      plants.push_back(std::make_unique<sim::OctorotorPlant>(p));
      sim::PlantState& s = states[i];
      s = sim::PlantState::Zero();
      s[sim::kZ] = 2.0;
      s[sim::kDphi] = 0.1 + 0.001 * i;
      s[sim::kPsi] = 0.01 * i;
      s.tail<sim::kRotors>().setConstant(p.mass * p.g / 8.0);
      const sim::Thrusts f = sim::Thrusts::Constant(p.mass * p.g / 8.0);
      items.push_back({plants.back().get(), &p, dist.get(), 20.0, f, sim::Thrusts::Ones(), &s});
    }
  }
};

void counters(benchmark::State& state, int n) {
  state.counters["vehicle_steps/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * n, benchmark::Counter::kIsRate);
}

void BM_ScalarSteps(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Fleet fleet(n, state.range(1) != 0, state.range(2) != 0);
  for (auto _ : state) {
    for (const sim::BatchItem& it : fleet.items)
      *it.state = it.plant->step(it.t, 1e-3, *it.state, it.commanded, it.lambda, *it.params, *it.dist);
    benchmark::DoNotOptimize(fleet.states.data());
  }
  counters(state, n);
}

void batch(benchmark::State& state, sim::BatchWidth width) {
  if (!sim::batch_width_available(width)) return state.SkipWithError("this CPU lacks the width");
  const int n = static_cast<int>(state.range(0));
  Fleet fleet(n, state.range(1) != 0, state.range(2) != 0);
  for (auto _ : state) {
    sim::step_batch(1e-3, fleet.items, width);
    benchmark::DoNotOptimize(fleet.states.data());
  }
  counters(state, n);
}

void BM_BatchPortable(benchmark::State& state) {
  batch(state, sim::BatchWidth::portable);
}
void BM_BatchAvx2(benchmark::State& state) {
  batch(state, sim::BatchWidth::avx2);
}
void BM_BatchAvx512(benchmark::State& state) {
  batch(state, sim::BatchWidth::avx512);
}
void BM_BatchBest(benchmark::State& state) {
  batch(state, sim::BatchWidth::best);
}

void sizes(benchmark::internal::Benchmark* b) {
  b->ArgNames({"n", "wind", "lag"});
  for (int wind : {0, 1})
    for (int n : {1, 8, 64, 1024, 4096}) b->Args({n, wind, 0});
  b->Args({1024, 0, 1});
}

BENCHMARK(BM_ScalarSteps)->Apply(sizes);
BENCHMARK(BM_BatchPortable)->Apply(sizes);
BENCHMARK(BM_BatchAvx2)->Apply(sizes);
BENCHMARK(BM_BatchAvx512)->Apply(sizes);
BENCHMARK(BM_BatchBest)->Apply(sizes);

}  // namespace
}  // namespace octosim
