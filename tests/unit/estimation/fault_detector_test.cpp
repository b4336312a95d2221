// The fault detector alone, on synthetic rates (no plant, no controller): the body rates a loss
// produces are integrated from the same mixer (49) the detector predicts with.
#include "estimation/fault_detector.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace octosim::estimation {
namespace {

constexpr double kDt = 1e-3;
constexpr double kMass = 1.6, kG = 9.81;
constexpr double kIx = 4.2e-2, kIy = 4.2e-2, kIz = 7.5e-2;
constexpr double kHover = kMass * kG / 8.0;  // 1.962 N per rotor

/// A of (49) for l = 0.23 m, κ = K_d / K_p of Table 2 (restated here: the estimation layer does not
/// see sim's builder).
Mixer mixer() {
  const double k = std::sqrt(2.0) / 2.0 * 0.23, kappa = 3.2320e-7 / 2.9842e-5;
  Mixer a;
  a << 1, 1, 1, 1, 1, 1, 1, 1,                                     // u3
      -k, -k, -k, -k, k, k, k, k,                                  // u4
      -k, -k, k, k, k, k, -k, -k,                                  // u5
      -kappa, kappa, kappa, -kappa, -kappa, kappa, kappa, -kappa;  // u6
  return a;
}

/// The torque channels of (47) with the prior's inertias (times `inertia_scale` for the plant),
/// stepped by forward Euler, a disturbance d(t) [rad/s²] and an optional gyro noise; the detector's
/// decisions are passed to the "allocator" (its known λ̂), as the engine does.
struct Flight {
  explicit Flight(FdiConfig c = {}, const RotorAirModel* air_model = nullptr) : config(c), air(air_model) {}
  FdiConfig config;
  const RotorAirModel* air;  // the plant's and the detector's, when not null
  FaultDetector fdi{config, mixer(), Eigen::Vector3d(kIx, kIy, kIz), kDt, air};
  Mixer a = mixer();
  RotorVector lambda = RotorVector::Ones();  // the true effectiveness
  RotorVector known = RotorVector::Ones();   // what the allocator believes
  RotorVector thrust = RotorVector::Constant(kHover);
  double inertia_scale = 1.0;
  double noise = 0.0;  // σ of the rate per sample [rad/s]
  // [s] the rotors' first-order lag, integrated here by forward Euler over 20 substeps (not the
  // detector's exact discretisation); 0: the commanded thrust at once
  double motor_tau = 0.0;
  RotorVector rotor = RotorVector::Constant(kHover);  // the lagged rotors' thrusts
  Eigen::Vector3d rates = Eigen::Vector3d::Zero();
  std::mt19937_64 rng{7};
  std::normal_distribution<double> n01{0.0, 1.0};
  int detections = 0, refinements = 0;
  int first_rotor = -1;
  double first_t = -1.0;

