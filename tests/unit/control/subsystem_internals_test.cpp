#include "control/subsystem_internals.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <random>

#include "control/adaptive_subsystem.hpp"
#include "control/controller_factory.hpp"
#include "control/fuzzy/brute_force_reducer.hpp"
#include "control/smc_subsystem.hpp"

namespace octosim::control {
namespace {

constexpr double kDt = 1e-3;

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

AdaptiveAxisConfig axis_config() {
  AdaptiveAxisConfig c;
  c.c = 8.0;
  c.eta = 1.5;
  c.beta = 0.5;
  c.gamma = {100.0, 80.0, 0.2, 0.3};
  c.range = {3.0, 2.0};
  c.theta_g_bounds = {2.0, 30.0};
  c.theta_f_bound = 10.0;
  return c;
}

SubsystemInput input(double y, double y_dot, double e, double e_dot, double yd_ddot) {
  SubsystemInput in;
  in.y = y;
  in.y_dot = y_dot;
  in.e = e;
  in.e_dot = e_dot;
  in.yd_ddot = yd_ddot;
  return in;
}

/// The grades of (21) and of the footprints of §5, written out from the spec (not from
/// GaussianIt2Mf): the reference the snapshot's grades are checked against.
struct Grades {
  double lower, upper;
};
Grades spec_grades(double x, double c, double sigma, const Footprint& fp) {
  auto gauss = [](double d, double s) { return std::exp(-0.5 * (d / s) * (d / s)); };
  const double d = x - c;
  if (fp.type1) return {gauss(d, sigma), gauss(d, sigma)};
  switch (fp.fou) {
    case Fou::scaled:
      return {0.8 * gauss(d, sigma), gauss(d, sigma)};
    case Fou::uncertain_sigma:
      return {gauss(d, sigma * (1 - fp.delta)), gauss(d, sigma * (1 + fp.delta))};
    case Fou::uncertain_mean: {
      const double h = fp.delta * sigma, ad = std::fabs(d);
      return {gauss(ad + h, sigma), ad <= h ? 1.0 : gauss(ad - h, sigma)};
    }
  }
  return {0, 0};
}

/// y at switch point k of (24)-(27): θ sorted ascending, the first k rules take `head`.
double y_at(const RuleVector& theta, const RuleVector& head, const RuleVector& tail, int k) {
  std::array<std::size_t, 49> order;
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return theta[a] < theta[b]; });
  double num = 0, den = 0;
  for (std::size_t i = 0; i < 49; ++i) {
    const double w = static_cast<int>(i) < k ? head[order[i]] : tail[order[i]];
    num += w * theta[order[i]];
    den += w;
  }
  return num / den;
}

double max_abs(const RuleVector& v) {
  double m = 1.0;
  for (double x : v) m = std::max(m, std::fabs(x));
  return m;
}

struct Case {
  const char* name;
  Footprint fp;
  TypeReduction method;
};

class FuzzyInternalsTest : public ::testing::TestWithParam<Case> {};

