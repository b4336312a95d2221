#include "control/fuzzy/gaussian_it2_mf.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace octosim::control {
namespace {

constexpr double kTol = 1e-14;

double gaussian(double x, double c, double sigma) {
  return std::exp(-0.5 * std::pow((x - c) / sigma, 2));
}

class GaussianIt2MfTest : public ::testing::Test {
 protected:
  static double lower(const GaussianIt2Mf& mf, double x) { return mf.membership(x).lower; }
  static double upper(const GaussianIt2Mf& mf, double x) { return mf.membership(x).upper; }
  static constexpr double kC = 0.4, kSigma = 0.7, kDelta = 0.2;
};

TEST_F(GaussianIt2MfTest, ScaledIsThePapersEq21) {
  const GaussianIt2Mf mf(kC, kSigma, Footprint{Fou::scaled, kDelta, false});
  for (double x = -3.0; x <= 3.0; x += 0.05) {
    EXPECT_NEAR(upper(mf, x), gaussian(x, kC, kSigma), kTol);
    EXPECT_NEAR(lower(mf, x), 0.8 * gaussian(x, kC, kSigma), kTol);
  }
  EXPECT_DOUBLE_EQ(upper(mf, kC), 1.0);
}

TEST_F(GaussianIt2MfTest, UncertainSigmaBracketsTheNominalWidth) {
  const GaussianIt2Mf mf(kC, kSigma, Footprint{Fou::uncertain_sigma, kDelta, false});
  for (double x = -3.0; x <= 3.0; x += 0.05) {
    EXPECT_NEAR(upper(mf, x), gaussian(x, kC, kSigma * (1 + kDelta)), kTol);
    EXPECT_NEAR(lower(mf, x), gaussian(x, kC, kSigma * (1 - kDelta)), kTol);
  }
  EXPECT_DOUBLE_EQ(lower(mf, kC), 1.0);  // no height loss at the centre, unlike `scaled`
}

TEST_F(GaussianIt2MfTest, UncertainMeanIsFlatBetweenTheCentres) {
  const GaussianIt2Mf mf(kC, kSigma, Footprint{Fou::uncertain_mean, kDelta, false});
  const double c1 = kC - kDelta * kSigma, c2 = kC + kDelta * kSigma;
  for (double x = -3.0; x <= 3.0; x += 0.01) {
    const double g1 = gaussian(x, c1, kSigma), g2 = gaussian(x, c2, kSigma);
    const double expected_upper = x < c1 ? g1 : (x > c2 ? g2 : 1.0);
    EXPECT_NEAR(upper(mf, x), expected_upper, kTol) << x;
    EXPECT_NEAR(lower(mf, x), std::min(g1, g2), kTol) << x;
  }
}

TEST_F(GaussianIt2MfTest, TypeOneHasNoFootprint) {
  for (Fou fou : {Fou::scaled, Fou::uncertain_sigma, Fou::uncertain_mean}) {
    const GaussianIt2Mf mf(kC, kSigma, Footprint{fou, kDelta, true});
    for (double x = -3.0; x <= 3.0; x += 0.1) {
      const Membership mu = mf.membership(x);
      EXPECT_EQ(mu.lower, mu.upper);
      EXPECT_NEAR(mu.upper, gaussian(x, kC, kSigma), kTol);
    }
  }
}

TEST_F(GaussianIt2MfTest, LowerNeverExceedsUpper) {
  for (Fou fou : {Fou::scaled, Fou::uncertain_sigma, Fou::uncertain_mean}) {
    const GaussianIt2Mf mf(kC, kSigma, Footprint{fou, 0.5, false});
    for (double x = -10.0; x <= 10.0; x += 0.01) {
      const LogMembership mu = mf.log_membership(x);
      EXPECT_LE(mu.lower, mu.upper) << x;
      EXPECT_LE(mu.lower_height, 1.0);
    }
  }
}

TEST_F(GaussianIt2MfTest, LogsStayFiniteFarFromTheCentre) {
  // exp() of these underflows to 0; the logs keep the information the FLS needs.
  for (Fou fou : {Fou::scaled, Fou::uncertain_sigma, Fou::uncertain_mean}) {
    const GaussianIt2Mf mf(kC, kSigma, Footprint{fou, kDelta, false});
    const LogMembership mu = mf.log_membership(1e6);
    EXPECT_TRUE(std::isfinite(mu.lower));
    EXPECT_TRUE(std::isfinite(mu.upper));
    EXPECT_LT(mu.upper, -1e11);
  }
}

TEST_F(GaussianIt2MfTest, RejectsImpossibleParameters) {
  EXPECT_THROW(GaussianIt2Mf(0.0, 0.0, Footprint{}), std::invalid_argument);
  EXPECT_THROW(GaussianIt2Mf(0.0, -1.0, Footprint{}), std::invalid_argument);
  EXPECT_THROW(GaussianIt2Mf(NAN, 1.0, Footprint{}), std::invalid_argument);
  EXPECT_THROW(GaussianIt2Mf(0.0, 1.0, Footprint{Fou::uncertain_sigma, 1.0, false}), std::invalid_argument);
  EXPECT_THROW(GaussianIt2Mf(0.0, 1.0, Footprint{Fou::uncertain_sigma, -0.1, false}), std::invalid_argument);
  EXPECT_THROW(GaussianIt2Mf(0.0, 1.0, Footprint{Fou::uncertain_mean, -0.1, false}), std::invalid_argument);
  EXPECT_NO_THROW(GaussianIt2Mf(0.0, 1.0, Footprint{Fou::uncertain_mean, 2.0, false}));
}

}  // namespace
}  // namespace octosim::control