  /// Flies until t_end; `before(t)` may change lambda, thrust or the disturbance first.
  template <class F>
  void fly(double t_end, F before) {
    for (long long k = 0; k * kDt < t_end; ++k) {
      const double t = k * kDt;
      Eigen::Vector3d d = Eigen::Vector3d::Zero();
      before(t, d);
      Eigen::Vector3d measured = rates;
      for (int i = 0; i < 3; ++i) measured[i] += noise * n01(rng);
      const FdiDecision out = fdi.step(measured, thrust, known);
      if (out.kind != FdiDecision::Kind::none) {
        known[out.rotor] = out.lambda_hat;
        if (out.kind == FdiDecision::Kind::detected) {
          if (++detections == 1) first_rotor = out.rotor, first_t = t;
        } else {
          ++refinements;
        }
      }
      // (47): the true plant's accelerations over the coming period, from the applied thrusts.
      const double ix = kIx * inertia_scale, iy = kIy * inertia_scale, iz = kIz * inertia_scale;
      const auto acc = [&](const RotorVector& applied) {
        RotorVector free_air = lambda.cwiseProduct(applied), thrust_in_air = free_air;
        if (air) {
          for (int j = 0; j < kFdiRotors; j += 2) {
            double fu = 1.0, fl = 1.0;
            air->pair_factors(free_air[j], free_air[j + 1], fu, fl);
            thrust_in_air[j] *= fu;
            thrust_in_air[j + 1] *= fl;
          }
        }
        Eigen::Vector4d u = a * thrust_in_air;
        u[3] = a.row(3).dot(free_air);  // the motors' torque follows the free-air thrust
        return Eigen::Vector3d((iy - iz) / ix * rates[1] * rates[2] + u[1] / ix + d[0],
                               (iz - ix) / iy * rates[0] * rates[2] + u[2] / iy + d[1],
                               (ix - iy) / iz * rates[0] * rates[1] + u[3] / iz + d[2]);
      };
      if (motor_tau > 0.0) {
        constexpr int kSub = 20;
        for (int i = 0; i < kSub; ++i) {
          rotor += (thrust - rotor) * (kDt / kSub / motor_tau);
          rates += acc(rotor) * (kDt / kSub);
        }
      } else {
        rates += acc(thrust) * kDt;
      }
    }
  }
  void fly(double t_end) {
    fly(t_end, [](double, Eigen::Vector3d&) {});
  }
};

// The BMI088's white noise through the control period: 2.443e-4 rad/s/√Hz / √(1 ms).
constexpr double kGyroNoise = 2.443e-4 / 0.0316227766;

TEST(FaultDetectorTest, AHealthyVehicleNeverDetectsEvenWithGyroNoise) {
  Flight f;
  f.noise = kGyroNoise;
  f.fly(60.0);
  EXPECT_EQ(f.detections, 0);
  EXPECT_LT(f.fdi.residual().norm(), 0.5);
}

/// A flight with the gyro's noise whose rotor `rotor` falls to `lambda` at 1 s, flown to 1.5 s.
Flight lose_rotor_at_one_second(int rotor, double lambda, const RotorAirModel* air = nullptr) {
  Flight f({}, air);
  f.noise = kGyroNoise;
  f.fly(1.5, [&](double t, Eigen::Vector3d&) {
    if (t >= 1.0) f.lambda[rotor] = lambda;
  });
  return f;
}

/// One detection, of `rotor`, within a quarter second of its loss at 1 s.
void expect_isolated_once(const Flight& f, int rotor, const std::string& what) {
  EXPECT_EQ(f.detections, 1) << what;
  EXPECT_EQ(f.first_rotor, rotor) << what;
  EXPECT_GT(f.first_t, 1.0) << what;
  EXPECT_LT(f.first_t, 1.0 + 0.25) << what;
}

/// Every rotor but `rotor` still believed whole.
void expect_others_whole(const Flight& f, int rotor, const std::string& what) {
  for (int j = 0; j < kFdiRotors; ++j) {
    if (j != rotor) {
      EXPECT_EQ(f.known[j], 1.0) << what;
    }
  }
}

TEST(FaultDetectorTest, ALostRotorIsIsolatedAndItsLossEstimatedForEachRotor) {
  for (double lambda : {0.0, 0.5}) {
    for (int rotor = 0; rotor < kFdiRotors; ++rotor) {
      const Flight f = lose_rotor_at_one_second(rotor, lambda);
      const std::string what = "rotor " + std::to_string(rotor + 1) + ", λ = " + std::to_string(lambda);
      expect_isolated_once(f, rotor, what);
      EXPECT_EQ(f.refinements, 1) << what;
      EXPECT_NEAR(f.known[rotor], lambda, 0.05) << what;
      expect_others_whole(f, rotor, what);
    }
  }
}

TEST(FaultDetectorTest, TheRefinementCorrectsTheEstimateTakenWhileTheFilterRose) {
  Flight f;
  f.fly(1.5, [&](double t, Eigen::Vector3d&) {
    if (t >= 1.0) f.lambda[2] = 0.0;
  });
  ASSERT_EQ(f.refinements, 1);
  EXPECT_NEAR(f.known[2], 0.0, 0.02);
  // Once told, the prediction holds the loss: nothing is left unexplained.
  EXPECT_LT(f.fdi.residual().norm(), 0.05);
}

TEST(FaultDetectorTest, AThrustChannelChangeDoesNotDetect) {
  // The controller's answer to a heavier vehicle: every rotor 1.5× (the torques stay balanced).
  Flight f;
  f.noise = kGyroNoise;
  f.fly(5.0, [&](double t, Eigen::Vector3d&) {
    if (t >= 1.0) f.thrust.setConstant(1.5 * kHover);
  });
  EXPECT_EQ(f.detections, 0);
}

TEST(FaultDetectorTest, ThePapersTorqueDisturbanceAndInertiaStepDoNotDetect) {
  // d_i = 0.1 W_i of (88) at its largest (≈ 0.094 rad/s²) and moving, the +75 % inertia the prior
  // does not know, and the controller commanding roll, pitch and yaw torques of several rad/s².
  Flight f;
  f.noise = kGyroNoise;
  f.inertia_scale = 1.75;
  const Mixer a = mixer();
  f.fly(30.0, [&](double t, Eigen::Vector3d& d) {
    for (int i = 0; i < 3; ++i) d[i] = 0.094 * std::sin(t / 2.0 + i);
    // u = (u3, u4, u5, u6): hover thrust and sinusoidal moments of 1.5 rad/s² × the prior inertia.
    const Eigen::Vector4d u(kMass * kG, 1.5 * kIx * std::sin(3.0 * t), 1.5 * kIy * std::cos(2.0 * t),
                            0.5 * kIz * std::sin(t));
    f.thrust = a.transpose() * (a * a.transpose()).inverse() * u;
  });
  EXPECT_EQ(f.detections, 0);
}

TEST(FaultDetectorTest, AFaultTheAllocatorIsToldOfLeavesNoResidual) {
  Flight f;
  f.fly(2.0, [&](double t, Eigen::Vector3d&) {
    if (t >= 1.0) f.lambda[4] = f.known[4] = 0.0;
  });
  EXPECT_EQ(f.detections, 0);
  EXPECT_LT(f.fdi.residual().norm(), 1e-9);
}

/// A hovering vehicle whose rotors lag by 30 ms, from rest, behind a command that chatters as the
/// controller's hitting terms make it on the EKF's states: roll and pitch torques of ±2.3 rad/s²
/// switching sign at random (every 20 ms on average), and every rotor ±0.05 N of white noise.
Flight chattering_lagged_flight(double prior) {
  FdiConfig c;
  c.motor_tau_prior = prior;
  Flight f(c);
  f.noise = kGyroNoise;
  f.motor_tau = 0.03;
  f.rotor.setZero();
  return f;
}

template <class Loss>
void fly_chattering(Flight& f, double t_end, Loss loss) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  std::bernoulli_distribution flip(0.05);
  double roll = 1.0, pitch = 1.0;
  // The signs of each rotor's roll and pitch arm in (49).
  constexpr double kRoll[kFdiRotors] = {-1, -1, -1, -1, 1, 1, 1, 1};
  constexpr double kPitch[kFdiRotors] = {-1, -1, 1, 1, 1, 1, -1, -1};
  f.fly(t_end, [&](double t, Eigen::Vector3d&) {
    if (flip(rng)) roll = -roll;
    if (flip(rng)) pitch = -pitch;
    for (int k = 0; k < kFdiRotors; ++k)
      f.thrust[k] = kHover + 0.075 * (roll * kRoll[k] + pitch * kPitch[k]) + u(rng);
    loss(t);
  });
}

