#include "engine/live_track.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "engine/telemetry_fanout.hpp"
#include "unit/engine/engine_test_util.hpp"

namespace octosim::engine {
namespace {

const std::vector<std::string> kColumns = {"t", "x", "y", "z", "x_d", "y_d", "z_d"};

/// Rows i in [first, first + n): t = i / 100, x = i, y = -i, z = 2, x_d = i + 0.5, y_d = 0, z_d = 3.
std::vector<double> rows(int first, int n) {
  std::vector<double> flat;
  for (int i = first; i < first + n; ++i)
    for (double v : {i / 100.0, double(i), -double(i), 2.0, i + 0.5, 0.0, 3.0}) flat.push_back(v);
  return flat;
}

TEST(ThinTrack, KeepsTheWindowInAtMostMaxPointsEndingAtTheLastRow) {
  const std::vector<double> flat = rows(0, 1000);  // t in [0, 9.99]
  std::vector<TrackPoint> out;
  thin_track(flat, 7, TrackColumns::of(kColumns), 9.99 - 2.0, 50, out);
  ASSERT_FALSE(out.empty());
  EXPECT_LE(out.size(), 50u);
  EXPECT_GE(out.size(), 40u);  // evenly spaced over 201 rows: a stride of 5, 41 points
  EXPECT_DOUBLE_EQ(out.back().t, 9.99);
  EXPECT_GE(out.front().t, 9.99 - 2.0 - 1e-12);
  for (std::size_t k = 1; k < out.size(); ++k)
    EXPECT_NEAR(out[k].t - out[k - 1].t, out[1].t - out[0].t, 1e-9);
  for (const TrackPoint& p : out) {
    EXPECT_DOUBLE_EQ(p.y, -p.x);
    EXPECT_DOUBLE_EQ(p.x_d, p.x + 0.5);
  }
}

TEST(ThinTrack, AShortWindowTakesEveryRow) {
  const std::vector<double> flat = rows(0, 30);
  std::vector<TrackPoint> out;
  thin_track(flat, 7, TrackColumns::of(kColumns), -100.0, 50, out);
  EXPECT_EQ(out.size(), 30u);
}

TEST(ThinTrack, NothingWithoutThePositionColumns) {
  const std::vector<double> flat = {0.0, 1.0, 0.01, 2.0};
  std::vector<TrackPoint> out;
  thin_track(flat, 2, TrackColumns::of({"t", "x"}), 0.0, 50, out);
  EXPECT_TRUE(out.empty());
}

TEST(FanoutTrack, TheLatestRowEvenWhenTheHistorySkippedIt) {
  testing::TestEncoder encoder;
  const config::RunConfig config = testing::parse(nlohmann::json{{"scenario", "hover"}, {"pace", 1}});
  TelemetryFanout fanout(encoder, "r1", config, kColumns, 10);  // a stride past 20 rows
  for (int i = 0; i < 301; i += 7) {
    const int n = std::min(7, 301 - i);
    const std::vector<double> flat = rows(i, n);
    fanout.publish(flat, {}, (i + n - 1) / 100.0, 0.25);
  }
  const LiveTrack k = fanout.track(1.0, 8);
  EXPECT_EQ(k.id, "r1");
  EXPECT_DOUBLE_EQ(k.sim_time, 3.0);
  EXPECT_DOUBLE_EQ(k.progress, 0.25);
  EXPECT_DOUBLE_EQ(k.pace, 1.0);
  ASSERT_TRUE(k.latest.has_value());
  EXPECT_DOUBLE_EQ(k.latest->t, 3.0);
  EXPECT_DOUBLE_EQ(k.latest->x, 300.0);
  EXPECT_DOUBLE_EQ(k.latest->x_d, 300.5);
  EXPECT_DOUBLE_EQ(k.z, 2.0);
  EXPECT_DOUBLE_EQ(k.z_d, 3.0);
  ASSERT_FALSE(k.trace.empty());
  EXPECT_LE(k.trace.size(), 8u);
  EXPECT_DOUBLE_EQ(k.trace.back().t, 3.0);
  EXPECT_GE(k.trace.front().t, 2.0 - 1e-12);
  for (std::size_t i = 1; i < k.trace.size(); ++i) EXPECT_LT(k.trace[i - 1].t, k.trace[i].t);
  EXPECT_TRUE(fanout.track(1.0, 0).trace.empty());
}

}  // namespace
}  // namespace octosim::engine
