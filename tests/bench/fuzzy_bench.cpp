/// Costs of the fuzzy machinery at the controller's size (M = 49) and of one full it2_adaptive
/// control step (24 type reductions). The consequents drift smoothly, as under the adaptive laws,
/// so the warm-started sorts see what they see in flight.

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <vector>

#include "control/adaptive_controller.hpp"
#include "control/adaptive_subsystem.hpp"
#include "control/controller_factory.hpp"
#include "control/fuzzy/brute_force_reducer.hpp"
#include "control/fuzzy/fixed_point_reducer.hpp"
#include "control/fuzzy/it2_tsk_fls.hpp"
#include "control/fuzzy/karnik_mendel_reducer.hpp"
#include "control/fuzzy/scan_reducer.hpp"

namespace {

using namespace octosim::control;

constexpr int kFrames = 128;  // 150 kB: stays in cache, as one subsystem's data does in flight

struct Frames {
  std::vector<RuleVector> theta;
  std::vector<FiringIntervals> firing;
};

/// θ_FL and the firing of the z subsystem, step by step, from a closed loop: ÿ = F + g u with an
/// unknown, time-varying drift (the mass step and a wind of the paper scenario), tracking a slow
/// reference, after 5 s of adaptation. This is what each reduction sees in flight: a few rules
/// move a little each step, the rest keep their values (ties included).
const Frames& frames() {
  static const Frames f = [] {
    constexpr double dt = 1e-3;
    const AdaptiveAxisConfig z = default_adaptive_axes()[idx(Axis::z)];
    AdaptiveSubsystem sub(z, Footprint{}, TypeReduction::fast, -9.81, 0.625, dt);
    const It2TskFls fls(z.range, Footprint{});
    Frames out;
    double y = 0.0, v = 0.0;
    for (int n = 0; n < 5000 + kFrames; ++n) {
      const double t = n * dt;
      SubsystemInput in;
      in.y = y;
      in.y_dot = v;
      in.e = y - (1.0 - std::cos(0.5 * t));
      in.e_dot = v - 0.5 * std::sin(0.5 * t);
      in.yd_ddot = 0.25 * std::cos(0.5 * t);
      if (n >= 5000) {
        FiringIntervals fi;
        fls.fire(y, v, fi);
        out.theta.push_back(sub.state().theta_fl);
        out.firing.push_back(fi);
      }
      const SubsystemOutput o = sub.compute(in);
      sub.adapt(o.u, false);
      v += dt * (-14.7 + 0.5 * std::sin(0.3 * t) + 0.42 * o.u);
      y += dt * v;
    }
    return out;
  }();
  return f;
}

template <class Reducer>
void BM_TypeReduction(benchmark::State& state) {
  const Frames& f = frames();
  Reducer reducer;
  RuleVector xi{};
  int n = 0;
  for (auto _ : state) {
    const double y = reducer.reduce(Bound::left, f.theta[n], f.firing[n], xi);
    benchmark::DoNotOptimize(y);
    benchmark::DoNotOptimize(xi);
    n = (n + 1) % kFrames;
  }
}
BENCHMARK_TEMPLATE(BM_TypeReduction, FixedPointReducer);
BENCHMARK_TEMPLATE(BM_TypeReduction, ScanReducer);
BENCHMARK_TEMPLATE(BM_TypeReduction, KarnikMendelReducer);
BENCHMARK_TEMPLATE(BM_TypeReduction, BruteForceReducer);

/// The scan when the order is useless: θ reversed between calls (a fresh sort every time).
void BM_ScanReducerReversedEachCall(benchmark::State& state) {
  const Frames& f = frames();
  RuleVector up = f.theta[0], down{};
  for (std::size_t l = 0; l < kMaxRules; ++l) down[l] = -up[l];
  ScanReducer reducer;
  RuleVector xi{};
  bool flip = false;
  for (auto _ : state) {
    benchmark::DoNotOptimize(reducer.reduce(Bound::left, flip ? down : up, f.firing[0], xi));
    flip = !flip;
  }
}
BENCHMARK(BM_ScanReducerReversedEachCall);

void BM_FlsFire(benchmark::State& state) {
  const It2TskFls fls({3.0, 2.0}, Footprint{});
  FiringIntervals fi;
  double x = 0.1;
  for (auto _ : state) {
    fls.fire(x, 0.5 * x, fi);
    benchmark::DoNotOptimize(fi);
    x = x > 2.5 ? -2.5 : x + 0.01;
  }
}
BENCHMARK(BM_FlsFire);

/// One control step of the paper's controller: compute (six FLS firings, 24 type reductions,
/// the cascade) and adapt (the laws (32)-(35) on 6 × 4 × 49 consequents); with `stack` 1, wrapped in
/// the flight stack at its defaults (docs/model.md §11: six biquads more a step); with 2, also its
/// disturbance observer at 2 Hz (three biquads and one attitude's sines more).
void BM_It2AdaptiveStep(benchmark::State& state) {
  ControllerConfig config;
  config.type = ControllerType::it2_adaptive;
  config.adaptive.type_reduction = state.range(0) == 0 ? TypeReduction::fast : TypeReduction::km;
  config.stack.enabled = state.range(1) != 0;
  if (state.range(1) == 2) config.stack.disturbance_cutoff = 2.0;
  auto controller = make_controller(config, 1e-3);
  int n = 0;
  for (auto _ : state) {
    const double t = 1e-3 * n;
    Measurement m;
    m.v = {std::sin(0.3 * t),        0.3 * std::cos(0.3 * t), std::cos(0.2 * t),
           -0.2 * std::sin(0.2 * t), 1.0 + 0.1 * std::sin(t), 0.1 * std::cos(t),
           0.02 * std::sin(2 * t),   0.04 * std::cos(2 * t),  0.02 * std::cos(2 * t),
           -0.04 * std::sin(2 * t),  0.1 * std::sin(0.1 * t), 0.01 * std::cos(0.1 * t)};
    Reference r;
    r.z.pos = 1.0;
    const ControlOutput out = controller->compute(t, m, r);
    AllocationFeedback fb;
    fb.achieved = {out.u[2], out.u[3], out.u[4], out.u[5]};
    controller->adapt(fb);
    benchmark::DoNotOptimize(out);
    n = (n + 1) % 100000;
  }
}
BENCHMARK(BM_It2AdaptiveStep)->ArgsProduct({{0, 1}, {0, 1, 2}})->ArgNames({"km", "stack"});

}  // namespace
