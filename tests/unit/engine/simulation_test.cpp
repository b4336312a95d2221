#include "engine/simulation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "config/run_config_json.hpp"
#include "engine/run_report.hpp"
#include "engine_test_util.hpp"
#include "sim/coaxial_pair.hpp"

namespace octosim::engine {
namespace {

using nlohmann::json;

using testing::parse;
using testing::RowCollector;

struct CsvCollector final : TelemetrySink {
  std::string csv;
  void row(const TelemetryRow& r) override { append_csv_row(csv, r); }
};

int column(const std::string& name) {
  const auto cols = telemetry_columns(true);
  for (std::size_t i = 0; i < cols.size(); ++i)
    if (cols[i] == name) return static_cast<int>(i);
  throw std::runtime_error("no column " + name);
}

TEST(SimulationTest, SameConfigAndSeedGiveIdenticalTelemetry) {
  const config::RunConfig c =
      parse(json{{"scenario", "hover"},
                 {"controller", {{"type", "pid"}}},
                 {"record_every", 7},
                 {"sensors", {{"noise_std", {{"x", 0.001}, {"dpsi", 0.01}}}, {"delay", 0.004}}}});
  CsvCollector a, b;
  run_headless(c, &a);
  run_headless(c, &b);
  EXPECT_GT(a.csv.size(), 1000u);
  EXPECT_EQ(a.csv, b.csv);
  config::RunConfig other = c;
  other.seed = 2;
  CsvCollector d;
  run_headless(other, &d);
  EXPECT_NE(a.csv, d.csv);  // the seed does reach the sensor noise
}

// (47)-(49) written again here from docs/model.md, from a row's own columns, so the
// recorded telemetry can be checked against the equations independently of the plant's code.
struct RowModel {
  double m, ix, iy, iz, F[8];
  // plant.aero (docs/model.md §13): with coaxial interference or ground effect on, F are the
  // thrusts the air leaves and the yaw torque and Ω̄ follow the commands Fc; with drag on, each
  // hub feels H = −Ω diag(k_d, k_d, k_z) v in still air.
  double Fc[8] = {};
  bool air = false, drag = false;
  /// RotorPy's rotor drag written out: the body-frame force and moment at state s.
  void rotor_drag(const std::array<double, 12>& s, double force[3], double moment[3]) const {
    const double k = std::sqrt(2.0) / 2 * 0.23, b = 2.9842e-5, kd = 1.19e-4, kz = 2.32e-4;
    const double hx[8] = {k, k, -k, -k, -k, -k, k, k}, hy[8] = {-k, -k, -k, -k, k, k, k, k};
    const double cf = std::cos(s[6]), sf = std::sin(s[6]), ct = std::cos(s[8]), st = std::sin(s[8]);
    const double cp = std::cos(s[10]), sp = std::sin(s[10]);
    const double r[3][3] = {{cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf},
                            {sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf},
                            {-st, ct * sf, ct * cf}};
    const double w[3] = {s[7] - st * s[11], cf * s[9] + sf * ct * s[11], -sf * s[9] + cf * ct * s[11]};
    double vb[3];
    for (int i = 0; i < 3; ++i) vb[i] = r[0][i] * s[1] + r[1][i] * s[3] + r[2][i] * s[5];
    for (int i = 0; i < 3; ++i) force[i] = moment[i] = 0.0;
    for (int j = 0; j < 8; ++j) {
      const double p[3] = {hx[j], hy[j], j % 2 == 0 ? 0.2 : 0.12};
      const double v[3] = {vb[0] + w[1] * p[2] - w[2] * p[1], vb[1] + w[2] * p[0] - w[0] * p[2],
                           vb[2] + w[0] * p[1] - w[1] * p[0]};
      const double om = std::sqrt(Fc[j] / b);
      const double h[3] = {-om * kd * v[0], -om * kd * v[1], -om * kz * v[2]};
      for (int i = 0; i < 3; ++i) force[i] += h[i];
      moment[0] += p[1] * h[2] - p[2] * h[1];
      moment[1] += p[2] * h[0] - p[0] * h[2];
      moment[2] += p[0] * h[1] - p[1] * h[0];
    }
    double f[3];
    for (int i = 0; i < 3; ++i) f[i] = r[i][0] * force[0] + r[i][1] * force[1] + r[i][2] * force[2];
    for (int i = 0; i < 3; ++i) force[i] = f[i];  // inertial
  }
  static double W(double t) {  // (88), windows [15, 45) and [65, 85)
    double tau;
    if (t >= 15 && t < 45)
      tau = t - 30;
    else if (t >= 65 && t < 85)
      tau = t - 65;
    else
      return 0.0;
    return 0.5 * std::sin(tau / 31) + 0.3 * std::sin(tau / 7) + 0.08 * std::sin(tau / 2) +
           0.056 * std::sin(tau / 11);
  }
  /// The state derivative with W1..W3 = w and d1..d3 = d at this stage.
  std::array<double, 12> f(const std::array<double, 3>& w, double d, const std::array<double, 12>& s) const {
    const double k = std::sqrt(2.0) / 2 * 0.23, kap = 3.2320e-7 / 2.9842e-5, b = 2.9842e-5, jh = 2.8385e-5;
    const double u3 = F[0] + F[1] + F[2] + F[3] + F[4] + F[5] + F[6] + F[7];
    const double u4 = k * (F[4] + F[5] + F[6] + F[7] - F[0] - F[1] - F[2] - F[3]);
    const double u5 = k * (F[2] + F[3] + F[4] + F[5] - F[0] - F[1] - F[6] - F[7]);
    const double* Q = air ? Fc : F;  // what sets each rotor's torque and speed
    const double u6 = kap * (Q[1] + Q[2] + Q[5] + Q[6] - Q[0] - Q[3] - Q[4] - Q[7]);
    double om = 0;
    const int sign[8] = {-1, 1, 1, -1, -1, 1, 1, -1};
    for (int j = 0; j < 8; ++j) om += sign[j] * std::sqrt(std::max(Q[j], 0.0) / b);
    double fa[3] = {0, 0, 0}, ma[3] = {0, 0, 0};
    if (drag) rotor_drag(s, fa, ma);
    // s: x dx y dy z dz phi dphi theta dtheta psi dpsi
    const double ph = s[6], th = s[8], ps = s[10];
    const double v1 = std::cos(ph) * std::sin(th) * std::cos(ps) + std::sin(ph) * std::sin(ps);
    const double v2 = std::cos(ph) * std::sin(th) * std::sin(ps) - std::sin(ph) * std::cos(ps);
    return {s[1],
            -5.5670e-4 / m * s[1] + u3 / m * v1 + w[0] + fa[0] / m,
            s[3],
            -5.5670e-4 / m * s[3] + u3 / m * v2 + w[1] + fa[1] / m,
            s[5],
            -6.3540e-4 / m * s[5] + std::cos(ph) * std::cos(th) / m * u3 - 9.81 + w[2] + fa[2] / m,
            s[7],
            (iy - iz) / ix * s[9] * s[11] - 5.5670e-4 / ix * s[7] * s[7] - jh / ix * om * s[9] + u4 / ix + d +
                ma[0] / ix,
            s[9],
            (iz - ix) / iy * s[7] * s[11] - 5.5670e-4 / iy * s[9] * s[9] + jh / iy * om * s[7] + u5 / iy + d +
                ma[1] / iy,
            s[11],
            (ix - iy) / iz * s[7] * s[9] - 6.3540e-4 / iz * s[11] * s[11] + u6 / iz + d + ma[2] / iz};
  }
};

/// What a stage of the RK4 step from row k sees: W1..W3 and d1..d3 (all axes alike).
struct StageDisturbance {
  std::array<double, 3> w;
  double d;
};

/// Steps (47) by RK4 from every row to the next and returns the worst residual in acceleration
/// against the next row's velocities; `disturbance(k, stage)` gives stage 0 (t), 1 (t + h/2) or
/// 2 (t + h, left limit) of the step from row k. Rows resting on the ground are skipped.
template <class D>
double worst_residual(const std::vector<TelemetryRow>& rows, double h, int* checked, D disturbance,
                      int cc = -1, bool drag = false) {
  const int cx = column("x"), cf = column("F1"), cm = column("m");
  const bool air = cc >= 0;  // the commands' column: the air's factors are on
  // Row order: x y z dx dy dz phi theta psi dphi dtheta dpsi → model order x dx y dy ...
  const int order[12] = {0, 3, 1, 4, 2, 5, 6, 9, 7, 10, 8, 11};
  double worst = 0.0;
  *checked = 0;
  for (std::size_t k = 0; k + 1 < rows.size(); ++k) {
    const auto& row = rows[k].v;
    const auto& next = rows[k + 1].v;
    if (row[cx + 2] <= 0.0 && next[cx + 2] <= 0.0) continue;  // resting on the ground
    RowModel model{row[cm], row[cm + 1], row[cm + 2], row[cm + 3], {}};
    for (int j = 0; j < 8; ++j) model.F[j] = row[cf + j];
    for (int j = 0; j < 8; ++j) model.Fc[j] = air ? row[cc + j] : 0.0;
    model.air = air;
    model.drag = drag;
    std::array<double, 12> s;
    for (int i = 0; i < 12; ++i) s[i] = row[cx + order[i]];
    auto add = [](std::array<double, 12> a, const std::array<double, 12>& b, double f) {
      for (int i = 0; i < 12; ++i) a[i] += f * b[i];
      return a;
    };
    const StageDisturbance d0 = disturbance(k, 0), dh = disturbance(k, 1), d1 = disturbance(k, 2);
    const auto k1 = model.f(d0.w, d0.d, s);
    const auto k2 = model.f(dh.w, dh.d, add(s, k1, h / 2));
    const auto k3 = model.f(dh.w, dh.d, add(s, k2, h / 2));
    const auto k4 = model.f(d1.w, d1.d, add(s, k3, h));
    for (int i = 1; i < 12; i += 2) {  // velocities: residual in acceleration
      const double predicted = s[i] + h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
      worst = std::max(worst, std::abs(predicted - next[cx + order[i]]) / h);
    }
    ++*checked;
  }
  return worst;
}

TEST(SimulationTest, RecordedRowsSatisfyTheEquationsOfMotion) {
  const config::RunConfig c = parse(json{
      {"scenario", "paper"}, {"controller", {{"type", "pid"}}}, {"record_every", 1}, {"duration", 70.0}});
  RowCollector rows;
  const HeadlessResult r = run_headless(c, &rows);
  ASSERT_EQ(r.outcome.status, RunStatus::completed);
  ASSERT_EQ(rows.rows.size(), 70000u);
  const int cw = column("W1");
  const double h = 0.001;
  for (const auto& row : rows.rows) EXPECT_NEAR(row.v[cw], RowModel::W(row.v[0]), 1e-15);
  int checked = 0;
  const double worst = worst_residual(rows.rows, h, &checked, [&](std::size_t k, int stage) {
    const double t = rows.rows[k].v[0];
    const double ts = stage == 0 ? t : stage == 1 ? t + h / 2 : std::nextafter(t + h, t);
    const double w = RowModel::W(ts);
    return StageDisturbance{{w, w, w}, 0.1 * w};
  });
  EXPECT_GT(checked, 69000);
  EXPECT_LT(worst, 1e-8);
}

// The air on `paper` (all three effects): the rows' thrusts are the commands times each pair's
// interference factor (sim::pair_factors, unit-tested by hand) and the ground-effect factor of
// each hub's height (Cheeseman-Bennett written out here, held below R/2), and the accelerations
// recomputed from the rows with the rotor drag written out above match the next rows'.
TEST(SimulationTest, RecordedRowsSatisfyTheEquationsOfMotionWithTheAir) {
  const config::RunConfig c = parse(json{{"scenario", "paper"},
                                         {"controller", {{"type", "pid"}}},
                                         {"record_every", 1},
                                         {"duration", 40.0},
                                         {"plant",
                                          {{"aero",
                                            {{"coaxial", {{"enabled", true}}},
                                             {"drag", {{"enabled", true}}},
                                             {"ground_effect", {{"enabled", true}}}}}}}});
  RowCollector rows;
  const HeadlessResult r = run_headless(c, &rows);
  ASSERT_EQ(r.outcome.status, RunStatus::completed) << r.outcome.reason;
  const auto names = run_telemetry_columns(c);  // pid has no estimate columns before F_cmd1..8
  const int cc = static_cast<int>(std::find(names.begin(), names.end(), "F_cmd1") - names.begin());
  const int cf = column("F1"), cz = column("z"), cphi = column("phi");
  const double k = std::sqrt(2.0) / 2 * 0.23, R = 0.127;
  const double hx[8] = {k, k, -k, -k, -k, -k, k, k}, hy[8] = {-k, -k, -k, -k, k, k, k, k};
  double worst_factor = 0.0, most_ground = 1.0;
  for (const auto& row : rows.rows) {
    const double ph = row.v[cphi], th = row.v[cphi + 1];
    for (int j = 0; j < 8; j += 2) {
      const sim::PairFactors p = sim::pair_factors({row.v[cc + j], row.v[cc + j + 1]}, c.plant.air.pair());
      for (int i : {j, j + 1}) {
        const double hub = row.v[cz] - std::sin(th) * hx[i] + std::cos(th) * std::sin(ph) * hy[i] +
                           std::cos(th) * std::cos(ph) * (i % 2 == 0 ? 0.2 : 0.12);
        const double q = R / (4.0 * std::max(hub, 0.5 * R)), ground = 1.0 / (1.0 - q * q);
        most_ground = std::max(most_ground, ground);
        const double want = row.v[cc + i] * (i == j ? p.thrust.upper : p.thrust.lower) * ground;
        worst_factor = std::max(worst_factor, std::abs(row.v[cf + i] - want));
      }
    }
  }
  EXPECT_LT(worst_factor, 1e-12);
  EXPECT_GT(most_ground, 1.07);  // on the ground at the start, the lower disks at 0.94 R
  const double h = 0.001;
  int checked = 0;
  // the paper's W at each RK4 stage time of row k (the last stage sees t + h's left limit)
  const auto paper_wind = [&](std::size_t k, int stage) {
    const double t = rows.rows[k].v[0];
    const double ts = stage == 0 ? t : stage == 1 ? t + h / 2 : std::nextafter(t + h, t);
    const double w = RowModel::W(ts);
    return StageDisturbance{{w, w, w}, 0.1 * w};
  };
  const double worst = worst_residual(rows.rows, h, &checked, paper_wind, cc, true);
  EXPECT_GT(checked, 39000);
  EXPECT_LT(worst, 1e-8);
  // and without the drag terms the same rows do not satisfy it: the drag is in the plant
  const double without = worst_residual(rows.rows, h, &checked, paper_wind, cc, false);
  EXPECT_GT(without, 1e-4);
}

// Dryden turbulence is a drag force, linear in time over a plant step: the stages see the force
// of row k, the mean of rows k and k + 1, and that of row k + 1, each over the mass of row k (the
// mass in force over the step). A row's W is that force over its own mass, so the force is W × m.
// A mass change mid-run checks that W is the force over the mass in force.
TEST(SimulationTest, RecordedRowsSatisfyTheEquationsOfMotionInDrydenTurbulence) {
  const config::RunConfig c = parse(json{{"scenario", "hover"},
                                         {"controller", {{"type", "it2_adaptive"}}},
                                         {"record_every", 1},
                                         {"disturbances", {{"wind", "dryden"}, {"gusts", json::array()}}},
                                         {"variations", {{{"t", 12.0}, {"mass_scale", 1.2}}}}});
  RowCollector rows;
  const HeadlessResult r = run_headless(c, &rows);
  ASSERT_EQ(r.outcome.status, RunStatus::completed);
  ASSERT_EQ(rows.rows.size(), 20000u);
  const int cw = column("W1"), cm = column("m");
  const auto force = [&](std::size_t k, int i) { return rows.rows[k].v[cw + i] * rows.rows[k].v[cm]; };
  int checked = 0;
  const double worst = worst_residual(rows.rows, 0.001, &checked, [&](std::size_t k, int stage) {
    const double m = rows.rows[k].v[cm];
    StageDisturbance d{{}, 0.0};
    for (int i = 0; i < 3; ++i)
      d.w[i] = stage == 0   ? force(k, i) / m
               : stage == 1 ? 0.5 * (force(k, i) + force(k + 1, i)) / m
                            : force(k + 1, i) / m;
    return d;
  });
  EXPECT_GT(checked, 19000);
  EXPECT_LT(worst, 1e-8);
  EXPECT_NE(rows.rows[5000].v[cw], rows.rows[5001].v[cw]);  // it does blow
}

TEST(SimulationTest, WindScaleScalesThePapersWindAndTorqueInTheRows) {
  const config::RunConfig c = parse(json{{"scenario", "paper"},
                                         {"controller", {{"type", "pid"}}},
                                         {"duration", 40.0},
                                         {"record_every", 100},
                                         {"disturbances", {{"wind_scale", 1.5}}}});
  RowCollector rows;
  ASSERT_EQ(run_headless(c, &rows).outcome.status, RunStatus::completed);
  const int cw = column("W1"), cd = column("d1");
  int windy = 0;
  for (const auto& row : rows.rows) {
    const double w = 1.5 * RowModel::W(row.v[0]);
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(row.v[cw + i], w) << row.v[0];
      EXPECT_EQ(row.v[cd + i], 0.1 * w) << row.v[0];
    }
    windy += w != 0.0;
  }
  EXPECT_GT(windy, 200);
}

TEST(SimulationTest, DrydenTurbulenceIsTheSameForTheSameSeed) {
  const config::RunConfig c = parse(json{{"scenario", "hover"},
                                         {"controller", {{"type", "pid"}}},
                                         {"record_every", 7},
                                         {"disturbances", {{"wind", "dryden"}}}});
  CsvCollector a, b;
  run_headless(c, &a);
  run_headless(c, &b);
  EXPECT_EQ(a.csv, b.csv);
  config::RunConfig other = c;
  other.seed = 2;
  CsvCollector d;
  run_headless(other, &d);
  EXPECT_NE(a.csv, d.csv);
}

/// The RMS over the rows after `from` [s] of |W| (W1..W3 together).
double w_rms(const std::vector<TelemetryRow>& rows, double from) {
  const int cw = column("W1");
  double sum = 0.0;
  int n = 0;
  for (const auto& row : rows)
    if (row.v[0] >= from) {
      for (int i = 0; i < 3; ++i) sum += row.v[cw + i] * row.v[cw + i];
      ++n;
    }
  return std::sqrt(sum / n);
}

// The default turbulence (light, 10 m, c_d = 0.25 kg/s) gives |W| an RMS of 2.20 m/s × c_d / m
// = 0.34 m/s² in theory. A 20 s hover spans only 2.5 correlation times of u (L_u/V = 7.9 s), so
// one run's figure scatters: 0.21 to 0.44 m/s² over seeds 1 to 8 (README). The adaptive
// controller holds both scenarios through it.
TEST(SimulationTest, It2AdaptiveFliesHoverAndPaperInDefaultDrydenTurbulence) {
  for (const char* scenario : {"hover", "paper"}) {
    const config::RunConfig c = parse(json{{"scenario", scenario},
                                           {"controller", {{"type", "it2_adaptive"}}},
                                           {"record_every", 10},
                                           {"disturbances", {{"wind", "dryden"}, {"gusts", json::array()}}}});
    RowCollector rows;
    const HeadlessResult r = run_headless(c, &rows);
    ASSERT_EQ(r.outcome.status, RunStatus::completed) << scenario << ": " << r.outcome.reason;
    const double rms = w_rms(rows.rows, 0.0);
    EXPECT_GT(rms, 0.15) << scenario;
    EXPECT_LT(rms, 0.6) << scenario;
    for (int a : {sim::kMx, sim::kMy, sim::kMz}) EXPECT_LT(r.metrics.max_abs_error[a], 0.05) << scenario;
    EXPECT_GT(r.metrics.max_abs_error[sim::kMx], 1e-3) << scenario;  // it visibly blows
  }
}

TEST(SimulationTest, PidHoldsHoverThroughWindAndGust) {
  const config::RunConfig c = parse(json{{"scenario", "hover"}, {"controller", {{"type", "pid"}}}});
  const HeadlessResult r = run_headless(c, nullptr);
  ASSERT_EQ(r.outcome.status, RunStatus::completed);
  EXPECT_LT(r.metrics.max_abs_error[sim::kMx], 0.08);
  EXPECT_LT(r.metrics.max_abs_error[sim::kMy], 0.08);
  EXPECT_LT(r.metrics.max_abs_error[sim::kMz], 0.08);
  EXPECT_GE(r.metrics.min_thrust, 0.0);
  EXPECT_LE(r.metrics.max_thrust, 6.0);
}

TEST(SimulationTest, EveryPresetCompletesWithPid) {
  for (const char* s : {"hover", "paper_nominal", "paper", "helix", "figure8", "rotor_failure"}) {
    const HeadlessResult r =
        run_headless(parse(json{{"scenario", s}, {"controller", {{"type", "pid"}}}}), nullptr);
    EXPECT_EQ(r.outcome.status, RunStatus::completed) << s << ": " << r.outcome.reason;
    EXPECT_LT(r.metrics.rmse[sim::kMz], 0.05) << s;
  }
}

TEST(SimulationTest, PidMeetsTheBaselineTargetOnThePaperScenario) {
  const HeadlessResult r =
      run_headless(parse(json{{"scenario", "paper"}, {"controller", {{"type", "pid"}}}}), nullptr);
  ASSERT_EQ(r.outcome.status, RunStatus::completed);
  for (int a : {sim::kMx, sim::kMy, sim::kMz}) EXPECT_LE(r.metrics.rmse[a], 0.01) << sim::kMetricAxisNames[a];
}

// A gust in the config is an event when it starts, as a commanded one is, so the plots mark it.
TEST(SimulationTest, ConfiguredGustsAreEventsInStartOrder) {
  const HeadlessResult r =
      run_headless(parse(json{{"scenario", "hover"},
                              {"controller", {{"type", "pid"}}},
                              {"duration", 4.0},
                              {"disturbances",
                               {{"gusts",
                                 {{{"t", 3.0}, {"duration", 0.5}, {"accel", {0, 1, 0}}},
                                  {{"t", 1.5}, {"duration", 0.25}, {"accel", {2, 0, 0}}},
                                  {{"t", 9.0}, {"duration", 1.0}, {"accel", {0, 0, 1}}}}}}}}),
                   nullptr);
  ASSERT_EQ(r.outcome.status, RunStatus::completed) << r.outcome.reason;
  ASSERT_EQ(r.events.size(), 2u);  // the third starts after the flight
  EXPECT_EQ(r.events[0].kind, "gust");
  EXPECT_DOUBLE_EQ(r.events[0].t, 1.5);
  // Marked as the config's: a re-flight of the config reproduces it, unlike a commanded gust.
  EXPECT_EQ(r.events[0].detail, "[2, 0, 0] m/s^2 for 0.25 s (in the config)");
  EXPECT_EQ(r.events[1].kind, "gust");
  EXPECT_DOUBLE_EQ(r.events[1].t, 3.0);
}

TEST(SimulationTest, RotorFailureIsFlownOnThePartner) {
  const config::RunConfig c =
      parse(json{{"scenario", "rotor_failure"}, {"controller", {{"type", "pid"}}}, {"record_every", 100}});
  RowCollector rows;
  const HeadlessResult r = run_headless(c, &rows);
  ASSERT_EQ(r.outcome.status, RunStatus::completed);
  EXPECT_LT(r.metrics.max_abs_error[sim::kMx], 0.01);
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_EQ(r.events[0].kind, "fault");
  EXPECT_DOUBLE_EQ(r.events[0].t, 30.0);
  const auto& late = rows.rows.back().v;
  EXPECT_EQ(late[column("F3")], 0.0);
  EXPECT_GT(late[column("F4")], 3.0);  // the partner carries nearly two shares
}

TEST(SimulationTest, TiltBeyondEightyDegreesDiverges) {
  const config::RunConfig c = parse(json{{"scenario", "hover"},
                                         {"controller", {{"type", "pid"}}},
                                         {"initial_state", {{"z", 5.0}, {"phi", 1.45}}}});
  const HeadlessResult r = run_headless(c, nullptr);
  EXPECT_EQ(r.outcome.status, RunStatus::diverged);
  EXPECT_NE(r.outcome.reason.find("tilt"), std::string::npos);
}

TEST(SimulationTest, FallingOntoTheGroundIsACrash) {
  const config::RunConfig c = parse(json{{"scenario", "hover"},
                                         {"controller", {{"type", "pid"}}},
                                         {"initial_state", {{"z", 10.0}}},
                                         {"plant", {{"thrust_max", 0.5}}}});
  const HeadlessResult r = run_headless(c, nullptr);
  EXPECT_EQ(r.outcome.status, RunStatus::diverged);
  EXPECT_NE(r.outcome.reason.find("crashed"), std::string::npos);
  EXPECT_NEAR(r.outcome.t, std::sqrt(2 * 10.0 / 9.81) * 1.07,
              0.2);  // in free fall (thrust 4 N of 15.7 N weight)
}

TEST(SimulationTest, RestingOnTheGroundHoldsUntilThrustLifts) {
  const config::RunConfig c = parse(json{{"scenario", "hover"},
                                         {"controller", {{"type", "pid"}}},
                                         {"plant", {{"mass", 5.0}}},
                                         {"duration", 3.0}});
  RowCollector rows;
  const HeadlessResult r = run_headless(c, &rows);
  // 5 kg cannot lift off with 48 N: it rests, and ends grounded (infeasible from the start).
  EXPECT_EQ(r.outcome.status, RunStatus::grounded);
  EXPECT_EQ(r.metrics.verdict->cause, sim::VerdictCause::infeasible);
  for (const auto& row : rows.rows) EXPECT_EQ(row.v[column("z")], 0.0);
}

TEST(SimulationTest, LiveCommandsTakeEffectAtTheNextStep) {
  const config::RunConfig c =
      parse(json{{"scenario", "hover"}, {"controller", {{"type", "pid"}}}, {"record_every", 1}});
  Simulation sim(c);
  RowCollector rows;
  sim.advance(6000, &rows);  // 6 s
  sim.command_fault(5, 0.0, true);
  sim.command_gust({0.0, 0.0, 1.0}, 0.5);
  sim.command_mass(1.2);
  sim.command_setpoint({1.0, 0.0, 2.0, 0.0}, 2.0);
  sim.advance(4000, &rows);
  ASSERT_EQ(sim.events().size(), 4u);
  EXPECT_DOUBLE_EQ(sim.events()[0].t, 6.0);
  const auto& after = rows.rows[6000].v;
  EXPECT_DOUBLE_EQ(after[0], 6.0);
  EXPECT_EQ(after[column("F5")], 0.0);
  EXPECT_DOUBLE_EQ(after[column("W3")], 1.0);
  EXPECT_DOUBLE_EQ(after[column("m")], 1.6 * 1.2);
  const auto& end = rows.rows.back().v;
  EXPECT_NEAR(end[column("z_d")], 2.0, 1e-12);
  EXPECT_NEAR(end[column("x")], 1.0, 0.05);
}

}  // namespace
}  // namespace octosim::engine
