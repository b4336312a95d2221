// The judge on built flights, one of each cause (sim/flight_verdict.hpp), flown whole.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "engine/run_report.hpp"
#include "engine/simulation.hpp"
#include "engine_test_util.hpp"

namespace octosim::engine {
namespace {

using nlohmann::json;
using testing::parse;

const sim::VerdictMetrics& verdict(const HeadlessResult& r) {
  if (!r.metrics.verdict) throw std::runtime_error("no verdict");
  return *r.metrics.verdict;
}

/// A flight that could never hold its reference: grounded, infeasible at t = 0.
void expect_grounded_infeasible_from_the_start(const HeadlessResult& r) {
  EXPECT_EQ(r.outcome.status, RunStatus::grounded) << r.outcome.reason;
  const sim::VerdictMetrics& v = verdict(r);
  EXPECT_EQ(v.cause, sim::VerdictCause::infeasible);
  ASSERT_TRUE(v.infeasible_at);
  EXPECT_EQ(*v.infeasible_at, 0.0);
}

TEST(FlightVerdictTest, FortyKilogramsOnEightSixNewtonRotorsIsGroundedAndInfeasibleFromTheStart) {
  const HeadlessResult r = run_headless(parse(json{{"scenario", "hover"},
                                                   {"controller", {{"type", "pid"}}},
                                                   {"plant", {{"mass", 40.0}}},
                                                   {"duration", 3.0}}),
                                        nullptr);
  ASSERT_NO_FATAL_FAILURE(expect_grounded_infeasible_from_the_start(r));
  const sim::VerdictMetrics& v = verdict(r);
  // By hand: at t = 0 the reference is at rest (a quintic climb) and no wind blows yet, so the
  // need is 40 kg × 9.81 m/s² = 392.4 N, and all eight rotors at 6 N give 48 N with no torque.
  EXPECT_NEAR(*v.margin_at_infeasible, 48.0 - 392.4, 1e-9);
  EXPECT_NEAR(*v.capacity_at_infeasible, 48.0 / 392.4, 1e-12);
  ASSERT_FALSE(r.events.empty());
  EXPECT_EQ(r.events[0].kind, "infeasible");
  EXPECT_EQ(r.events[0].t, 0.0);
  EXPECT_NE(r.events[0].detail.find("thrust margin -344.4 N of 392.4 N needed"), std::string::npos)
      << r.events[0].detail;
  EXPECT_NE(r.outcome.reason.find("resting on the ground"), std::string::npos) << r.outcome.reason;
  EXPECT_NE(r.outcome.reason.find("; infeasible: from t = 0 s"), std::string::npos) << r.outcome.reason;
  EXPECT_NE(r.outcome.reason.find("judged on the true plant"), std::string::npos);
  const json m = metrics_to_json(r.metrics);
  EXPECT_EQ(m["verdict"]["cause"], "infeasible");
}

TEST(FlightVerdictTest, AThrustTooLowForTheTrueMassIsGroundedThoughFeasible) {
  // No z feedback and a prior of 1 kg: the PID asks 9.81 N of a 1.6 kg vehicle that needs 15.7 N
  // and has 48 N. It never leaves the ground, no rotor near a limit: the cause is `grounded`.
  const HeadlessResult r = run_headless(parse(json{{"scenario", "hover"},
                                                   {"controller",
                                                    {{"type", "pid"},
                                                     {"prior", {{"mass", 1.0}}},
                                                     {"pid", {{"z", {{"kp", 0}, {"ki", 0}, {"kd", 0}}}}}}},
                                                   {"duration", 4.0}}),
                                        nullptr);
  EXPECT_EQ(r.outcome.status, RunStatus::grounded) << r.outcome.reason;
  const sim::VerdictMetrics& v = verdict(r);
  EXPECT_EQ(v.cause, sim::VerdictCause::grounded);
  EXPECT_FALSE(v.infeasible_at);
  EXPECT_GT(v.min_margin, 30.0);  // 48 N against at most 1.6 × 9.81 plus the climb
  EXPECT_LT(v.longest_saturation, sim::kSaturatedFor);
  EXPECT_NE(r.outcome.reason.find("; grounded: feasible throughout"), std::string::npos) << r.outcome.reason;
}

TEST(FlightVerdictTest, AStrongGustSaturatesAFeasibleFlightUntilItIsLost) {
  // 25 m/s² sideways and 5 m/s² down for 2 s: holding the reference needs
  // 1.6 × |(−25, 0, 9.81 + 5)| = 46.5 N of 48 N, feasible throughout, but the PID, allowed to tilt
  // 1.4 rad, asks more than the rotors give (at a limit, the demand not met) for over two seconds
  // and tips over. (At 22 m/s² and 1.3 rad it now recovers: the allocation keeps roll and pitch.)
  const HeadlessResult r = run_headless(
      parse(json{{"scenario", "hover"},
                 {"controller", {{"type", "pid"}, {"tilt_max", 1.4}}},
                 {"disturbances",
                  {{"gusts", json::array({{{"t", 6.0}, {"duration", 2.0}, {"accel", {25.0, 0.0, -5.0}}}})}}},
                 {"duration", 10.0}}),
      nullptr);
  EXPECT_EQ(r.outcome.status, RunStatus::diverged) << r.outcome.reason;
  const sim::VerdictMetrics& v = verdict(r);
  EXPECT_EQ(v.cause, sim::VerdictCause::saturated);
  EXPECT_FALSE(v.infeasible_at);
  EXPECT_GT(v.min_margin, 0.0);
  EXPECT_NEAR(v.min_margin, 48.0 - 1.6 * std::hypot(25.0, 9.81 + 5.0), 0.05);  // drag at rest: none
  EXPECT_GE(v.longest_saturation, sim::kSaturatedFor);
  ASSERT_TRUE(v.saturated_at);
  EXPECT_GT(*v.saturated_at, 6.0);
  EXPECT_LT(*v.saturated_at, r.outcome.t);
  EXPECT_NE(r.outcome.reason.find("; saturated: feasible throughout"), std::string::npos) << r.outcome.reason;
}

TEST(FlightVerdictTest, AnUndampedPositionLoopIsUnstableThoughFeasibleAndUnsaturated) {
  // No derivative gain on x and a stiff proportional one, in the air with 1.4 rad of tilt allowed:
  // the x oscillation grows until the tilt passes 80°, with the rotors well within their limits.
  const HeadlessResult r = run_headless(
      parse(json{
          {"scenario", "hover"},
          {"initial_state", {{"z", 1.5}}},
          {"controller", {{"type", "pid"}, {"tilt_max", 1.4}, {"pid", {{"x", {{"kp", 100}, {"kd", 0}}}}}}},
          {"duration", 20.0}}),
      nullptr);
  EXPECT_EQ(r.outcome.status, RunStatus::diverged) << r.outcome.reason;
  const sim::VerdictMetrics& v = verdict(r);
  EXPECT_EQ(v.cause, sim::VerdictCause::unstable);
  EXPECT_FALSE(v.infeasible_at);
  EXPECT_GT(v.min_margin, 30.0);
  EXPECT_LT(v.longest_saturation, sim::kSaturatedFor);
  EXPECT_NE(r.outcome.reason.find("tilt exceeded 80 deg; unstable: feasible throughout"), std::string::npos)
      << r.outcome.reason;
}

TEST(FlightVerdictTest, ARotorPinnedAtALimitAfterAFaultWithTheDemandMetIsNotSaturation) {
  // 2.4 kg, rotor 3 lost at 2 s, the allocator told: from then on the allocation holds a rotor at
  // a limit at most steps (saturation_fraction counts those; the judge of the last build saw 4.5 s
  // without a break), yet it meets every demand, so the judge's saturation (a limit AND a demand
  // not met) never runs.
  const HeadlessResult r = run_headless(
      parse(json{
          {"scenario", "hover"},
          {"controller", {{"type", "it2_adaptive"}}},
          {"plant", {{"mass", 2.4}}},
          {"faults",
           json::array({{{"t", 2.0}, {"rotor", 3}, {"effectiveness", 0.0}, {"known_to_allocator", true}}})},
          {"duration", 8.0}}),
      nullptr);
  EXPECT_EQ(r.outcome.status, RunStatus::completed) << r.outcome.reason;
  EXPECT_GT(r.metrics.saturation_fraction, 0.5);
  EXPECT_LT(verdict(r).longest_saturation, 0.01);
  EXPECT_FALSE(verdict(r).saturated_at);
}

TEST(FlightVerdictTest, ANominalHoverCompletesWithNoCause) {
  const HeadlessResult r = run_headless(
      parse(json{{"scenario", "hover"}, {"controller", {{"type", "pid"}}}, {"duration", 6.0}}), nullptr);
  EXPECT_EQ(r.outcome.status, RunStatus::completed);
  EXPECT_TRUE(r.outcome.reason.empty());
  EXPECT_EQ(verdict(r).cause, sim::VerdictCause::none);
  EXPECT_GT(verdict(r).min_margin, 30.0);
  EXPECT_EQ(metrics_to_json(r.metrics)["verdict"]["cause"], nullptr);
}

// The speed model's top speed caps the thrust below thrust_max: the judge counts the cap (it
// once judged 200 rad/s rotors by their 6 N rating and called the flight merely saturated).
TEST(FlightVerdictTest, ATopSpeedTooLowToHoverIsInfeasibleFromTheStart) {
  const HeadlessResult r = run_headless(
      parse(json{{"scenario", "realistic_hover"}, {"plant", {{"omega_max", 200.0}}}, {"duration", 3.0}}),
      nullptr);
  ASSERT_NO_FATAL_FAILURE(expect_grounded_infeasible_from_the_start(r));
  const sim::VerdictMetrics& v = verdict(r);
  // By hand: eight rotors at b Ω_max² = 2.9842e-5 × 200² = 1.194 N against 1.6 kg × 9.81 m/s².
  EXPECT_NEAR(*v.capacity_at_infeasible, 8.0 * 2.9842e-5 * 200.0 * 200.0 / (1.6 * 9.81), 1e-3);
}

// A pack with its charge spent gives no power: an empty battery cannot hold a hover (it once
// delivered 650 J from the 5e-5 J a 1e-9 Ah pack holds).
TEST(FlightVerdictTest, AnEmptyBatteryGroundsTheFlightAndDeliversWhatItHeld) {
  const HeadlessResult r = run_headless(
      parse(json{
          {"scenario", "hover"}, {"battery", {{"enabled", true}, {"capacity", 1e-9}}}, {"duration", 3.0}}),
      nullptr);
  EXPECT_EQ(r.outcome.status, RunStatus::grounded) << r.outcome.reason;
  EXPECT_EQ(verdict(r).cause, sim::VerdictCause::infeasible);
  ASSERT_TRUE(r.metrics.battery);
  EXPECT_EQ(r.metrics.battery->soc_end, 0.0);
  // 4 cells × at most 4.2 V × 1e-9 Ah × 3600 s/h.
  EXPECT_LT(r.metrics.battery->energy_delivered, 4 * 4.2 * 1e-9 * 3600.0 * 1.0001);
}

}  // namespace
}  // namespace octosim::engine
