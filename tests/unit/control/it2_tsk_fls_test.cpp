#include "control/fuzzy/it2_tsk_fls.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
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

/// One input's factors of (23) in long double, from the memberships of §5 written out again:
/// the truth the double-precision recurrence is held to. nullopt where a factor sits so close to
/// the e^−345 cut that either side of it is right.
std::optional<std::array<std::array<long double, 7>, 2>> true_factors(const It2TskFls& fls, std::size_t input,
                                                                      double x, const Footprint& fp) {
  std::array<long double, 7> log_upper{}, log_lower{};
  for (std::size_t i = 0; i < 7; ++i) {
    const long double c = fls.set(input, i).centre(), sigma = fls.set(input, i).sigma(), d = x - c;
    long double su = sigma, sl = sigma, height = 1.0L;
    if (!fp.type1 && fp.fou == Fou::scaled) height = 0.8L;
    if (!fp.type1 && fp.fou == Fou::uncertain_sigma)
      su = sigma * (1.0L + fp.delta), sl = sigma * (1.0L - fp.delta);
    log_upper[i] = -0.5L * (d / su) * (d / su);
    log_lower[i] = std::log(height) - 0.5L * (d / sl) * (d / sl);
  }
  const long double largest = *std::max_element(log_upper.begin(), log_upper.end());
  std::array<std::array<long double, 7>, 2> f{};  // [0] lower, [1] upper
  for (std::size_t i = 0; i < 7; ++i) {
    for (int side = 0; side < 2; ++side) {
      const long double lg = side == 1 ? log_upper[i] : log_lower[i];
      const long double shape = lg - largest;
      // The cut is on the Gaussian's exponent; `scaled`'s height 0.8 is applied after it.
      const long double height_free =
          side == 0 && !fp.type1 && fp.fou == Fou::scaled ? shape - std::log(0.8L) : shape;
      if (std::fabs(height_free + 345.0L) < 1e-6L) return std::nullopt;
      f[side][i] = height_free < -345.0L ? 0.0L : std::exp(shape);
    }
  }
  return f;
}

TEST_F(It2TskFlsTest, RecurrenceMatchesTheMembershipsInLongDouble) {
  // fire() evaluates each Gaussian footprint's seven sets by a recurrence from the nearest centre
  // (uncertain_mean, flat-topped, takes one exp() per set and is left out). Inputs on and around
  // the grid, at the midpoints between centres, and out to ten ranges away.
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int compared = 0;
  for (Fou fou : {Fou::scaled, Fou::uncertain_sigma}) {
    for (bool type1 : {false, true}) {
      for (double delta : {0.0, 0.2, 0.6}) {
        const Footprint fp{fou, delta, type1};
        const It2TskFls fls({0.6, 3.0}, fp);
        for (int n = 0; n < 3000; ++n) {
          const double reach = n % 3 == 0 ? 1.5 : std::pow(10.0, std::fabs(u(rng)));
          double x1 = reach * 0.6 * u(rng), x2 = reach * 3.0 * u(rng);
          if (n % 7 == 0) x1 = -0.6 + 0.2 * (static_cast<double>(n % 6) + 0.5);  // a midpoint
          const auto a = true_factors(fls, 0, x1, fp), b = true_factors(fls, 1, x2, fp);
          if (!a || !b) continue;
          fls.fire(x1, x2, f_);
          // exp() of an exponent E known to ~1e-16 |E| is off by that much relatively: a few ulp
          // per unit of exponent.
          const auto tol = [](long double v) { return v == 0.0L ? 0.0L : 2e-15L * (1.0L - std::log(v)) * v; };
          for (std::size_t i = 0; i < 7; ++i) {
            for (std::size_t j = 0; j < 7; ++j) {
              const long double up = (*a)[1][i] * (*b)[1][j], lo = (*a)[0][i] * (*b)[0][j];
              ASSERT_LE(std::fabs(f_.upper[7 * i + j] - up), tol(up))
                  << x1 << " " << x2 << " rule " << 7 * i + j;
              ASSERT_LE(std::fabs(f_.lower[7 * i + j] - lo), tol(lo))
                  << x1 << " " << x2 << " rule " << 7 * i + j;
            }
          }
          ++compared;
        }
      }
    }
  }
  EXPECT_GT(compared, 2 * 2 * 3 * 2900);
}

TEST_F(It2TskFlsTest, DirectAndRecurrenceAgreeOnEveryFootprint) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  FiringIntervals direct;
  for (Fou fou : {Fou::scaled, Fou::uncertain_sigma, Fou::uncertain_mean}) {
    const It2TskFls fls({0.6, 3.0}, Footprint{fou, 0.2, false});
    for (int n = 0; n < 2000; ++n) {
      const double x1 = 0.6 * u(rng), x2 = 3.0 * u(rng);
      fls.fire(x1, x2, f_);
      fls.fire_direct(x1, x2, direct);
      for (std::size_t l = 0; l < 49; ++l) {
        ASSERT_NEAR(f_.upper[l], direct.upper[l], 1e-13 * direct.upper[l]) << l;
        ASSERT_NEAR(f_.lower[l], direct.lower[l], 1e-13 * direct.lower[l]) << l;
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
