#include "sim/plant_batch.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <random>
#include <sstream>
#include <vector>

#include "sim/disturbances.hpp"

namespace octosim::sim {
namespace {

/// The same sample at every time.
struct ConstantSource final : DisturbanceSource {
  DisturbanceSample sample;
  DisturbanceSample at(double) const override { return sample; }
};

/// Every value a different function of t, and a step at `edge` (a window that opens there).
struct WavySource final : DisturbanceSource {
  double phase[12];
  double edge;
  bool force;
  DisturbanceSample at(double t) const override {
    DisturbanceSample d;
    const double on = t >= edge ? 1.0 : 0.0;
    for (int k = 0; k < 3; ++k) {
      d.wind[k] = 0.4 * std::sin(3.0 * t + phase[k]) + on * 0.2;
      d.gust[k] = on * std::cos(7.0 * t + phase[3 + k]);
      d.torque[k] = 0.05 * std::sin(t * phase[6 + k]);
      d.air[k] = std::sin(t + phase[9 + k]);
    }
    d.wind_is_force = force;
    return d;
  }
};

/// How a vehicle's rotors and air are set: the first two are the vector path's, the others the
/// scalar path's inside step_batch.
enum class Mode {
  thrust,
  thrust_lag,
  speed,
  speed_lag,
  speed_lag_rate_limited,
  coaxial,
  rotor_drag,
  ground_effect
};
constexpr Mode kModes[] = {
    Mode::thrust,  Mode::thrust_lag, Mode::speed,        Mode::speed_lag, Mode::speed_lag_rate_limited,
    Mode::coaxial, Mode::rotor_drag, Mode::ground_effect};

struct Vehicle {
  PlantParams p;
  std::unique_ptr<OctorotorPlant> plant;
  std::unique_ptr<DisturbanceSource> dist;
  double t = 0.0;
  Thrusts commanded, lambda;
  PlantState s;
};

class Random {
 public:
  explicit Random(std::uint64_t seed) : gen_(seed) {}
  double operator()(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(gen_); }
  bool coin(double p = 0.5) { return std::bernoulli_distribution(p)(gen_); }
  int pick(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(gen_); }
  /// Mostly uniform, sometimes a value that tests an edge: ±0, a round number, a large one.
  double value(double lo, double hi) {
    const int which = pick(0, 19);
    if (which == 0) return 0.0;
    if (which == 1) return -0.0;
    if (which == 2) return std::round(operator()(lo, hi));
    return operator()(lo, hi);
  }