TEST_P(FuzzyInternalsTest, SnapshotIsWhatTheControllerUsed) {
  const Case& c = GetParam();
  const AdaptiveAxisConfig cfg = axis_config();
  AdaptiveSubsystem sub(cfg, c.fp, c.method, 0.0, 9.81, kDt);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  BruteForceReducer brute;
  int checked = 0;
  for (int n = 0; n < 400; ++n) {
    const AdaptiveState used = sub.state();  // the θ the next compute() applies
    const SubsystemInput in = input(2.5 * u(rng), 1.8 * u(rng), 0.3 * u(rng), 0.5 * u(rng), 0.2 * u(rng));
    const SubsystemOutput out = sub.compute(in);
    const bool limited = n % 7 == 3;
    sub.adapt(out.u, limited);
    if (n % 20 != 19) continue;
    ++checked;
    SubsystemInternals s;
    ASSERT_TRUE(sub.internals(s));
    EXPECT_EQ(s.kind, InternalsKind::fuzzy);
    // What the law computed, bit for bit.
    EXPECT_TRUE(same_bits(s.u, out.u));
    EXPECT_TRUE(same_bits(s.s, out.s));
    EXPECT_TRUE(same_bits(s.f.value, out.f_hat));
    EXPECT_TRUE(same_bits(s.g.value, out.g_hat));
    EXPECT_EQ(s.e, in.e);
    EXPECT_EQ(s.e_dot, in.e_dot);
    EXPECT_EQ(s.c, cfg.c);
    EXPECT_EQ(s.g_frozen, limited);
    EXPECT_EQ(s.theta_fl, used.theta_fl);
    EXPECT_EQ(s.theta_fr, used.theta_fr);
    EXPECT_EQ(s.theta_gl, used.theta_gl);
    EXPECT_EQ(s.theta_gr, used.theta_gr);
    EXPECT_DOUBLE_EQ(s.t1flc, std::clamp(out.s / cfg.beta, -1.0, 1.0));
    EXPECT_DOUBLE_EQ(s.hitting_term, cfg.eta * s.t1flc);
    // Memberships of the inputs, from the spec's formulas.
    const std::array<double, 2> value{in.y, in.y_dot};
    for (std::size_t j = 0; j < 2; ++j) {
      const double r = cfg.range[j], sigma = 2 * r / 6;
      EXPECT_EQ(s.inputs[j].value, value[j]);
      EXPECT_NEAR(s.inputs[j].sigma, sigma, 1e-15);
      for (std::size_t i = 0; i < 7; ++i) {
        const double centre = -r + sigma * static_cast<double>(i);
        EXPECT_NEAR(s.inputs[j].centre[i], centre, 1e-15);
        const Grades g = spec_grades(value[j], centre, sigma, c.fp);
        EXPECT_NEAR(s.inputs[j].lower[i], g.lower, 1e-14) << j << " " << i;
        EXPECT_NEAR(s.inputs[j].upper[i], g.upper, 1e-14) << j << " " << i;
        EXPECT_LE(s.inputs[j].lower[i], s.inputs[j].upper[i]);
      }
    }
    // Firing intervals: the true products of the grades, (23).
    FiringIntervals f;
    f.size = 49;
    for (std::size_t i = 0; i < 7; ++i)
      for (std::size_t j = 0; j < 7; ++j) {
        f.lower[7 * i + j] = s.inputs[0].lower[i] * s.inputs[1].lower[j];
        f.upper[7 * i + j] = s.inputs[0].upper[i] * s.inputs[1].upper[j];
      }
    EXPECT_EQ(s.firing_lower, f.lower);
    EXPECT_EQ(s.firing_upper, f.upper);
    // The type reduction, again by brute force from the snapshot alone.
    RuleVector xi;
    const std::array<std::pair<const RuleVector*, const TypeReducedInternals*>, 2> fg{
        std::pair{&s.theta_fl, &s.f}, std::pair{&s.theta_gl, &s.g}};
    const std::array<const RuleVector*, 2> right{&s.theta_fr, &s.theta_gr};
    for (std::size_t k = 0; k < 2; ++k) {
      const RuleVector& tl = *fg[k].first;
      const RuleVector& tr = *right[k];
      const TypeReducedInternals& tri = *fg[k].second;
      const double tol_l = 1e-12 * max_abs(tl), tol_r = 1e-12 * max_abs(tr);
      EXPECT_NEAR(tri.yl, brute.reduce(Bound::left, tl, f, xi), tol_l) << k;
      EXPECT_NEAR(tri.yr, brute.reduce(Bound::right, tr, f, xi), tol_r) << k;
      ASSERT_GE(tri.kl, 0);
      ASSERT_LE(tri.kl, 49);
      ASSERT_GE(tri.kr, 0);
      ASSERT_LE(tri.kr, 49);
      // The switch points give those ends: left, the first kl take f̄; right, the first kr f̲.
      EXPECT_NEAR(y_at(tl, f.upper, f.lower, tri.kl), tri.yl, tol_l) << k;
      EXPECT_NEAR(y_at(tr, f.lower, f.upper, tri.kr), tri.yr, tol_r) << k;
      // (θ_L and θ_R adapt apart, with their own γ: y_l > y_r is possible, so no order is checked.)
    }
    if (c.fp.type1) {
      EXPECT_EQ(s.firing_lower, s.firing_upper);
    }
  }
  EXPECT_EQ(checked, 20);
}

