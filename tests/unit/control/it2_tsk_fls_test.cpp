#include "control/fuzzy/it2_tsk_fls.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace octosim::control {
namespace {

constexpr double kTol = 1e-13;

class It2TskFlsTest : public ::testing::Test {
 protected:
  static double mu(const GaussianIt2Mf& mf, double x, bool upper) {
    const Membership m = mf.membership(x);
    return upper ? m.upper : m.lower;
  }
  FiringIntervals f_;
};

TEST_F(It2TskFlsTest, GridCentresAndWidths) {
  const It2TskFls fls({3.0, 2.0}, Footprint{});
  for (std::size_t i = 0; i < It2TskFls::kSetsPerInput; ++i) {
    EXPECT_NEAR(fls.set(0, i).centre(), -3.0 + 1.0 * static_cast<double>(i), kTol);
    EXPECT_NEAR(fls.set(1, i).centre(), -2.0 + (2.0 / 3.0) * static_cast<double>(i), kTol);
    EXPECT_NEAR(fls.set(0, i).sigma(), 1.0, kTol);
    EXPECT_NEAR(fls.set(1, i).sigma(), 2.0 / 3.0, kTol);
  }
  // Neighbours cross at exp(−1/8) ≈ 0.88 (§5).
  EXPECT_NEAR(mu(fls.set(0, 3), 0.5, true), std::exp(-0.125), kTol);
  EXPECT_NEAR(mu(fls.set(0, 4), 0.5, true), std::exp(-0.125), kTol);
}

TEST_F(It2TskFlsTest, FiringIsTheProductOfMemberships) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  for (Fou fou : {Fou::scaled, Fou::uncertain_sigma, Fou::uncertain_mean}) {
    const It2TskFls fls({3.0, 2.0}, Footprint{fou, 0.2, false});
    for (int n = 0; n < 200; ++n) {
      const double x1 = u(rng), x2 = u(rng);
      fls.fire(x1, x2, f_);
      ASSERT_EQ(f_.size, 49u);
      // Expected: (23) computed directly, then divided by the largest upper firing.
      std::array<double, 49> up{}, lo{};
      double largest = 0.0;
      for (std::size_t i = 0; i < 7; ++i) {
        for (std::size_t j = 0; j < 7; ++j) {
          up[7 * i + j] = mu(fls.set(0, i), x1, true) * mu(fls.set(1, j), x2, true);
          lo[7 * i + j] = mu(fls.set(0, i), x1, false) * mu(fls.set(1, j), x2, false);
          largest = std::max(largest, up[7 * i + j]);
        }
      }
      for (std::size_t l = 0; l < 49; ++l) {
        // Inputs within ±4 keep every factor far above the 1e-150 cut.
        EXPECT_NEAR(f_.upper[l], up[l] / largest, kTol) << l;
        EXPECT_NEAR(f_.lower[l], lo[l] / largest, kTol) << l;
        EXPECT_LE(f_.lower[l], f_.upper[l]);
      }
    }
  }
}

TEST_F(It2TskFlsTest, PaperFootprintGivesLowerFiring064TimesUpper) {
  const It2TskFls fls({0.6, 3.0}, Footprint{Fou::scaled, 0.2, false});
  fls.fire(0.13, -1.1, f_);
  // (0.8 a)(0.8 b) against 0.64 ab: equal to rounding.
  for (std::size_t l = 0; l < 49; ++l) EXPECT_NEAR(f_.lower[l], 0.64 * f_.upper[l], 1e-15 * f_.upper[l]) << l;
}

TEST_F(It2TskFlsTest, InputsFarFromEveryCentreStillFireTheNearestRule) {
  // exp() of the raw exponents would be 0 for all 49 rules at these inputs.
  for (Fou fou : {Fou::scaled, Fou::uncertain_sigma, Fou::uncertain_mean}) {
    const It2TskFls fls({3.0, 2.0}, Footprint{fou, 0.2, false});
    fls.fire(1e5, -3e4, f_);
    // The corner rule: largest centre of input 1 (i = 6), smallest of input 2 (j = 0).
    EXPECT_EQ(f_.upper[6 * 7 + 0], 1.0);
    // `scaled` keeps its lower firing; the other footprints' narrower lower MFs are e^−1e9 of
    // the upper this far out, which is 0.
    if (fou == Fou::scaled) {
      EXPECT_DOUBLE_EQ(f_.lower[6 * 7 + 0], 0.64);
    }
    for (std::size_t l = 0; l < 49; ++l) {
      EXPECT_TRUE(std::isfinite(f_.upper[l]));
      EXPECT_LE(f_.lower[l], f_.upper[l]);
    }
  }
}

TEST_F(It2TskFlsTest, FiringsAreZeroOrNormalNumbers) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (Fou fou : {Fou::scaled, Fou::uncertain_sigma, Fou::uncertain_mean}) {
    const It2TskFls fls({3.0, 2.0}, Footprint{fou, 0.2, false});
    for (int n = 0; n < 2000; ++n) {
      const double reach = std::pow(10.0, 4.0 * std::fabs(u(rng)));
      fls.fire(reach * u(rng), reach * u(rng), f_);
      for (std::size_t l = 0; l < 49; ++l) {
        EXPECT_TRUE(f_.upper[l] == 0.0 || f_.upper[l] >= 1e-300) << f_.upper[l];
        EXPECT_TRUE(f_.lower[l] == 0.0 || f_.lower[l] >= 1e-300) << f_.lower[l];
      }
    }
  }
}

TEST_F(It2TskFlsTest, StrongestRuleFiresAtOne) {
  const It2TskFls fls({3.0, 2.0}, Footprint{});
  fls.fire(0.77, 0.31, f_);
  EXPECT_DOUBLE_EQ(*std::max_element(f_.upper.begin(), f_.upper.end()), 1.0);
}

TEST_F(It2TskFlsTest, RejectsNonPositiveRange) {
  EXPECT_THROW(It2TskFls({0.0, 1.0}, Footprint{}), std::invalid_argument);
  EXPECT_THROW(It2TskFls({1.0, -1.0}, Footprint{}), std::invalid_argument);
  EXPECT_THROW(It2TskFls({1.0, INFINITY}, Footprint{}), std::invalid_argument);
}

}  // namespace
}  // namespace octosim::control