 private:
  std::mt19937_64 gen_;
};

Vehicle make_vehicle(Random& r, Mode mode) {
  Vehicle v;
  PlantParams& p = v.p;
  p.mass = r(0.8, 3.0);
  p.Ix = r(0.02, 0.08);
  p.Iy = r(0.02, 0.08);
  p.Iz = r(0.04, 0.12);
  p.lift = r(2e-5, 4e-5);
  p.drag = r(2e-7, 5e-7);
  p.g = r(9.78, 9.83);
  p.arm = r(0.15, 0.35);
  for (double* k : {&p.K1, &p.K2, &p.K3, &p.K4, &p.K5, &p.K6}) *k *= r(0.0, 3.0);
  p.rotor_inertia = r(1e-5, 6e-5);
  p.rotational_drag = r.coin() ? RotationalDrag::signed_ : RotationalDrag::paper;
  p.gyroscopic = r.coin() ? Gyroscopic::physical : Gyroscopic::paper;
  const bool speed = mode == Mode::speed || mode == Mode::speed_lag || mode == Mode::speed_lag_rate_limited;
  if (mode == Mode::thrust_lag) p.motor_tau = r(0.005, 0.08);
  if (speed) {
    p.rotor_model = RotorModel::speed;
    p.omega_min = r.coin() ? 0.0 : r(50.0, 150.0);
    p.omega_max = r.coin() ? 0.0 : r(700.0, 1200.0);
    if (mode != Mode::speed) p.rotor_tau = r(0.01, 0.06);
    if (mode == Mode::speed_lag_rate_limited) p.omega_rate_max = r(2000.0, 20000.0);
  }
  p.air.coaxial.enabled = mode == Mode::coaxial;
  p.air.drag.enabled = mode == Mode::rotor_drag;
  p.air.ground_effect.enabled = mode == Mode::ground_effect;
  v.plant = std::make_unique<OctorotorPlant>(p);

  switch (r.pick(0, 2)) {
    case 0: {
      auto c = std::make_unique<ConstantSource>();
      for (int k = 0; k < 3; ++k) {
        c->sample.wind[k] = r.value(-1.0, 1.0);
        c->sample.gust[k] = r.value(-2.0, 2.0);
        c->sample.torque[k] = r.value(-0.1, 0.1);
        c->sample.air[k] = r(-5.0, 5.0);
      }
      c->sample.wind_is_force = r.coin();
      c->sample.wind_is_air_drag = r.coin();
      v.dist = std::move(c);
      break;
    }
    case 1: {
      auto w = std::make_unique<WavySource>();
      for (double& ph : w->phase) ph = r(-3.0, 3.0);
      w->edge = r(0.0, 2.0);
      w->force = r.coin();
      v.dist = std::move(w);
      break;
    }
    default: {
      DisturbanceConfig dc;
      dc.wind = WindModel::paper;
      dc.torque = TorqueModel::paper;
      dc.wind_scale = r(0.5, 2.0);
      dc.gusts.push_back(Gust{r(0.0, 1.0), r(0.1, 1.0), {r(-1, 1), r(-1, 1), r(-1, 1)}});
      v.dist = std::make_unique<Disturbances>(dc, 1e-3, 7);
      break;
    }
  }
  v.t = r.coin() ? r(0.0, 2.0) : r(14.0, 46.0);  // the paper wind blows on [15, 45)
  for (int j = 0; j < kRotors; ++j) {
    v.commanded[j] = r.value(-0.5, p.thrust_max);
    v.lambda[j] = r.coin(0.8) ? 1.0 : r(0.0, 1.0);
  }
  v.s = PlantState::Zero();
  for (int i = 0; i < kRigidBodyStates; ++i) v.s[i] = r.value(-2.0, 2.0);
  if (r.coin(0.2))  // beyond ±π, so that sin and cos reduce their argument
    for (int i : {kPhi, kTheta, kPsi}) v.s[i] = r(-40.0, 40.0);
  for (int j = 0; j < kRotors; ++j)
    v.s[kRigidBodyStates + j] = speed ? r.value(0.0, 900.0) : r.value(-0.2, p.thrust_max);
  return v;
}

std::vector<BatchItem> items_of(std::vector<Vehicle>& vs, std::vector<PlantState>& states) {
  std::vector<BatchItem> items;
  for (std::size_t i = 0; i < vs.size(); ++i)
    items.push_back(
        {vs[i].plant.get(), &vs[i].p, vs[i].dist.get(), vs[i].t, vs[i].commanded, vs[i].lambda, &states[i]});
  return items;
}

std::string hex(const PlantState& s) {
  std::ostringstream o;
  o << std::hexfloat;
  for (int i = 0; i < kStates; ++i) o << s[i] << ' ';
  return o.str();
}

/// Whether the batch gave the scalar step's bits for every vehicle (compared as bytes).
::testing::AssertionResult same_bits(const std::vector<PlantState>& batch,
                                     const std::vector<PlantState>& scalar) {
  for (std::size_t i = 0; i < batch.size(); ++i)
    if (std::memcmp(batch[i].data(), scalar[i].data(), sizeof(double) * kStates) != 0)
      return ::testing::AssertionFailure()
             << "vehicle " << i << "\n batch  " << hex(batch[i]) << "\n scalar " << hex(scalar[i]);
  return ::testing::AssertionSuccess();
}

std::vector<BatchWidth> widths() {
  std::vector<BatchWidth> w{BatchWidth::best, BatchWidth::portable};
  for (BatchWidth x : {BatchWidth::avx2, BatchWidth::avx512})
    if (batch_width_available(x)) w.push_back(x);
  return w;
}

/// One step of n vehicles by step_batch at `width` against n scalar steps.
::testing::AssertionResult one_step(std::vector<Vehicle>& vs, double h, BatchWidth width) {
  std::vector<PlantState> batch, scalar;
  for (const Vehicle& v : vs) {
    batch.push_back(v.s);
    scalar.push_back(v.plant->step(v.t, h, v.s, v.commanded, v.lambda, v.p, *v.dist));
  }
  const std::vector<BatchItem> items = items_of(vs, batch);
  step_batch(h, items, width);
  return same_bits(batch, scalar);
}

TEST(PlantBatch, VectorisableIsTheThrustModelWithoutTheAir) {
  PlantParams p;
  EXPECT_TRUE(batch_vectorisable(p));
  p.motor_tau = 0.03;
  EXPECT_TRUE(batch_vectorisable(p));
  Random r(1);
  for (Mode m : kModes)
    EXPECT_EQ(batch_vectorisable(make_vehicle(r, m).p), m == Mode::thrust || m == Mode::thrust_lag)
        << static_cast<int>(m);
  EXPECT_EQ(batch_lanes(BatchWidth::portable), 2);
  EXPECT_GE(batch_lanes(BatchWidth::best), 2);
}

TEST(PlantBatch, EveryBatchSizeOfMixedVehiclesMatchesTheScalarStepBitForBit) {
  Random r(2);
  for (BatchWidth width : widths())
    for (int n = 1; n <= 17; ++n)
      for (int rep = 0; rep < 4; ++rep) {
        std::vector<Vehicle> vs;
        for (int i = 0; i < n; ++i) vs.push_back(make_vehicle(r, kModes[r.pick(0, 7)]));
        ASSERT_TRUE(one_step(vs, r.coin() ? 1e-3 : r(1e-4, 2e-2), width))
            << "width " << static_cast<int>(width) << ", n " << n;
      }
}

TEST(PlantBatch, EachRotorModeAloneMatchesTheScalarStepBitForBit) {
  Random r(3);
  for (BatchWidth width : widths())
    for (Mode m : kModes)
      for (int n : {1, 2, 3, 4, 5, 7, 8, 9, 16, 17}) {
        std::vector<Vehicle> vs;
        for (int i = 0; i < n; ++i) vs.push_back(make_vehicle(r, m));
        ASSERT_TRUE(one_step(vs, 1e-3, width)) << "mode " << static_cast<int>(m) << ", n " << n;
      }
}

TEST(PlantBatch, SameVehicleInEveryLaneGivesItsScalarStep) {
  // One vehicle's inputs in several lanes of a group: the lanes do not mix.
  Random r(4);
  for (Mode m : {Mode::thrust, Mode::thrust_lag}) {
    Vehicle v = make_vehicle(r, m);
    std::vector<Vehicle> vs;
    for (int i = 0; i < 11; ++i) {
      Vehicle c = make_vehicle(r, m);
      c.p = v.p;
      c.plant = std::make_unique<OctorotorPlant>(c.p);
      c.s = v.s;
      c.s[kZ] += i;  // only the height differs
      vs.push_back(std::move(c));
    }
    for (BatchWidth width : widths()) ASSERT_TRUE(one_step(vs, 1e-3, width));
  }
}

TEST(PlantBatch, TwoThousandStepsInARowStayBitForBitTheScalarTrajectory) {
  Random r(5);
  std::vector<Vehicle> vs;
  for (int i = 0; i < 13; ++i) {
    // Mostly the vector path's vehicles, near hover so that the flight stays bounded.
    Vehicle v = make_vehicle(r, i % 5 == 4 ? kModes[2 + i % 6] : (i % 2 ? Mode::thrust_lag : Mode::thrust));
    v.s.head<kRigidBodyStates>() *= 0.1;
    v.p.rotational_drag = RotationalDrag::signed_;  // the paper's φ̇² runs away without a controller
    v.lambda = Thrusts::Ones();
    v.t = 0.0;
    vs.push_back(std::move(v));
  }
  const double h = 1e-3;
  for (BatchWidth width : widths()) {
    std::vector<PlantState> batch, scalar;
    for (const Vehicle& v : vs) batch.push_back(v.s), scalar.push_back(v.s);
    std::vector<BatchItem> items = items_of(vs, batch);
    for (int k = 0; k < 2000; ++k) {
      for (std::size_t i = 0; i < vs.size(); ++i) {
        Vehicle& v = vs[i];
        const double t = k * h;
        // A command that changes every step, near hover, the same for both.
        for (int j = 0; j < kRotors; ++j)
          items[i].commanded[j] = v.p.mass * v.p.g / 8.0 * (1.0 + 0.02 * std::sin(0.01 * k + i + j));
        items[i].t = t;
        scalar[i] = v.plant->step(t, h, scalar[i], items[i].commanded, v.lambda, v.p, *v.dist);
      }
      step_batch(h, items, width);
      ASSERT_TRUE(same_bits(batch, scalar)) << "width " << static_cast<int>(width) << ", step " << k;
    }
    for (std::size_t i = 0; i < batch.size(); ++i)
      ASSERT_TRUE(batch[i].allFinite()) << i << ' ' << hex(batch[i]);
  }
}

/// Remembers the times it was asked at.
struct RecordingSource final : DisturbanceSource {
  mutable std::vector<double> times;
  DisturbanceSample at(double t) const override {
    times.push_back(t);
    DisturbanceSample d;
    d.wind = Vec3(t, -t, 0.5 * t);
    return d;
  }
};

TEST(PlantBatch, EachDisturbanceIsAskedAtTheScalarStepsTimesInItsOrder) {
  Random r(6);
  for (BatchWidth width : widths()) {
    std::vector<Vehicle> vs;
    std::vector<const RecordingSource*> sources;
    for (int i = 0; i < 11; ++i) {
      Vehicle v = make_vehicle(r, kModes[i % 3]);
      auto source = std::make_unique<RecordingSource>();
      sources.push_back(source.get());
      v.dist = std::move(source);
      vs.push_back(std::move(v));
    }
    std::vector<std::vector<double>> scalar_times;
    for (const Vehicle& v : vs) {
      v.plant->step(v.t, 1e-3, v.s, v.commanded, v.lambda, v.p, *v.dist);
      scalar_times.push_back(sources[scalar_times.size()]->times);
      sources[scalar_times.size() - 1]->times.clear();
    }
    ASSERT_TRUE(one_step(vs, 1e-3, width));  // steps each scalar once more, then the batch
    for (std::size_t i = 0; i < vs.size(); ++i) {
      std::vector<double> twice = scalar_times[i];
      twice.insert(twice.end(), scalar_times[i].begin(), scalar_times[i].end());
      EXPECT_EQ(sources[i]->times, twice) << "vehicle " << i;
    }
  }
}

TEST(PlantBatch, AnEmptyBatchDoesNothing) {
  EXPECT_NO_THROW(step_batch(1e-3, std::span<const BatchItem>{}));
}

}  // namespace
}  // namespace octosim::sim