TEST(FaultDetectorTest, AChatteringCommandThroughAMotorLagIsPredictedWithTheLagPrior) {
  Flight lagged = chattering_lagged_flight(0.03);
  fly_chattering(lagged, 10.0, [](double) {});
  EXPECT_EQ(lagged.detections, 0);
  EXPECT_LT(lagged.fdi.residual().norm(), 0.5);
  // Predicting from the command as it is, the same flight isolates healthy rotors.
  Flight unaware = chattering_lagged_flight(0.0);
  fly_chattering(unaware, 10.0, [](double) {});
  EXPECT_GT(unaware.detections, 0);
}

TEST(FaultDetectorTest, ALostRotorBehindAMotorLagIsIsolatedForEachRotor) {
  for (int rotor = 0; rotor < kFdiRotors; ++rotor) {
    Flight f = chattering_lagged_flight(0.03);
    fly_chattering(f, 1.6, [&](double t) {
      if (t >= 1.0) f.lambda[rotor] = 0.0;
    });
    const std::string what = "rotor " + std::to_string(rotor + 1);
    expect_isolated_once(f, rotor, what);
    EXPECT_EQ(f.refinements, 1) << what;
    EXPECT_NEAR(f.known[rotor], 0.0, 0.05) << what;
  }
}

/// A made-up coaxial air, not sim's closure (this layer does not see it), with its shape: the
/// lower rotor loses up to 26 % in the upper's wake, whose speed goes as the square root of the
/// upper's thrust, so most of it at the first part of the upper's thrust; the upper loses up to
/// 10 % to the lower's suction, the same way.
struct ToyCoaxialAir final : RotorAirModel {
  void pair_factors(double upper, double lower, double& upper_factor, double& lower_factor) const override {
    const auto share = [](double a, double b) {
      return b > 0.0 ? std::sqrt(std::clamp(a / b, 0.0, 1.0)) : 1.0;
    };
    lower_factor = 1.0 - 0.26 * share(upper, lower);
    upper_factor = 1.0 - 0.10 * share(lower, upper);
  }
};

