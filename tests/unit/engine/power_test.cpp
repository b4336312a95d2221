// The power model and the battery checked from what a flight records: the power recomputed from
// the recorded thrusts, the current and voltage from the circuit, the state of charge and energy
// from the currents, the thrust limit from the voltage; the energy metric from the rows; the
// battery event; the least-power split giving the same wrench for less energy.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "config/validate_power.hpp"
#include "engine/run_report.hpp"
#include "engine_test_util.hpp"
#include "sim/battery.hpp"
#include "sim/coaxial_split.hpp"
#include "sim/coaxial_x_effectiveness.hpp"
#include "sim/rotor_power.hpp"

namespace octosim::engine {
namespace {

using nlohmann::json;
using testing::column;
using testing::parse;
using testing::RowCollector;

// The electrical power of eight thrusts by hand: Σ F^1.5 / (FM √(2ρA) η).
double power_of(const TelemetryRow& r, int f1, const sim::RotorPowerParams& p) {
  const double q = std::sqrt(2 * p.air_density * M_PI * p.rotor_radius * p.rotor_radius);
  double sum = 0;
  for (int j = 0; j < 8; ++j) sum += std::pow(std::max(r.v[f1 + j], 0.0), 1.5);
  return sum / (p.figure_of_merit * q * p.drive_efficiency);
}

TEST(PowerTest, EnergyMetricIsTheRecordedPowerIntegrated) {
  const config::RunConfig c =
      parse(json{{"scenario", "paper_nominal"}, {"duration", 4.0}, {"record_every", 1}});
  RowCollector rows;
  const HeadlessResult r = run_headless(c, &rows);
  ASSERT_EQ(rows.rows.size(), 4000u);
  EXPECT_EQ(rows.rows[0].size, static_cast<int>(run_telemetry_columns(c).size()));  // no battery columns
  const int f1 = column(c, "F1");
  double energy = 0;
  for (const TelemetryRow& row : rows.rows)
    energy += power_of(row, f1, config::rotor_power_params(c)) * c.dt_control;
  EXPECT_NEAR(r.metrics.energy, energy, 1e-9 * energy);
  EXPECT_GT(energy, 100.0);  // about 130 W once airborne
  EXPECT_FALSE(r.metrics.battery.has_value());
}

TEST(PowerTest, BatteryPhysicsFromTheRows) {
  const config::RunConfig c = parse(json{{"scenario", "paper_nominal"},
                                         {"duration", 6.0},
                                         {"record_every", 1},
                                         {"battery", {{"enabled", true}, {"capacity", 0.05}}}});
  RowCollector rows;
  const HeadlessResult r = run_headless(c, &rows);
  const int f1 = column(c, "F1"), p = column(c, "P_elec"), i = column(c, "I_batt"), v = column(c, "V_batt"),
            e = column(c, "E_batt"), s = column(c, "soc"), fmax = column(c, "F_max");
  EXPECT_EQ(fmax, static_cast<int>(run_telemetry_columns(c).size()) - 1);  // last
  const double n = c.battery.cells, rb = n * c.battery.cell_resistance, dt = c.dt_control;
  const double v_full = n * sim::cell_open_circuit_voltage(1.0);
  ASSERT_EQ(rows.rows.size(), 6000u);
  EXPECT_DOUBLE_EQ(rows.rows[0].v[s], 1.0);
  EXPECT_DOUBLE_EQ(rows.rows[0].v[e], 0.0);
  EXPECT_DOUBLE_EQ(rows.rows[0].v[fmax], c.plant.thrust_max);  // at t = 0 the open-circuit voltage, full
  double energy = 0;
  for (std::size_t k = 0; k < rows.rows.size(); ++k) {
    const auto& row = rows.rows[k].v;
    ASSERT_NEAR(row[p], power_of(rows.rows[k], f1, config::rotor_power_params(c)), 1e-9 * (1 + row[p])) << k;
    ASSERT_NEAR(row[i] * row[v], row[p], 1e-9 * (1 + row[p])) << k;
    ASSERT_NEAR(row[v], n * sim::cell_open_circuit_voltage(row[s]) - row[i] * rb, 1e-9) << k;
    for (int j = 0; j < 8; ++j) ASSERT_LE(row[f1 + j], row[fmax] + 1e-12) << k;
    energy += row[p] * dt;
    if (k + 1 == rows.rows.size()) break;
    const auto& next = rows.rows[k + 1].v;
    ASSERT_NEAR(next[s], row[s] - row[i] * dt / (3600 * c.battery.capacity), 1e-12) << k;
    ASSERT_NEAR(next[e], row[e] + row[v] * row[i] * dt, 1e-9) << k;
    ASSERT_NEAR(next[fmax], c.plant.thrust_max * std::pow(row[v] / v_full, 2), 1e-12) << k;
  }
  // 50 mAh at about 8 A: the charge falls visibly, the voltage and the limit with it.
  EXPECT_LT(rows.rows.back().v[s], 0.8);
  EXPECT_LT(rows.rows.back().v[fmax], 0.9 * c.plant.thrust_max);
  ASSERT_TRUE(r.metrics.battery.has_value());
  const sim::BatteryMetrics& b = *r.metrics.battery;
  EXPECT_NEAR(r.metrics.energy, energy, 1e-9 * energy);
  EXPECT_NEAR(b.energy_delivered, energy, 1e-9 * energy);
  EXPECT_NEAR(b.soc_end, rows.rows.back().v[s] - rows.rows.back().v[i] * dt / (3600 * c.battery.capacity),
              1e-12);
}

TEST(PowerTest, HoverEnduranceIsTheChargeOverTheHoverPower) {
  const config::RunConfig c =
      parse(json{{"scenario", "hover"}, {"duration", 0.1}, {"battery", {{"enabled", true}}}});
  const HeadlessResult r = run_headless(c, nullptr);
  ASSERT_TRUE(r.metrics.battery.has_value());
  const sim::BatteryMetrics& b = *r.metrics.battery;
  // Eight rotors at m g / 8: 130.0 W (tests/unit/sim/rotor_power_test.cpp).
  EXPECT_NEAR(b.hover_power,
              8 * sim::RotorPower(config::rotor_power_params(c)).electrical(c.plant.mass * c.plant.g / 8),
              1e-9);
  // The light paper vehicle hovers until the pack is empty: the energy delivered is ∫ OCV dQ less the
  // R I² loss (I ≈ 8-12 A, R = 0.02 Ω: under 2 %), so hover_power × endurance is just below
  // 3600 C n ∫₀¹ OCV(s) ds.
  double mean = 0;
  for (int k = 0; k < 10000; ++k) mean += sim::cell_open_circuit_voltage((k + 0.5) / 1e4) / 1e4;
  const double chemical = 3600 * c.battery.capacity * c.battery.cells * mean;
  EXPECT_LT(b.hover_power * b.hover_endurance, chemical);
  EXPECT_GT(b.hover_power * b.hover_endurance, 0.97 * chemical);
  EXPECT_GT(b.hover_endurance, 1500.0);
}

TEST(PowerTest, BatteryEventWhenTheThrustLimitCannotHoldTheWeight) {
  // 2.5 kg on a nearly empty pack: as the voltage sags the eight limits fall below 24.5 N.
  const config::RunConfig c =
      parse(json{{"scenario", "hover"},
                 {"duration", 20.0},
                 {"plant", {{"mass", 2.5}}},
                 {"controller", {{"prior", {{"mass", 2.5}}}}},
                 {"battery", {{"enabled", true}, {"capacity", 0.05}, {"initial_soc", 0.2}}}});
  const HeadlessResult r = run_headless(c, nullptr);
  int short_events = 0, empty_events = 0;
  for (const FlightEvent& e : r.events) {
    if (e.kind != "battery") continue;
    if (e.detail.find("thrust capacity") == 0) ++short_events;
    if (e.detail.find("battery empty") == 0) ++empty_events;
  }
  EXPECT_EQ(short_events, 1);
  EXPECT_EQ(empty_events, 1);
}

TEST(PowerTest, MinPowerSplitKeepsTheWrenchAndCostsNoMore) {
  json doc{{"scenario", "paper_nominal"}, {"duration", 8.0}, {"record_every", 1}};
  const config::RunConfig equal = parse(doc);
  doc["power"] = {{"split", "min_power"}};
  const config::RunConfig split = parse(doc);
  RowCollector a_rows, b_rows;
  const HeadlessResult a = run_headless(equal, &a_rows), b = run_headless(split, &b_rows);
  const sim::Effectiveness m =
      sim::coaxial_x_effectiveness(equal.plant.arm, equal.plant.drag / equal.plant.lift);
  const int u3 = column(split, "u3"), c1 = column(split, "F_cmd1");
  double worst = 0;
  for (const TelemetryRow& row : b_rows.rows) {
    sim::Thrusts f;
    for (int j = 0; j < 8; ++j) f[j] = row.v[c1 + j];
    const sim::Vec4 u(row.v[u3], row.v[u3 + 1], row.v[u3 + 2], row.v[u3 + 3]);
    if ((f.array() > 1e-9).all() && (f.array() < split.plant.thrust_max - 1e-9).all())
      worst = std::max(worst, ((m * f - u).array() / sim::Vec4(1, 0.1, 0.1, 0.01).array()).abs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-8);
  EXPECT_LE(b.metrics.energy, a.metrics.energy * (1 + 1e-9));
  // Isolated rotors: the allocator's thrusts are nearly the least-power ones, the tracking unchanged.
  EXPECT_NEAR(b.metrics.rmse[sim::kMz], a.metrics.rmse[sim::kMz], 1e-3);
}

// With the coaxial interference on (and the allocator's prior), `paper` flown on the allocator's
// split and on the least-power one: the least-power flight spends less energy, and since the split
// holds the wrench the plant produces the tracking is the same (to 1e-7 m or rad of RMSE: only the
// rotors' speeds, in the gyroscopic term Ω̄, follow the split).
TEST(PowerTest, CoaxialSplitOnThePaperFlightSavesEnergyTrackingUnchanged) {
  json doc{{"scenario", "paper"},
           {"plant", {{"aero", {{"coaxial", {{"enabled", true}, {"allocator_prior", true}}}}}}}};
  const config::RunConfig equal = parse(doc);
  doc["power"] = {{"split", "min_power"}};
  const config::RunConfig split = parse(doc);
  const HeadlessResult a = run_headless(equal, nullptr), b = run_headless(split, nullptr);
  ASSERT_EQ(a.outcome.status, RunStatus::completed);
  ASSERT_EQ(b.outcome.status, RunStatus::completed);
  EXPECT_LT(b.metrics.energy, a.metrics.energy);
  for (int axis = 0; axis < sim::kMetricAxes; ++axis)
    EXPECT_NEAR(b.metrics.rmse[axis], a.metrics.rmse[axis], 1e-7) << axis;
  std::printf("paper, coaxial interference and prior: energy %.1f J allocator's split, %.1f J least-power\n",
              a.metrics.energy, b.metrics.energy);
}

}  // namespace
}  // namespace octosim::engine
