#include "control/adaptive_subsystem.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "control/fuzzy/brute_force_reducer.hpp"

namespace octosim::control {
namespace {

constexpr double kDt = 1e-3;
constexpr double kTol = 1e-12;

double sat(double v) {
  return std::clamp(v, -1.0, 1.0);
}

class AdaptiveSubsystemTest : public ::testing::Test {
 protected:
  AdaptiveSubsystemTest() {
    config_.c = 8.0;
    config_.eta = 1.5;
    config_.beta = 0.5;
    config_.gamma = {100.0, 80.0, 0.2, 0.3};
    config_.range = {3.0, 2.0};
    config_.theta_g_bounds = {2.0, 30.0};
    config_.theta_f_bound = 10.0;
  }

  AdaptiveSubsystem make(double theta_f = 0.0, double theta_g = 9.81, Footprint fp = {},
                         TypeReduction method = TypeReduction::fast) const {
    return AdaptiveSubsystem(config_, fp, method, theta_f, theta_g, kDt);
  }

  static SubsystemInput input(double y, double y_dot, double e, double e_dot, double yd_ddot) {
    SubsystemInput in;
    in.y = y;
    in.y_dot = y_dot;
    in.e = e;
    in.e_dot = e_dot;
    in.yd_ddot = yd_ddot;
    return in;
  }

  /// Drives the consequents away from their uniform start so that switch points are generic.
  static void scramble(AdaptiveSubsystem& sub, std::uint64_t seed, int steps) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int n = 0; n < steps; ++n) {
      const SubsystemOutput out =
          sub.compute(input(2.5 * u(rng), 1.8 * u(rng), 0.3 * u(rng), 0.5 * u(rng), 0.0));
      sub.adapt(out.u, false);
    }
  }

  AdaptiveAxisConfig config_;
};

TEST_F(AdaptiveSubsystemTest, UniformConsequentsGiveTheControlLawOfEq31) {
  // With every θ_F = a and θ_g = b, F̂ = a and ĝ = b whatever the firing (ξ sums to 1).
  AdaptiveSubsystem sub = make(-3.0, 4.0);
  for (double e : {-0.7, -0.01, 0.0, 0.02, 1.3}) {
    const double e_dot = 0.4 - e, ydd = 0.25;
    const SubsystemOutput out = sub.compute(input(1.0 + e, e_dot, e, e_dot, ydd));
    const double s = e_dot + 8.0 * e;
    EXPECT_NEAR(out.f_hat, -3.0, kTol);
    EXPECT_NEAR(out.g_hat, 4.0, kTol);
    EXPECT_NEAR(out.s, s, kTol);
    EXPECT_NEAR(out.u, (-8.0 * e_dot + 3.0 + ydd - 1.5 * sat(s / 0.5)) / 4.0, kTol);
  }
}

TEST_F(AdaptiveSubsystemTest, EstimatesAndLawsAreEqs29To35) {
  for (Fou fou : {Fou::scaled, Fou::uncertain_sigma, Fou::uncertain_mean}) {
    const Footprint fp{fou, 0.2, false};
    AdaptiveSubsystem sub = make(0.5, 9.81, fp);
    scramble(sub, 17, 300);
    const AdaptiveState before = sub.state();
    const SubsystemInput in = input(0.8, -0.4, 0.05, -0.2, 0.1);
    const SubsystemOutput out = sub.compute(in);

    // The same firing, reduced independently.
    const It2TskFls fls(config_.range, fp);
    FiringIntervals f;
    fls.fire(in.y, in.y_dot, f);
    BruteForceReducer ref;
    std::array<RuleVector, 4> xi;
    const double y_fl = ref.reduce(Bound::left, before.theta_fl, f, xi[0]);
    const double y_fr = ref.reduce(Bound::right, before.theta_fr, f, xi[1]);
    const double y_gl = ref.reduce(Bound::left, before.theta_gl, f, xi[2]);
    const double y_gr = ref.reduce(Bound::right, before.theta_gr, f, xi[3]);
    EXPECT_NEAR(out.f_hat, 0.5 * (y_fl + y_fr), kTol);  // (29)
    EXPECT_NEAR(out.g_hat, 0.5 * (y_gl + y_gr), kTol);  // (30)
    EXPECT_GT(y_fr - y_fl, 1e-6) << "the IT2 interval should not collapse here";

    const double u_applied = 0.9 * out.u;  // not what was asked: the law must use this one
    sub.adapt(u_applied, false);
    const AdaptiveState& after = sub.state();
    const double s = out.s;
    for (std::size_t l = 0; l < 49; ++l) {
      EXPECT_NEAR(after.theta_fl[l] - before.theta_fl[l], kDt * 100.0 * s * xi[0][l], kTol);  // (32)
      EXPECT_NEAR(after.theta_fr[l] - before.theta_fr[l], kDt * 80.0 * s * xi[1][l], kTol);   // (33)
      EXPECT_NEAR(after.theta_gl[l] - before.theta_gl[l], kDt * 0.2 * s * xi[2][l] * u_applied,
                  kTol);  // (34)
      EXPECT_NEAR(after.theta_gr[l] - before.theta_gr[l], kDt * 0.3 * s * xi[3][l] * u_applied,
                  kTol);  // (35)
    }
  }
}

