#include "control/smc_subsystem.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

#include "control/nominal_model.hpp"

namespace octosim::control {
namespace {

constexpr double kTol = 1e-12;

class SmcSubsystemTest : public ::testing::Test {
 protected:
  SubsystemInput input(double e, double e_dot) {
    SubsystemInput in;
    in.e = e;
    in.e_dot = e_dot;
    in.yd_ddot = 0.3;
    in.measurement = &m_;
    in.u3 = 16.0;
    return in;
  }
  Measurement m_ = [] {
    Measurement m;
    m.v = {0, 0, 0, 0, 0, 0, 0.1, 0.4, 0.05, -0.6, 0.0, 0.9};
    return m;
  }();
  SmcAxisConfig config_{6.0, 2.0, 0.5};
  Prior prior_;
};

TEST_F(SmcSubsystemTest, SaturatedLawOnTheNominalModel) {
  for (Axis a : {Axis::x, Axis::z, Axis::phi, Axis::psi}) {
    SmcSubsystem smc(a, config_, Switching::sat, prior_);
    for (double e : {-1.0, -0.01, 0.0, 0.03, 2.0}) {
      const SubsystemInput in = input(e, 0.1);
      const SubsystemOutput out = smc.compute(in);
      const NominalTerms n = nominal_terms(a, m_, 16.0, prior_);
      const double s = 0.1 + 6.0 * e;
      EXPECT_NEAR(out.s, s, kTol);
      EXPECT_NEAR(out.u, (-6.0 * 0.1 - n.f + 0.3 - 2.0 * std::clamp(s / 0.5, -1.0, 1.0)) / n.g, kTol);
      EXPECT_EQ(out.f_hat, n.f);
      EXPECT_EQ(out.g_hat, n.g);
    }
  }
}

TEST_F(SmcSubsystemTest, SignLawSwitchesFullyAtAnyNonZeroS) {
  SmcSubsystem smc(Axis::theta, config_, Switching::sign, prior_);
  const NominalTerms n = nominal_terms(Axis::theta, m_, 16.0, prior_);
  const double base = (-6.0 * 0.0 - n.f + 0.3) / n.g;
  EXPECT_NEAR(smc.compute(input(1e-6, 0.0)).u, base - 2.0 / n.g, kTol);
  EXPECT_NEAR(smc.compute(input(-1e-6, 0.0)).u, base + 2.0 / n.g, kTol);
  EXPECT_NEAR(smc.compute(input(0.0, 0.0)).u, base, kTol);
  EXPECT_FALSE(smc.has_estimates());
}

TEST_F(SmcSubsystemTest, RejectsImpossibleParameters) {
  EXPECT_THROW(SmcSubsystem(Axis::x, SmcAxisConfig{0.0, 1.0, 0.5}, Switching::sat, prior_),
               std::invalid_argument);
  EXPECT_THROW(SmcSubsystem(Axis::x, SmcAxisConfig{1.0, -1.0, 0.5}, Switching::sat, prior_),
               std::invalid_argument);
  EXPECT_THROW(SmcSubsystem(Axis::x, SmcAxisConfig{1.0, 1.0, 0.0}, Switching::sat, prior_),
               std::invalid_argument);
}

}  // namespace
}  // namespace octosim::control
