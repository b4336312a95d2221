#include "control/fuzzy/rule_passes.hpp"

#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

namespace octosim::control::rule_passes {
namespace {

constexpr std::size_t kRules = 49;
constexpr double kInf = std::numeric_limits<double>::infinity();

std::uint64_t bits(double x) {
  return std::bit_cast<std::uint64_t>(x);
}

/// Four consequent vectors and a firing with what flight and the reducer tests throw at a pass:
/// ties among θ, θ equal to y, rules that do not fire, rules whose bounds are equal, weights
/// across 1e200.
struct Case {
  std::array<std::array<double, kRules>, 4> theta{};
  std::array<double, kRules> upper{}, lower{};
  std::array<double, 4> y{};
  std::size_t m = kRules;
};

Case make_case(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Case c;
  c.m = 1 + rng() % kRules;
  for (std::size_t l = 0; l < kRules; ++l) {
    const double kind = u(rng);
    c.upper[l] = kind < 0.1 ? 0.0 : (kind < 0.15 ? 1e200 : u(rng));
    c.lower[l] = kind < 0.25 ? c.upper[l] : c.upper[l] * u(rng);
    for (auto& t : c.theta)
      t[l] = u(rng) < 0.3 ? 0.5 : std::round(8.0 * (u(rng) - 0.5)) / 4.0 + 1e-3 * u(rng);
  }
  for (std::size_t k = 0; k < 4; ++k) c.y[k] = u(rng) < 0.3 ? 0.5 : 2.0 * (u(rng) - 0.5);
  return c;
}

std::array<PartitionSlot, 4> slots(Case& c, std::array<std::array<double, kRules>, 4>& weights) {
  std::array<PartitionSlot, 4> s;
  for (std::size_t k = 0; k < 4; ++k) {
    const bool left = k % 2 == 0;
    s[k] = {c.theta[k].data(), left ? c.upper.data() : c.lower.data(), left ? c.lower.data() : c.upper.data(),
            c.y[k], weights[k].data()};
  }
  return s;
}

TEST(RulePassesTest, PartitionMatchesTheDefinitionAndBothWidthsGiveTheSameBits) {
  std::mt19937_64 rng(3);
  for (int n = 0; n < 4000; ++n) {
    Case c = make_case(rng);
    const int count = 1 + n % 4;
    std::array<std::array<double, kRules>, 4> w_best{}, w_portable{};
    const auto s_best = slots(c, w_best), s_portable = slots(c, w_portable);
    std::array<PartitionSums, 4> best{}, portable{};
    partition(Width::best, s_best.data(), count, c.m, best.data());
    partition(Width::portable, s_portable.data(), count, c.m, portable.data());
    for (int k = 0; k < count; ++k) {
      const PartitionSlot& s = s_best[k];
      // The definition, one rule at a time.
      double num = 0.0, den = 0.0, below_max = -kInf, above_min = kInf;
      for (std::size_t l = 0; l < c.m; ++l) {
        const bool lt = s.theta[l] < s.y;
        const double w = lt ? s.below[l] : s.above[l];
        ASSERT_EQ(bits(w_best[k][l]), bits(w)) << "rule " << l;
        num += w * s.theta[l];
        den += w;
        if (lt) below_max = std::max(below_max, s.theta[l]);
        if (!lt) above_min = std::min(above_min, s.theta[l]);
      }
      ASSERT_EQ(best[k].below_max, below_max);
      ASSERT_EQ(best[k].above_min, above_min);
      // Only the order of the additions differs: every term is non-negative in den, and num's
      // error is bounded by its terms' magnitudes.
      double magnitude = 0.0;
      for (std::size_t l = 0; l < c.m; ++l) magnitude += w_best[k][l] * std::fabs(s.theta[l]);
      ASSERT_NEAR(best[k].den, den, 1e-15 * den * static_cast<double>(c.m));
      ASSERT_NEAR(best[k].num, num, 1e-15 * magnitude * static_cast<double>(c.m));
      // The two widths: bit for bit.
      ASSERT_EQ(bits(best[k].num), bits(portable[k].num));
      ASSERT_EQ(bits(best[k].den), bits(portable[k].den));
      ASSERT_EQ(bits(best[k].below_max), bits(portable[k].below_max));
      ASSERT_EQ(bits(best[k].above_min), bits(portable[k].above_min));
      for (std::size_t l = 0; l < c.m; ++l) ASSERT_EQ(bits(w_best[k][l]), bits(w_portable[k][l]));
    }
  }
}

TEST(RulePassesTest, FlippedPartitionMovesExactlyTheTiedRules) {
  std::mt19937_64 rng(8);
  for (int n = 0; n < 4000; ++n) {
    Case c = make_case(rng);
    std::array<std::array<double, kRules>, 4> w{};
    const auto s = slots(c, w);
    const double at = n % 2 == 0 ? 0.5 : c.theta[0][rng() % c.m];
    const double tie = n % 3 == 0 ? 0.0 : 1e-3;
    const FlippedSums best = flipped_partition(Width::best, s[0], at, tie, c.m);
    const FlippedSums portable = flipped_partition(Width::portable, s[0], at, tie, c.m);
    double num = 0.0, den = 0.0, magnitude = 0.0;
    for (std::size_t l = 0; l < c.m; ++l) {
      const bool flip = std::fabs(s[0].theta[l] - at) <= tie;
      const bool below = (s[0].theta[l] < s[0].y) != flip;
      const double wl = below ? s[0].below[l] : s[0].above[l];
      num += wl * s[0].theta[l];
      den += wl;
      magnitude += wl * std::fabs(s[0].theta[l]);
    }
    ASSERT_NEAR(best.den, den, 1e-15 * den * static_cast<double>(c.m));
    ASSERT_NEAR(best.num, num, 1e-15 * magnitude * static_cast<double>(c.m));
    ASSERT_EQ(bits(best.num), bits(portable.num));
    ASSERT_EQ(bits(best.den), bits(portable.den));
  }
}

TEST(RulePassesTest, StepThenPartitionIsTheStepFollowedByThePartition) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n = 0; n < 2000; ++n) {
    Case fused = make_case(rng);
    Case apart = fused;
    std::array<std::array<double, kRules>, 4> w_fused{}, w_apart{};
    for (std::size_t k = 0; k < 4; ++k)
      for (std::size_t l = 0; l < kRules; ++l) w_fused[k][l] = w_apart[k][l] = std::fabs(u(rng));
    std::array<LawSlot, 4> law_fused, law_apart;
    for (std::size_t k = 0; k < 4; ++k) {
      const double rate = n % 5 == 0 ? 0.0 : u(rng);
      law_fused[k] = {fused.theta[k].data(), w_fused[k].data(), rate, -0.8, 0.9};
      law_apart[k] = {apart.theta[k].data(), w_apart[k].data(), rate, -0.8, 0.9};
    }
    const auto s_fused = slots(fused, w_fused), s_apart = slots(apart, w_apart);
    // Both widths in turn; each step and pass carries both sides on identically.
    for (Width width : {Width::best, Width::portable}) {
      std::array<PartitionSums, 4> p_fused{}, p_apart{};
      step_then_partition(width, law_fused.data(), s_fused.data(), 4, fused.m, p_fused.data());
      step_and_project(width, law_apart.data(), 4, apart.m);
      partition(width, s_apart.data(), 4, apart.m, p_apart.data());
      for (std::size_t k = 0; k < 4; ++k) {
        ASSERT_EQ(bits(p_fused[k].num), bits(p_apart[k].num));
        ASSERT_EQ(bits(p_fused[k].den), bits(p_apart[k].den));
        ASSERT_EQ(bits(p_fused[k].below_max), bits(p_apart[k].below_max));
        ASSERT_EQ(bits(p_fused[k].above_min), bits(p_apart[k].above_min));
        for (std::size_t l = 0; l < fused.m; ++l) {
          ASSERT_EQ(bits(fused.theta[k][l]), bits(apart.theta[k][l]));
          ASSERT_EQ(bits(w_fused[k][l]), bits(w_apart[k][l]));
        }
      }
    }
  }
}

