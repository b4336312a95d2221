#include "sim/plant_batch.hpp"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#pragma GCC diagnostic ignored "-Wpsabi"  // the vectors never cross a call: see plant_batch_kernel.hpp

#include "sim/plant_batch_kernel.hpp"

namespace octosim::sim {
namespace batch {

#if defined(__x86_64__)
template <>
struct Sqrt<D2> {
  OCTOSIM_BATCH_INLINE static D2 of(D2 x) { return _mm_sqrt_pd(x); }
};
template <>
struct Sqrt<D4> {
  [[gnu::target("avx2")]] static D4 of(D4 x) { return _mm256_sqrt_pd(x); }
};
template <>
struct Sqrt<D8> {
  // The masked form with every lane set: GCC 12 warns that _mm512_sqrt_pd's source is undefined.
  [[gnu::target("avx512f")]] static D8 of(D8 x) { return _mm512_mask_sqrt_pd(x, 0xFF, x); }
};
#else
template <>
struct Sqrt<D2> {
  OCTOSIM_BATCH_INLINE static D2 of(D2 x) { return D2{std::sqrt(x[0]), std::sqrt(x[1])}; }
};
#endif

namespace {

[[gnu::flatten]] void step_portable(Group& g, double h) {
  Kernel<D2>(g).step(h, g);
}
#if defined(__x86_64__)
// flatten: the kernel's helpers are built for the default target; the width's square root only
// inlines once they are inside a function built for the width.
[[gnu::target("avx2"), gnu::flatten]] void step_avx2(Group& g, double h) {
  Kernel<D4>(g).step(h, g);
}
[[gnu::target("avx512f"), gnu::flatten]] void step_avx512(Group& g, double h) {
  Kernel<D8>(g).step(h, g);
}
#endif

bool cpu_has(BatchWidth w) {
#if defined(__x86_64__)
  static const bool avx2 = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  static const bool avx512 = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx512f") != 0;
  }();
  if (w == BatchWidth::avx2) return avx2;
  if (w == BatchWidth::avx512) return avx512;
#endif
  return w == BatchWidth::portable || w == BatchWidth::best;
}

/// The width `best` stands for: OCTOSIM_SIMD=portable keeps the portable path, as it does for the
/// fuzzy passes, so that anyone can check that nothing depends on the width.
BatchWidth resolve(BatchWidth w) {
  if (w != BatchWidth::best) return w;
  static const BatchWidth best = [] {
    const char* choice = std::getenv("OCTOSIM_SIMD");
    if (choice && std::strcmp(choice, "portable") == 0) return BatchWidth::portable;
    if (cpu_has(BatchWidth::avx512)) return BatchWidth::avx512;
    if (cpu_has(BatchWidth::avx2)) return BatchWidth::avx2;
    return BatchWidth::portable;
  }();
  return best;
}

void put_sample(Group& g, int sample, int lane, const DisturbanceSample& d) {
  double* v = &g.v[kRowSample + sample * kSampleValues][lane];
  for (int k = 0; k < 3; ++k) {
    v[k * kMaxLanes] = d.wind[k];
    v[(3 + k) * kMaxLanes] = d.gust[k];
    v[(6 + k) * kMaxLanes] = d.torque[k];
  }
  // derivative's wind_scale; the air reaches the vehicle through the rotors only with rotor
  // drag, which the vector path does not cover.
  v[9 * kMaxLanes] = d.wind_is_force ? 1.0 : 0.0;
}

/// Lane `lane` of g from the item: its state and inputs, its parameters, and its disturbance at
/// the three stage times in step()'s order.
void fill(Group& g, int lane, const BatchItem& it, double h) {
  const PlantState& s = *it.state;
  for (int k = 0; k < kStates; ++k) g.v[kRowState + k][lane] = s[k];
  for (int j = 0; j < kRotors; ++j) {
    g.v[kRowCommanded + j][lane] = it.commanded[j];
    g.v[kRowLambda + j][lane] = it.lambda[j];
  }
  const PlantParams& p = *it.params;
  const Effectiveness& a = it.plant->effectiveness();  // coaxial_x_effectiveness: ±1, ±k, ±κ
  const double par[kParams] = {p.K1,
                               p.K2,
                               p.K3,
                               p.K4,
                               p.K5,
                               p.K6,
                               p.mass,
                               p.g,
                               p.Ix,
                               p.Iy,
                               p.Iz,
                               p.rotor_inertia,
                               p.gyroscopic == Gyroscopic::paper ? 1.0 : -1.0,
                               p.lift,
                               p.motor_tau > 0.0 ? p.motor_tau : 1.0,
                               p.rotational_drag == RotationalDrag::signed_ ? 1.0 : 0.0,
                               a(1, 4),
                               a(3, 1)};
  for (int k = 0; k < kParams; ++k) g.v[kRowParam + k][lane] = par[k];
  const DisturbanceSource& dist = *it.dist;
  put_sample(g, 0, lane, dist.at(it.t));
  put_sample(g, 1, lane, dist.at(it.t + 0.5 * h));
  put_sample(g, 2, lane, dist.at(std::nextafter(it.t + h, it.t)));
}

/// What fill() reads of an item, asked for some items ahead: a batch of a thousand vehicles'
/// states, parameters and plants does not fit in L2, and the loads would wait on memory.
constexpr std::size_t kAhead = 4;
void prefetch(const BatchItem& it) {
  const auto lines = [](const void* p, std::size_t bytes) {
    for (std::size_t b = 0; b < bytes; b += 64) __builtin_prefetch(static_cast<const char*>(p) + b);
  };
  lines(it.state->data(), sizeof(PlantState));
  lines(it.params, sizeof(PlantParams));
  lines(it.plant->effectiveness().data(), sizeof(Effectiveness));
}

/// A group being filled: its vehicles' states, written back once it is stepped.
struct Pending {
  Group group;
  PlantState* states[kMaxLanes];
};

/// The narrowest width at most `w` whose vector holds `filled` vehicles: a group that the batch's
/// end leaves part-filled costs what its vehicles need (every width gives the same bits).
BatchWidth narrowest(BatchWidth w, int filled) {
  if (filled <= 2) return BatchWidth::portable;
  if (filled <= 4 && w == BatchWidth::avx512) return BatchWidth::avx2;
  return w;
}

int lanes_of(BatchWidth w) {
  return w == BatchWidth::avx512 ? 8 : w == BatchWidth::avx2 ? 4 : 2;
}

void run(Pending& pending, BatchWidth w, double h) {
  Group& g = pending.group;
  const BatchWidth at = narrowest(w, g.filled);
  const int lanes = lanes_of(at);
  for (int r = 0; r < kRows; ++r)  // idle lanes copy lane 0: finite inputs, no libm calls for them
    for (int i = g.filled; i < lanes; ++i) g.v[r][i] = g.v[r][0];
#if defined(__x86_64__)
  if (at == BatchWidth::avx512)
    step_avx512(g, h);
  else if (at == BatchWidth::avx2)
    step_avx2(g, h);
  else
#endif
    step_portable(g, h);
  for (int i = 0; i < g.filled; ++i)
    for (int k = 0; k < kStates; ++k) (*pending.states[i])[k] = g.v[kRowState + k][i];
  g.filled = 0;
}

}  // namespace
}  // namespace batch

