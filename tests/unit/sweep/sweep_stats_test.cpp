#include "sweep/sweep_stats.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace octosim::sweep {
namespace {

constexpr double kTight = 1e-12;

TEST(SweepStatsTest, SummaryOfOneToTenByHand) {
  const std::vector<double> v = {7, 3, 10, 1, 5, 2, 9, 4, 8, 6};  // 1..10, unsorted
  const Summary s = summarize(v);
  EXPECT_EQ(s.n, 10u);
  EXPECT_NEAR(s.mean, 5.5, kTight);
  EXPECT_NEAR(s.sd, std::sqrt(82.5 / 9.0), kTight);  // Σ(x − 5.5)² = 82.5 over n − 1 = 9
  EXPECT_EQ(s.min, 1.0);
  EXPECT_EQ(s.max, 10.0);
  // Type 7: h = (n − 1) p; p5: h = 0.45 → 1 + 0.45 (2 − 1); p25: h = 2.25 → 3.25; p50: h = 4.5;
  // p75: h = 6.75 → 7.75; p95: h = 8.55.
  EXPECT_NEAR(s.p5, 1.45, kTight);
  EXPECT_NEAR(s.p25, 3.25, kTight);
  EXPECT_NEAR(s.p50, 5.5, kTight);
  EXPECT_NEAR(s.p75, 7.75, kTight);
  EXPECT_NEAR(s.p95, 9.55, kTight);
}

TEST(SweepStatsTest, QuantileEndsAndInterpolation) {
  const std::vector<double> v = {10, 20, 40};
  EXPECT_EQ(quantile_sorted(v, 0.0), 10.0);
  EXPECT_EQ(quantile_sorted(v, 1.0), 40.0);
  EXPECT_NEAR(quantile_sorted(v, 0.75), 30.0, kTight);  // h = 1.5: 20 + 0.5 · 20
  EXPECT_NEAR(quantile_sorted(v, 0.25), 15.0, kTight);  // h = 0.5
  EXPECT_TRUE(std::isnan(quantile_sorted({}, 0.5)));
  EXPECT_TRUE(std::isnan(quantile_sorted(v, 1.5)));
}

TEST(SweepStatsTest, SmallSamplesGiveNaNWhereUndefined) {
  const Summary none = summarize({});
  EXPECT_EQ(none.n, 0u);
  EXPECT_TRUE(std::isnan(none.mean));
  EXPECT_TRUE(std::isnan(none.p50));
  const std::vector<double> one = {4.0};
  const Summary s = summarize(one);
  EXPECT_EQ(s.mean, 4.0);
  EXPECT_TRUE(std::isnan(s.sd));
  EXPECT_EQ(s.p5, 4.0);
  EXPECT_EQ(s.p95, 4.0);
}

TEST(SweepStatsTest, WilsonIntervalMatchesPublishedValues) {
  // 8 of 10 at 95 %: [0.4902, 0.9433], by hand from the formula (p̂ = 0.8, z² = 3.8415).
  const Interval a = wilson_interval(8, 10);
  EXPECT_NEAR(a.lo, 0.4901624715366418, 1e-12);
  EXPECT_NEAR(a.hi, 0.9433178485456248, 1e-12);
  const Interval none = wilson_interval(0, 10);
  EXPECT_EQ(none.lo, 0.0);
  EXPECT_NEAR(none.hi, 0.2775327998628892, 1e-12);
  const Interval all = wilson_interval(10, 10);
  EXPECT_NEAR(all.lo, 0.7224672001371107, 1e-12);
  EXPECT_NEAR(all.hi, 1.0, 1e-15);
  EXPECT_TRUE(std::isnan(wilson_interval(0, 0).lo));
}

TEST(SweepStatsTest, StudentTQuantilesMatchTablesAndClosedForms) {
  // t(0.975, df) from the standard tables.
  EXPECT_NEAR(student_t_quantile(0.975, 1), 12.706204736174698, 1e-9);
  EXPECT_NEAR(student_t_quantile(0.975, 2), 4.302652729749464, 1e-10);
  EXPECT_NEAR(student_t_quantile(0.975, 3), 3.182446305284263, 1e-10);
  EXPECT_NEAR(student_t_quantile(0.975, 5), 2.570581835636314, 1e-10);
  EXPECT_NEAR(student_t_quantile(0.975, 10), 2.228138851986274, 1e-10);
  EXPECT_NEAR(student_t_quantile(0.975, 30), 2.042272456301238, 1e-10);
  EXPECT_NEAR(student_t_quantile(0.975, 1e7), kZ95, 1e-6);  // → the normal's
  EXPECT_NEAR(student_t_quantile(0.025, 10), -2.228138851986274, 1e-10);
  EXPECT_EQ(student_t_quantile(0.5, 4), 0.0);
  // Closed forms: df = 1 (Cauchy) tan(π(p − ½)); df = 2 (2p − 1)/√(2p(1 − p)).
  for (double p : {0.6, 0.9, 0.99}) {
    EXPECT_NEAR(student_t_quantile(p, 1), std::tan(std::numbers::pi * (p - 0.5)), 1e-9) << p;
    EXPECT_NEAR(student_t_quantile(p, 2), (2 * p - 1) / std::sqrt(2 * p * (1 - p)), 1e-10) << p;
  }
  // df = 3: F(t) = ½ + (θ + sin θ cos θ)/π, θ = atan(t/√3).
  const double th = std::atan(2.0 / std::sqrt(3.0));
  EXPECT_NEAR(student_t_cdf(2.0, 3), 0.5 + (th + std::sin(th) * std::cos(th)) / std::numbers::pi, 1e-13);
}

TEST(SweepStatsTest, PairedDifferenceByHand) {
  const std::vector<double> a = {1, 2, 3, 4};
  const std::vector<double> b = {0.5, 2.5, 2, 3};
  // d = 0.5, −0.5, 1, 1: mean 0.5; Σ(d − 0.5)² = 1.5, sd = √(1.5/3); half = t(0.975, 3) sd / √4.
  const PairedDifference d = paired_difference(a, b);
  EXPECT_EQ(d.n, 4u);
  EXPECT_NEAR(d.mean, 0.5, kTight);
  EXPECT_NEAR(d.sd, std::sqrt(0.5), kTight);
  const double half = 3.182446305284263 * std::sqrt(0.5) / 2.0;
  EXPECT_NEAR(d.ci.lo, 0.5 - half, 1e-10);
  EXPECT_NEAR(d.ci.hi, 0.5 + half, 1e-10);
  const std::vector<double> one = {1.0};
  EXPECT_TRUE(std::isnan(paired_difference(one, one).ci.lo));
  const std::vector<double> two = {1.0, 2.0};
  EXPECT_THROW(paired_difference(one, two), std::invalid_argument);
}

}  // namespace
}  // namespace octosim::sweep