TEST_F(AdaptiveSubsystemTest, GainLawsFreezeWhileLimited) {
  AdaptiveSubsystem sub = make();
  const SubsystemOutput out = sub.compute(input(0.5, 0.2, 0.3, 0.2, 0.0));
  const AdaptiveState before = sub.state();
  sub.adapt(out.u, true);
  EXPECT_EQ(sub.state().theta_gl, before.theta_gl);
  EXPECT_EQ(sub.state().theta_gr, before.theta_gr);
  EXPECT_NE(sub.state().theta_fl, before.theta_fl);  // F̂ keeps learning
  EXPECT_NE(sub.state().theta_fr, before.theta_fr);
}

TEST_F(AdaptiveSubsystemTest, AdaptRunsOncePerCompute) {
  AdaptiveSubsystem sub = make();
  const SubsystemOutput out = sub.compute(input(0.5, 0.2, 0.3, 0.2, 0.0));
  sub.adapt(out.u, false);
  const AdaptiveState once = sub.state();
  sub.adapt(out.u, false);
  EXPECT_EQ(sub.state().theta_fl, once.theta_fl);
  EXPECT_EQ(sub.state().theta_gl, once.theta_gl);
}

TEST_F(AdaptiveSubsystemTest, ProjectionKeepsConsequentsInTheirSets) {
  AdaptiveSubsystem sub = make();
  for (int n = 0; n < 2000; ++n) {
    const double sign = n < 1000 ? 1.0 : -1.0;
    sub.compute(input(0.1, 0.1, sign * 50.0, 0.0, 0.0));
    sub.adapt(sign * 1e3, false);  // s u > 0: θ_g grows; then s u > 0 again with both negative
  }
  const AdaptiveState& st = sub.state();
  double g_max_seen = 0.0, f_max_seen = 0.0;
  for (std::size_t l = 0; l < 49; ++l) {
    for (double g : {st.theta_gl[l], st.theta_gr[l]}) {
      EXPECT_GE(g, 2.0);
      EXPECT_LE(g, 30.0);
      g_max_seen = std::max(g_max_seen, g);
    }
    for (double f : {st.theta_fl[l], st.theta_fr[l]}) {
      EXPECT_LE(std::fabs(f), 10.0);
      f_max_seen = std::max(f_max_seen, std::fabs(f));
    }
  }
  EXPECT_EQ(g_max_seen, 30.0);  // the bounds were reached, so the projection was exercised
  EXPECT_EQ(f_max_seen, 10.0);
}

TEST_F(AdaptiveSubsystemTest, TypeOneKeepsBothEndsEqual) {
  // Type-1 antecedents: ξ_L = ξ_R, so equal starts and equal rates keep θ_L = θ_R for good;
  // type-2 ones split them.
  config_.gamma = {100.0, 100.0, 0.2, 0.2};
  AdaptiveSubsystem t1 = make(0.0, 9.81, Footprint{Fou::scaled, 0.2, true});
  AdaptiveSubsystem it2 = make(0.0, 9.81, Footprint{Fou::scaled, 0.2, false});
  scramble(t1, 5, 500);
  scramble(it2, 5, 500);
  for (std::size_t l = 0; l < 49; ++l) {
    EXPECT_NEAR(t1.state().theta_fl[l], t1.state().theta_fr[l], 1e-12);
    EXPECT_NEAR(t1.state().theta_gl[l], t1.state().theta_gr[l], 1e-12);
  }
  double split = 0.0;
  for (std::size_t l = 0; l < 49; ++l)
    split = std::max(split, std::fabs(it2.state().theta_fl[l] - it2.state().theta_fr[l]));
  EXPECT_GT(split, 1e-3);
}

TEST_F(AdaptiveSubsystemTest, KmAndFastGiveTheSameControl) {
  // From the uniform start every switch point is optimal and the two may pick different ξ (both
  // valid, §5); so both start from the same generic consequents.
  AdaptiveSubsystem fast = make(0.0, 9.81, Footprint{}, TypeReduction::fast);
  AdaptiveSubsystem km = make(0.0, 9.81, Footprint{}, TypeReduction::km);
  scramble(fast, 3, 300);
  km.set_state(fast.state());
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n = 0; n < 2000; ++n) {
    const SubsystemInput in = input(2.5 * u(rng), 1.8 * u(rng), 0.3 * u(rng), 0.5 * u(rng), 0.0);
    const SubsystemOutput a = fast.compute(in), b = km.compute(in);
    ASSERT_NEAR(a.u, b.u, 1e-9 * std::max(1.0, std::fabs(a.u))) << n;
    fast.adapt(a.u, false);
    km.adapt(a.u, false);
  }
}