INSTANTIATE_TEST_SUITE_P(
    Footprints, FuzzyInternalsTest,
    ::testing::Values(Case{"scaled_fast", Footprint{Fou::scaled, 0.2, false}, TypeReduction::fast},
                      Case{"scaled_km", Footprint{Fou::scaled, 0.2, false}, TypeReduction::km},
                      Case{"sigma_fast", Footprint{Fou::uncertain_sigma, 0.2, false}, TypeReduction::fast},
                      Case{"mean_fast", Footprint{Fou::uncertain_mean, 0.3, false}, TypeReduction::fast},
                      Case{"mean_km", Footprint{Fou::uncertain_mean, 0.3, false}, TypeReduction::km},
                      Case{"type1_fast", Footprint{Fou::scaled, 0.2, true}, TypeReduction::fast}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(SubsystemInternalsTest, TakingItChangesNoBit) {
  const AdaptiveAxisConfig cfg = axis_config();
  const Footprint fp{Fou::uncertain_sigma, 0.2, false};
  AdaptiveSubsystem watched(cfg, fp, TypeReduction::fast, 0.0, 9.81, kDt);
  AdaptiveSubsystem alone(cfg, fp, TypeReduction::fast, 0.0, 9.81, kDt);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  SubsystemInternals s;
  for (int n = 0; n < 2000; ++n) {
    const SubsystemInput in = input(2.5 * u(rng), 1.8 * u(rng), 0.3 * u(rng), 0.5 * u(rng), 0.0);
    const SubsystemOutput a = watched.compute(in);
    ASSERT_TRUE(watched.internals(s));
    watched.adapt(a.u, false);
    ASSERT_TRUE(watched.internals(s));
    const SubsystemOutput b = alone.compute(in);
    alone.adapt(b.u, false);
    ASSERT_TRUE(same_bits(a.u, b.u) && same_bits(a.f_hat, b.f_hat) && same_bits(a.g_hat, b.g_hat)) << n;
  }
  EXPECT_EQ(watched.state().theta_fl, alone.state().theta_fl);
  EXPECT_EQ(watched.state().theta_gr, alone.state().theta_gr);
}

TEST(SubsystemInternalsTest, CountsConsequentsAtTheirBounds) {
  const AdaptiveAxisConfig cfg = axis_config();
  // θ_F at M_F and θ_g at g_min: every component of the first step is at its bound.
  AdaptiveSubsystem sub(cfg, Footprint{}, TypeReduction::fast, cfg.theta_f_bound, cfg.theta_g_bounds[0], kDt);
  const SubsystemOutput out = sub.compute(input(0.1, 0.0, 0.1, 0.0, 0.0));
  sub.adapt(out.u, true);
  SubsystemInternals s;
  ASSERT_TRUE(sub.internals(s));
  EXPECT_EQ(s.theta_f_at_bound, 98);
  EXPECT_EQ(s.theta_g_at_bound, 98);
  EXPECT_TRUE(s.g_frozen);
  AdaptiveSubsystem inside(cfg, Footprint{}, TypeReduction::fast, 1.0, 9.81, kDt);
  inside.adapt(inside.compute(input(0.1, 0.0, 0.1, 0.0, 0.0)).u, false);
  ASSERT_TRUE(inside.internals(s));
  EXPECT_EQ(s.theta_f_at_bound, 0);
  EXPECT_EQ(s.theta_g_at_bound, 0);
  EXPECT_FALSE(s.g_frozen);
}

const NamedTerm* term(const SubsystemInternals& s, const char* name) {
  for (std::size_t i = 0; i < s.n_terms; ++i)
    if (std::strcmp(s.terms[i].name, name) == 0) return &s.terms[i];
  return nullptr;
}

TEST(SubsystemInternalsTest, SmcTermsMakeItsControl) {
  Prior prior;
  SmcAxisConfig cfg{6.0, 8.0, 0.1};
  SmcSubsystem smc(Axis::z, cfg, Switching::sat, prior);
  Measurement m;
  m.v[4] = 0.9;
  SubsystemInput in = input(0.9, 0.1, -0.1, 0.1, 0.3);
  in.measurement = &m;
  in.u3 = 15.0;
  const SubsystemOutput out = smc.compute(in);
  SubsystemInternals s;
  ASSERT_TRUE(smc.internals(s));
  EXPECT_EQ(s.kind, InternalsKind::smc);
  EXPECT_TRUE(s.has_s);
  EXPECT_EQ(s.s, out.s);
  EXPECT_EQ(s.u, out.u);
  ASSERT_TRUE(term(s, "F_nom") && term(s, "g_nom") && term(s, "switching_term"));
  EXPECT_DOUBLE_EQ(
      s.u, (-cfg.c * in.e_dot - term(s, "F_nom")->value + in.yd_ddot - term(s, "switching_term")->value) /
               term(s, "g_nom")->value);
  EXPECT_DOUBLE_EQ(term(s, "switch")->value, std::clamp(out.s / cfg.beta, -1.0, 1.0));
}

TEST(SubsystemInternalsTest, PidTermsSumToItsAcceleration) {
  ControllerConfig cc;
  cc.type = ControllerType::pid;
  auto pid = make_controller(cc, kDt);
  Measurement m;
  m.v[0] = 0.2;   // x
  m.v[1] = -0.1;  // dx
  m.v[4] = 0.5;   // z
  Reference r;
  r.z.pos = 1.0;
  ControlOutput out;
  for (int n = 0; n < 50; ++n) out = pid->compute(n * kDt, m, r);
  for (Axis a : {Axis::x, Axis::z, Axis::psi}) {
    SubsystemInternals s;
    ASSERT_TRUE(pid->internals(a, s));
    EXPECT_EQ(s.kind, InternalsKind::pid);
    EXPECT_EQ(s.axis, a);
    EXPECT_FALSE(s.has_s);
    EXPECT_EQ(s.u, out.u[idx(a)]);
    const double sum =
        term(s, "feed_forward")->value + term(s, "p")->value + term(s, "i")->value + term(s, "d")->value;
    EXPECT_NEAR(term(s, "accel")->value, sum, 1e-12 * std::max(1.0, std::fabs(sum)));
  }
  SubsystemInternals x;
  ASSERT_TRUE(pid->internals(Axis::x, x));
  EXPECT_EQ(x.e, 0.2);
  EXPECT_EQ(x.e_dot, -0.1);
}

TEST(SubsystemInternalsTest, TheCascadeNamesTheAxis) {
  ControllerConfig cc;
  cc.type = ControllerType::it2_adaptive;
  auto ctl = make_controller(cc, kDt);
  Measurement m;
  m.v[4] = 0.2;
  Reference r;
  r.z.pos = 1.0;
  const ControlOutput out = ctl->compute(0.0, m, r);
  ctl->adapt({});
  for (std::size_t i = 0; i < kAxes; ++i) {
    SubsystemInternals s;
    ASSERT_TRUE(ctl->internals(static_cast<Axis>(i), s));
    EXPECT_EQ(s.axis, static_cast<Axis>(i));
    EXPECT_TRUE(same_bits(s.f.value, out.f_hat[i]));
    EXPECT_TRUE(same_bits(s.g.value, out.g_hat[i]));
  }
}

}  // namespace
}  // namespace octosim::control
