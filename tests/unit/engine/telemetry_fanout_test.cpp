#include "engine/telemetry_fanout.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "unit/engine/engine_test_util.hpp"

namespace octosim::engine {
namespace {

using nlohmann::json;

struct Viewer final : StreamSubscriber {
  std::vector<StreamMessage> got;
  void deliver(StreamMessage m) override { got.push_back(std::move(m)); }
  std::vector<json> parsed() const {
    std::vector<json> out;
    for (const auto& m : got) out.push_back(json::parse(*m.text));
    return out;
  }
};

class TelemetryFanoutTest : public ::testing::Test {
 protected:
  static constexpr int kHistoryRows = 10;
  static constexpr double kDt = 0.01;  // simulated time between rows

  TelemetryFanoutTest()
      : config_(testing::parse(json{{"scenario", "hover"}, {"stream_hz", 10}, {"pace", 0}})),
        fanout_(encoder_, "r1", config_, {"t", "x"}, kHistoryRows) {}

  /// Publishes rows [first, first + n): t = i × kDt, x = i.
  void publish_rows(int first, int n, std::vector<FlightEvent> events = {}) {
    std::vector<double> flat;
    for (int i = first; i < first + n; ++i) {
      flat.push_back(i * kDt);
      flat.push_back(i);
    }
    fanout_.publish(flat, events, (first + n - 1) * kDt, 0.5);
  }

