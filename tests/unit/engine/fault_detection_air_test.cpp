// Fault detection with the coaxial interference on and the allocator told the air's prior: the
// detector predicts with what the allocator believes (prior ⊙ λ̂), and its estimate reaches the
// allocator with the prior kept apart (engine/simulation.cpp tell_allocator).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "engine/simulation.hpp"
#include "engine_test_util.hpp"
#include "fdi_expectations.hpp"
#include "sim/coaxial_pair.hpp"

namespace octosim::engine {
namespace {

using nlohmann::json;
using testing::parse;

TEST(FaultDetectionAirTest, LossUnderTheInterferenceIsIsolatedAndTheAllocatorKeepsThePrior) {
  const sim::PairFactors air = sim::pair_factors({1.0, 1.0}, sim::CoaxialPairParams{});
  // Half lost: once isolated. (A rotor lost whole frees its partner, whose thrust factor jumps
  // to 1; the detector, which predicts with the prior, then isolates again and again.)
  for (int rotor : {1, 4}) {  // an upper and a lower rotor
    const std::string what = "rotor " + std::to_string(rotor);
    const config::RunConfig c = parse(json{
        {"scenario", "sensor_fusion"},
        {"duration", 15.0},
        {"plant", {{"aero", {{"coaxial", {{"enabled", true}, {"allocator_prior", true}}}}}}},
        {"faults", {{{"t", 9.0}, {"rotor", rotor}, {"effectiveness", 0.5}, {"known_to_allocator", false}}}}});
    Simulation s(c);
    s.advance(s.total_steps(), nullptr);
    ASSERT_EQ(s.outcome().status, RunStatus::completed) << what << ": " << s.outcome().reason;
    const sim::Metrics m = s.metrics();
    ASSERT_TRUE(m.fdi) << what;
    testing::expect_isolated_once(*m.fdi, rotor, what);
    if (HasFatalFailure()) return;
    const sim::ThrustAllocator& a = s.allocator();
    for (int j = 0; j < sim::kRotors; ++j) {
      const double prior = sim::is_upper_rotor(j) ? air.thrust.upper : air.thrust.lower;
      EXPECT_DOUBLE_EQ(a.effectiveness_prior()[j], prior) << what << ", rotor " << j + 1;
      if (j == rotor - 1) continue;
      EXPECT_EQ(a.known_effectiveness()[j], 1.0) << what << ", rotor " << j + 1;
      EXPECT_DOUBLE_EQ(a.believed_effectiveness()[j], prior) << what << ", rotor " << j + 1;
    }
    // The loss, relative to the prior (the partner's factor rises as the rotor weakens, so the
    // estimate is below 0.5), the detector's whole estimate, and the column that carries both.
    EXPECT_GT(a.known_effectiveness()[rotor - 1], 0.4) << what;
    EXPECT_LT(a.known_effectiveness()[rotor - 1], 0.95) << what;
    EXPECT_NEAR(a.believed_effectiveness()[rotor - 1], *m.fdi->lambda_hat, 1e-15) << what;
    EXPECT_NEAR(a.believed_effectiveness()[rotor - 1],
                a.effectiveness_prior()[rotor - 1] * a.known_effectiveness()[rotor - 1], 1e-15)
        << what;
    EXPECT_LT((a.effectiveness().col(rotor - 1) -
               a.nominal_effectiveness().col(rotor - 1) * a.believed_effectiveness()[rotor - 1])
                  .cwiseAbs()
                  .maxCoeff(),
              1e-15)
        << what;
  }
}

}  // namespace
}  // namespace octosim::engine
