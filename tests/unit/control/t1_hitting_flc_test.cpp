#include "control/fuzzy/t1_hitting_flc.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <stdexcept>

namespace octosim::control {
namespace {

constexpr double kTol = 1e-15;

double sat(double v) {
  return std::clamp(v, -1.0, 1.0);
}

TEST(T1HittingFlcTest, EqualsSaturationOnADenseGrid) {
  for (double beta : {0.5, 0.01, 3.0}) {
    const T1HittingFlc flc(beta);
    for (double s = -4.0 * beta; s <= 4.0 * beta; s += beta / 200.0) {
      EXPECT_NEAR(flc.output(s), sat(s / beta), kTol) << "beta=" << beta << " s=" << s;
    }
  }
}

TEST(T1HittingFlcTest, EqualsSaturationOnRandomInputs) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  const T1HittingFlc flc(0.5);
  for (int n = 0; n < 10000; ++n) {
    const double s = u(rng);
    EXPECT_NEAR(flc.output(s), sat(s / 0.5), kTol) << s;
  }
}

TEST(T1HittingFlcTest, OddAndSaturated) {
  const T1HittingFlc flc(0.5);
  EXPECT_EQ(flc.output(0.0), 0.0);
  EXPECT_EQ(flc.output(0.5), 1.0);
  EXPECT_EQ(flc.output(-0.5), -1.0);
  EXPECT_EQ(flc.output(1e300), 1.0);
  EXPECT_EQ(flc.output(-1e300), -1.0);
  EXPECT_DOUBLE_EQ(flc.output(0.2), -flc.output(-0.2));
}

TEST(T1HittingFlcTest, RejectsNonPositiveWidth) {
  EXPECT_THROW(T1HittingFlc(0.0), std::invalid_argument);
  EXPECT_THROW(T1HittingFlc(-1.0), std::invalid_argument);
}

}  // namespace
}  // namespace octosim::control