TEST(FaultDetectorTest, UnderTheCoaxialAirALostRotorIsIsolatedOnceWithTheAirsModel) {
  const ToyCoaxialAir air;
  for (double lambda : {0.0, 0.5}) {
    for (int rotor = 0; rotor < kFdiRotors; ++rotor) {
      const Flight f = lose_rotor_at_one_second(rotor, lambda, &air);
      const std::string what = "rotor " + std::to_string(rotor + 1) + ", λ = " + std::to_string(lambda);
      expect_isolated_once(f, rotor, what);
      // 0.1 for a whole loss: with the wake's square root, an upper rotor left at λ 0.1 gives
      // about the roll and pitch its partner loses to that rotor's wake (0.09 against 0.08 of a
      // hover thrust), so the pair's wrench hardly tells 0.1 from 0 (engine/fault_detection_air_test
      // holds sim's own closure to 0.05).
      EXPECT_NEAR(f.known[rotor], lambda, lambda == 0.0 ? 0.1 : 0.05) << what;
      expect_others_whole(f, rotor, what);
      // The prediction through the air now holds the loss and the partner's gain: nothing left.
      EXPECT_LT(f.fdi.residual().norm(), 0.3) << what;
    }
  }
}

TEST(FaultDetectorTest, UnderTheCoaxialAirWithoutItsModelAWholeLossIsMisjudged) {
  // The same plant, the detector predicting each rotor alone (the prior's factors folded into
  // `known`, as the allocator's belief gives them at equal commands): a rotor lost whole frees
  // its partner from the wake, which the detector takes for a smaller loss, or for another.
  const ToyCoaxialAir air;
  double fu = 1.0, fl = 1.0;
  air.pair_factors(kHover, kHover, fu, fl);
  int misjudged = 0;
  for (int rotor = 0; rotor < kFdiRotors; ++rotor) {
    Flight blind;      // its detector built without the air's model
    blind.air = &air;  // its plant with the air
    blind.noise = kGyroNoise;
    for (int j = 0; j < kFdiRotors; ++j) blind.known[j] = j % 2 == 0 ? fu : fl;
    blind.fly(1.5, [&](double t, Eigen::Vector3d&) {
      if (t >= 1.0) blind.lambda[rotor] = 0.0;
    });
    if (blind.detections != 1 || blind.first_rotor != rotor || blind.known[rotor] > 0.05) ++misjudged;
  }
  EXPECT_GT(misjudged, 0);
}

TEST(FaultDetectorTest, ImpossibleParametersThrow) {
  FdiConfig c;
  EXPECT_THROW(FaultDetector(c, mixer(), Eigen::Vector3d(0.0, kIy, kIz), kDt), std::invalid_argument);
  EXPECT_THROW(FaultDetector(c, mixer(), Eigen::Vector3d(kIx, kIy, kIz), 0.0), std::invalid_argument);
  c.bandwidth = 2000.0;  // bandwidth × dt = 2
  EXPECT_THROW(FaultDetector(c, mixer(), Eigen::Vector3d(kIx, kIy, kIz), kDt), std::invalid_argument);
  c = FdiConfig{};
  c.motor_tau_prior = -0.01;
  EXPECT_THROW(FaultDetector(c, mixer(), Eigen::Vector3d(kIx, kIy, kIz), kDt), std::invalid_argument);
}

}  // namespace
}  // namespace octosim::estimation