TEST(RulePassesTest, GridProductIsEveryPairOfFactors) {
  std::mt19937_64 rng(30);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int n = 0; n < 500; ++n) {
    std::array<double, 7> a{}, b{};
    for (int i = 0; i < 7; ++i) a[i] = u(rng), b[i] = n % 4 == 0 ? 0.0 : u(rng);
    for (Width width : {Width::best, Width::portable}) {
      std::array<double, kRules> out;
      out.fill(-1.0);
      grid_product(width, a.data(), b.data(), out.data());
      for (int i = 0; i < 7; ++i)
        for (int j = 0; j < 7; ++j) ASSERT_EQ(bits(out[7 * i + j]), bits(a[i] * b[j])) << i << " " << j;
    }
  }
}

TEST(RulePassesTest, StepAndProjectIsTheEulerStepClampedToTheBox) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n = 0; n < 2000; ++n) {
    const std::size_t m = 1 + rng() % kRules;
    std::array<double, kRules> theta{}, w{};
    for (std::size_t l = 0; l < kRules; ++l) theta[l] = 2.0 * u(rng), w[l] = std::fabs(u(rng));
    const double rate = 3.0 * u(rng), low = -1.0, high = 1.5;
    std::array<double, kRules> best = theta, portable = theta;
    const LawSlot best_law{best.data(), w.data(), rate, low, high};
    const LawSlot portable_law{portable.data(), w.data(), rate, low, high};
    step_and_project(Width::best, &best_law, 1, m);
    step_and_project(Width::portable, &portable_law, 1, m);
    for (std::size_t l = 0; l < kRules; ++l) {
      const double expected = l < m ? std::min(std::max(theta[l] + rate * w[l], low), high) : theta[l];
      ASSERT_EQ(bits(best[l]), bits(expected)) << l;
      ASSERT_EQ(bits(portable[l]), bits(expected)) << l;
    }
  }
}

}  // namespace
}  // namespace octosim::control::rule_passes