TEST_F(AdaptiveSubsystemTest, LearnsAnUnknownDriftInClosedLoop) {
  // ÿ = F + g u with F = −14.7 + sin t (the z axis after the mass step, plus a disturbance) and
  // g = 0.42, against priors θ_F = −9.81, θ_g = 0.625: adaptation must take up the difference.
  config_ = default_adaptive_axes()[idx(Axis::z)];
  AdaptiveSubsystem sub(config_, Footprint{}, TypeReduction::fast, -9.81, 0.625, kDt);
  double y = 0.0, v = 0.0, late_error = 0.0;
  for (int n = 0; n < 20000; ++n) {
    const double t = n * kDt;
    const double yd = 1.0 - std::cos(0.5 * t), vd = 0.5 * std::sin(0.5 * t), ad = 0.25 * std::cos(0.5 * t);
    const SubsystemOutput out = sub.compute(input(y, v, y - yd, v - vd, ad));
    sub.adapt(out.u, false);
    const double a = -14.7 + std::sin(t) + 0.42 * out.u;
    v += kDt * a;
    y += kDt * v;
    if (t > 10.0) late_error = std::max(late_error, std::fabs(y - yd));
  }
  EXPECT_LT(late_error, 2e-3);
}

TEST_F(AdaptiveSubsystemTest, NonFiniteInputsLeaveTheStateAlone) {
  AdaptiveSubsystem sub = make();
  const AdaptiveState before = sub.state();
  sub.compute(input(NAN, 0.0, NAN, 0.0, 0.0));
  sub.adapt(1.0, false);
  EXPECT_EQ(sub.state().theta_fl, before.theta_fl);
  EXPECT_EQ(sub.state().theta_gl, before.theta_gl);
}

TEST_F(AdaptiveSubsystemTest, RejectsImpossibleParameters) {
  auto with = [&](auto edit) {
    AdaptiveAxisConfig c = config_;
    edit(c);
    return c;
  };
  const Footprint fp;
  const auto tr = TypeReduction::fast;
  EXPECT_THROW(AdaptiveSubsystem(with([](auto& c) { c.c = 0.0; }), fp, tr, 0.0, 9.81, kDt),
               std::invalid_argument);
  EXPECT_THROW(AdaptiveSubsystem(with([](auto& c) { c.eta = -1.0; }), fp, tr, 0.0, 9.81, kDt),
               std::invalid_argument);
  EXPECT_THROW(AdaptiveSubsystem(with([](auto& c) { c.beta = 0.0; }), fp, tr, 0.0, 9.81, kDt),
               std::invalid_argument);
  EXPECT_THROW(AdaptiveSubsystem(with([](auto& c) { c.gamma[2] = -1.0; }), fp, tr, 0.0, 9.81, kDt),
               std::invalid_argument);
  EXPECT_THROW(AdaptiveSubsystem(with([](auto& c) {
                                   c.theta_g_bounds = {0.0, 30.0};
                                 }),
                                 fp, tr, 0.0, 9.81, kDt),
               std::invalid_argument);
  EXPECT_THROW(AdaptiveSubsystem(with([](auto& c) {
                                   c.theta_g_bounds = {20.0, 10.0};
                                 }),
                                 fp, tr, 0.0, 15.0, kDt),
               std::invalid_argument);
  EXPECT_THROW(AdaptiveSubsystem(with([](auto& c) {
                                   c.range = {0.0, 1.0};
                                 }),
                                 fp, tr, 0.0, 9.81, kDt),
               std::invalid_argument);
  EXPECT_THROW(AdaptiveSubsystem(config_, fp, tr, 11.0, 9.81, kDt), std::invalid_argument);  // |θ_F| > M_F
  EXPECT_THROW(AdaptiveSubsystem(config_, fp, tr, 0.0, 1.0, kDt), std::invalid_argument);    // θ_g < g_min
  EXPECT_THROW(AdaptiveSubsystem(config_, fp, tr, 0.0, 9.81, 0.0), std::invalid_argument);
  EXPECT_THROW(AdaptiveSubsystem(config_, Footprint{Fou::uncertain_sigma, 1.5, false}, tr, 0.0, 9.81, kDt),
               std::invalid_argument);
}

}  // namespace
}  // namespace octosim::control