bool batch_vectorisable(const PlantParams& p) {
  return p.rotor_model == RotorModel::thrust && !p.air.any();
}

bool batch_width_available(BatchWidth width) {
  return batch::cpu_has(width);
}

int batch_lanes(BatchWidth width) {
  return batch::lanes_of(batch::resolve(width));
}

void step_batch(double h, std::span<const BatchItem> items) {
  step_batch(h, items, BatchWidth::best);
}

void step_batch(double h, std::span<const BatchItem> items, BatchWidth width) {
  using namespace batch;
  if (!batch_width_available(width))
    throw std::invalid_argument(std::string("step_batch: this CPU lacks the width asked for (") +
                                (width == BatchWidth::avx2 ? "avx2" : "avx512") + ")");
  const BatchWidth w = resolve(width);
  const int lanes = lanes_of(w);
  if (items.size() == 1) {  // one vehicle: the scalar step is the cheapest way to its bits
    const BatchItem& it = items[0];
    *it.state = it.plant->step(it.t, h, *it.state, it.commanded, it.lambda, *it.params, *it.dist);
    return;
  }
  // Two groups fill at once, without and with a motor lag, so that a group's lanes share the
  // branch between held and integrated rotors.
  Pending pending[2];
  pending[0].group.lag = false;
  pending[1].group.lag = true;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i + kAhead < items.size()) prefetch(items[i + kAhead]);
    const BatchItem& it = items[i];
    if (!batch_vectorisable(*it.params)) {
      *it.state = it.plant->step(it.t, h, *it.state, it.commanded, it.lambda, *it.params, *it.dist);
      continue;
    }
    Pending& p = pending[it.params->motor_tau > 0.0 ? 1 : 0];
    const int lane = p.group.filled;
    fill(p.group, lane, it, h);
    p.states[lane] = it.state;
    if (++p.group.filled == lanes) run(p, w, h);
  }
  for (Pending& p : pending)
    if (p.group.filled > 0) run(p, w, h);
}

}  // namespace octosim::sim