  testing::TestEncoder encoder_;
  config::RunConfig config_;
  TelemetryFanout fanout_;
};

TEST_F(TelemetryFanoutTest, HistoryIsBoundedAndEvenlyThinned) {
  for (int i = 0; i < 1000; i += 7) {
    publish_rows(i, 7);
    ASSERT_LE(fanout_.history_size(), 2u * kHistoryRows) << "after row " << i + 7;
  }
  auto viewer = std::make_shared<Viewer>();
  fanout_.subscribe(viewer);
  ASSERT_EQ(viewer->got.size(), 1u);
  EXPECT_EQ(viewer->got[0].kind, MessageKind::hello);
  const json hello = json::parse(*viewer->got[0].text);
  const json& rows = hello["history"];
  ASSERT_LE(rows.size(), static_cast<std::size_t>(kHistoryRows));
  ASSERT_GE(rows.size(), static_cast<std::size_t>(kHistoryRows / 2));
  EXPECT_EQ(rows[0][1], 0.0);  // the first row is kept
  const double step = rows[1][1].get<double>() - rows[0][1].get<double>();
  EXPECT_GT(step, 1.0);
  for (std::size_t i = 1; i < rows.size(); ++i)
    EXPECT_EQ(rows[i][1].get<double>() - rows[i - 1][1].get<double>(), step) << "row " << i;
  // The rows span the run, not only its start.
  EXPECT_GT(rows.back()[1].get<double>(), 1000.0 - 2 * step);
}

TEST_F(TelemetryFanoutTest, EachMessageIsSerializedOnceForEveryViewer) {
  std::vector<std::shared_ptr<Viewer>> viewers;
  for (int i = 0; i < 3; ++i) {
    viewers.push_back(std::make_shared<Viewer>());
    fanout_.subscribe(viewers.back());
  }
  EXPECT_EQ(encoder_.hellos.load(), 3);  // a hello is each viewer's own
  publish_rows(0, 50, {{0.2, "gust", "a gust"}});
  fanout_.flush_frame(TelemetryFanout::Clock::now());
  fanout_.finish({.status = RunStatus::completed, .sim_time = 0.49});
  EXPECT_EQ(encoder_.events.load(), 1);
  EXPECT_EQ(encoder_.frames.load(), 1);
  EXPECT_EQ(encoder_.ends.load(), 1);
  for (const auto& v : viewers) {
    ASSERT_EQ(v->got.size(), 4u);  // hello, event, frame, end
    EXPECT_EQ(v->got[1].kind, MessageKind::event);
    EXPECT_EQ(v->got[2].kind, MessageKind::frame);
    EXPECT_TRUE(v->got[2].droppable());
    EXPECT_EQ(v->got[3].kind, MessageKind::end);
    for (std::size_t m = 1; m < 4; ++m) EXPECT_EQ(v->got[m].text.get(), viewers[0]->got[m].text.get());
  }
  EXPECT_EQ(fanout_.viewer_count(), 0);  // the end lets every viewer go
}

TEST_F(TelemetryFanoutTest, AViewerThatWentAwayIsDropped) {
  auto stays = std::make_shared<Viewer>();
  auto leaves = std::make_shared<Viewer>();
  fanout_.subscribe(stays);
  fanout_.subscribe(leaves);
  EXPECT_EQ(fanout_.viewer_count(), 2);
  leaves.reset();
  publish_rows(0, 10, {{0.05, "fault", "rotor 2"}});
  EXPECT_EQ(fanout_.viewer_count(), 1);
  EXPECT_EQ(stays->got.size(), 2u);
  auto gone = std::make_shared<Viewer>();
  fanout_.subscribe(gone);
  fanout_.unsubscribe(gone.get());
  EXPECT_EQ(fanout_.viewer_count(), 1);
}

TEST_F(TelemetryFanoutTest, FramesCarryRowsSpacedAtTheStreamRate) {
  auto viewer = std::make_shared<Viewer>();
  fanout_.subscribe(viewer);
  publish_rows(0, 100);  // 1 s of rows every 0.01 s; at 10 Hz, one row per 0.1 s
  fanout_.flush_frame(TelemetryFanout::Clock::now());
  fanout_.flush_frame(TelemetryFanout::Clock::now());  // nothing new: no empty frame
  const auto msgs = viewer->parsed();
  ASSERT_EQ(msgs.size(), 2u);
  const json& rows = msgs[1]["rows"];
  ASSERT_EQ(rows.size(), 10u);
  for (std::size_t i = 0; i < rows.size(); ++i) EXPECT_NEAR(rows[i][0].get<double>(), 0.1 * i, 1e-9);
  EXPECT_DOUBLE_EQ(msgs[1]["t"].get<double>(), 99 * kDt);
}

TEST_F(TelemetryFanoutTest, ALateViewerGetsTheStateEventsAndEnd) {
  fanout_.set_status(RunStatus::running);
  fanout_.set_pace(2.0);
  fanout_.set_paused(true);
  publish_rows(0, 5, {{0.01, "pause", "paused"}});
  const RunSnapshot snap = fanout_.snapshot();
  EXPECT_EQ(snap.id, "r1");
  EXPECT_EQ(snap.status, RunStatus::running);
  EXPECT_TRUE(snap.paused);
  EXPECT_EQ(snap.pace, 2.0);
  EXPECT_DOUBLE_EQ(snap.sim_time, 4 * kDt);
  ASSERT_EQ(snap.events.size(), 1u);

  auto live = std::make_shared<Viewer>();
  fanout_.subscribe(live);
  const json hello = live->parsed()[0];
  EXPECT_EQ(hello["status"], "running");
  EXPECT_EQ(hello["paused"], true);
  EXPECT_EQ(hello["columns"], (json{"t", "x"}));
  EXPECT_EQ(hello["events"], (json{"pause"}));
  EXPECT_EQ(hello["history"].size(), 5u);

  fanout_.finish({.status = RunStatus::cancelled, .reason = "cancelled", .sim_time = 0.04});
  EXPECT_TRUE(fanout_.finished());
  EXPECT_FALSE(fanout_.snapshot().paused);
  auto late = std::make_shared<Viewer>();
  fanout_.subscribe(late);
  ASSERT_EQ(late->got.size(), 2u);
  EXPECT_EQ(late->got[0].kind, MessageKind::hello);
  EXPECT_EQ(json::parse(*late->got[0].text)["status"], "cancelled");
  EXPECT_EQ(late->got[1].text.get(), live->got.back().text.get());  // the same end
  EXPECT_EQ(fanout_.viewer_count(), 0);
}

}  // namespace
}  // namespace octosim::engine
