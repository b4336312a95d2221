#pragma once
/// What every in-flight fault-detection test asserts of a rotor lost unannounced: one isolation,
/// of that rotor, no false alarm, within a quarter second of the loss. A fatal failure returns
/// from here only: callers check ::testing::Test::HasFatalFailure() before reading λ̂.

#include <gtest/gtest.h>

#include <string>

#include "sim/metrics.hpp"

namespace octosim::engine::testing {

inline void expect_isolated_once(const sim::FdiMetrics& f, int rotor, const std::string& what) {
  EXPECT_EQ(f.detections, 1) << what;
  EXPECT_EQ(f.false_alarms, 0) << what;
  ASSERT_EQ(f.detected_rotor, rotor) << what;
  ASSERT_TRUE(f.detection_delay) << what;
  EXPECT_GT(*f.detection_delay, 0.0) << what;
  EXPECT_LE(*f.detection_delay, 0.25) << what;
}

}  // namespace octosim::engine::testing
