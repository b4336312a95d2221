// Fault detection and isolation with motor lag (plant.motor_tau 0.03 s): the detector told only a
// prior of the motors' time constant (fdi.motor_tau_prior), never the plant's. Each rotor lost
// unannounced on `paper` over seeds 1-5, and the whole `paper` run without a fault.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "engine/run_report.hpp"
#include "engine/simulation.hpp"
#include "engine_test_util.hpp"
#include "fdi_expectations.hpp"

namespace octosim::engine {
namespace {

using nlohmann::json;
using testing::parse;

constexpr double kMotorTau = 0.03;  // [s] the plant's
constexpr double kPrior = 0.03;     // [s] the detector's; 0 flies the detector without a lag model

json lagged_paper(int seed) {
  return json{{"scenario", "paper"},
              {"seed", seed},
              {"sensors", {{"model", "imu_mocap"}}},
              {"estimator", {{"type", "ekf"}}},
              {"plant", {{"motor_tau", kMotorTau}}},
              {"fdi", {{"enabled", true}, {"motor_tau_prior", kPrior}}}};
}

class LostRotorWithMotorLag : public ::testing::TestWithParam<int> {};

// Predicting from the commanded thrusts as they are (motor_tau_prior 0) the residual takes the lag
// for faults: 5-22 false alarms in every one of these 40 flights, 13 never isolate the lost rotor.
TEST_P(LostRotorWithMotorLag, IsIsolatedWithinAQuarterSecondWithoutAFalseAlarm) {
  const int rotor = GetParam();
  for (int seed = 1; seed <= 5; ++seed) {
    const std::string what = "rotor " + std::to_string(rotor) + ", seed " + std::to_string(seed);
    json doc = lagged_paper(seed);
    doc["duration"] =
        35.0;  // the fault at 30 s and its refinement; the mass step at 60 s is not the detector's
    doc["faults"] = {{{"t", 30.0}, {"rotor", rotor}, {"effectiveness", 0.0}, {"known_to_allocator", false}}};
    const HeadlessResult r = run_headless(parse(doc), nullptr);
    ASSERT_EQ(r.outcome.status, RunStatus::completed) << what << ": " << r.outcome.reason;
    ASSERT_TRUE(r.metrics.fdi) << what;
    const sim::FdiMetrics& f = *r.metrics.fdi;
    testing::expect_isolated_once(f, rotor, what);
    if (::testing::Test::HasFatalFailure()) return;
    // Mostly 0 to 0.06; 0.23 once (rotor 6, seed 5), where the refinement fits the residual's noise
    // to the little thrust the allocator still commands: the rotor is still taken for mostly lost.
    EXPECT_LE(*f.lambda_hat, 0.25) << what;
  }
}

INSTANTIATE_TEST_SUITE_P(EachRotor, LostRotorWithMotorLag, ::testing::Range(1, 9),
                         [](const ::testing::TestParamInfo<int>& i) {
                           return "Rotor" + std::to_string(i.param);
                         });

TEST(FaultDetectionWithMotorLagTest, NoFalseAlarmOverThePapersWholeTest) {
  // Wind and torque of (88), +50 % mass and +75 % inertia at 60 s, 120 s. Without the lag model
  // seed 2 raises 19 false alarms on imu_mocap and diverges after 26 on imu_gnss.
  for (const char* model : {"imu_mocap", "imu_gnss"}) {
    json doc = lagged_paper(2);
    doc["sensors"]["model"] = model;
    const HeadlessResult r = run_headless(parse(doc), nullptr);
    ASSERT_EQ(r.outcome.status, RunStatus::completed) << model << ": " << r.outcome.reason;
    ASSERT_TRUE(r.metrics.fdi) << model;
    EXPECT_EQ(r.metrics.fdi->detections, 0) << model;
    EXPECT_EQ(r.metrics.fdi->false_alarms, 0) << model;
  }
}

}  // namespace
}  // namespace octosim::engine
