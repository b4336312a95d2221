#include "http/stream_json.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "config/run_config_json.hpp"
#include "engine/run_report.hpp"
#include "engine/telemetry.hpp"

namespace octosim::http {
namespace {

using nlohmann::json;

class JsonStreamEncoderTest : public ::testing::Test {
 protected:
  JsonStreamEncoderTest() {
    const config::ParseResult r = config::parse_run_config(json{{"scenario", "hover"}, {"duration", 2.0}});
    config_ = *r.config;
  }
  engine::HelloData hello(RunStatus status, bool paused) const {
    return {id_, config_, status, paused, 0.25, 0.5, columns_, engine::RowsView{history_, 2}, events_};
  }

  JsonStreamEncoder encoder_;
  config::RunConfig config_;
  const std::string id_ = "0123456789abcdef";
  const std::vector<std::string> columns_{"t", "x"};
  const std::vector<double> history_{0.0, 1.0, 0.25, -2.5};
  const std::vector<engine::FlightEvent> events_{{0.125, "fault", "rotor 2 at 0%"}};
};

TEST_F(JsonStreamEncoderTest, HelloIsTheRunTheColumnsTheHistoryAndTheEvents) {
  json run = config::to_json(config_);
  run["id"] = id_;
  run["status"] = "running";
  run["progress"] = 0.25;
  run["t"] = 0.5;
  run["queue_position"] = nullptr;  // a running run has no place in the queue
  EXPECT_EQ(
      *encoder_.hello(hello(RunStatus::running, false)),
      R"({"columns":["t","x"],"events":[{"detail":"rotor 2 at 0%","kind":"fault","t":0.125,"type":"event"}],)"
      R"("history":[[0.0,1.0],[0.25,-2.5]],"run":)" +
          run.dump() + R"(,"type":"hello"})");
  const json parsed = json::parse(*encoder_.hello(hello(RunStatus::running, false)));
  EXPECT_EQ(parsed["run"]["duration"], 2.0);
  EXPECT_EQ(parsed["run"]["id"], id_);
}

TEST_F(JsonStreamEncoderTest, APausedRunsHelloSaysPaused) {
  EXPECT_EQ(json::parse(*encoder_.hello(hello(RunStatus::running, true)))["run"]["status"], "paused");
  EXPECT_EQ(json::parse(*encoder_.hello(hello(RunStatus::queued, false)))["run"]["status"], "queued");
  EXPECT_EQ(json::parse(*encoder_.hello(hello(RunStatus::completed, false)))["run"]["status"], "completed");
}

TEST_F(JsonStreamEncoderTest, HelloShowsEveryNthRowOfAThinnedHistory) {
  const std::vector<double> rows{0, 10, 1, 11, 2, 12, 3, 13, 4, 14};
  engine::HelloData h = hello(RunStatus::running, false);
  h.history = engine::RowsView{rows, 2, 2};
  EXPECT_EQ(json::parse(*encoder_.hello(h))["history"], (json{{0.0, 10.0}, {2.0, 12.0}, {4.0, 14.0}}));
  const std::vector<std::string> all = engine::telemetry_columns(false);
  const engine::HelloData wide{id_, config_, RunStatus::queued, false, 0, 0, all, {}, {}};
  const json j = json::parse(*encoder_.hello(wide));
  EXPECT_EQ(j["columns"].size(), static_cast<std::size_t>(engine::kBaseColumns + engine::kCommandedColumns));
  EXPECT_EQ(j["history"], json::array());
  EXPECT_EQ(j["events"], json::array());
}

TEST_F(JsonStreamEncoderTest, Frame) {
  const std::vector<double> rows{1.0, 2.0, 1.5, 3.25};
  EXPECT_EQ(*encoder_.frame({1.5, 0.75, engine::RowsView{rows, 2}}),
            R"({"progress":0.75,"rows":[[1.0,2.0],[1.5,3.25]],"t":1.5,"type":"frame"})");
}

TEST_F(JsonStreamEncoderTest, Event) {
  EXPECT_EQ(*encoder_.event({0.5, "gust", "0.5 m/s^2 for 1 s"}),
            R"({"detail":"0.5 m/s^2 for 1 s","kind":"gust","t":0.5,"type":"event"})");
}

TEST_F(JsonStreamEncoderTest, AckAndError) {
  EXPECT_EQ(*encoder_.reply({.id = "c1", .ok = true, .command = "pause", .t = 1.25}),
            R"({"command":"pause","id":"c1","t":1.25,"type":"ack"})");
  EXPECT_EQ(
      *encoder_.reply({.id = "c2", .ok = false, .command = "pause", .detail = "the run is not running"}),
      R"({"detail":"the run is not running","id":"c2","type":"error"})");
}

TEST_F(JsonStreamEncoderTest, EndWithoutMetricsAndWithReason) {
  EXPECT_EQ(*encoder_.end({.status = RunStatus::cancelled, .reason = "cancelled"}),
            R"({"metrics":{},"reason":"cancelled","status":"cancelled","t":0.0,"type":"end"})");
  EXPECT_EQ(*encoder_.end({.status = RunStatus::diverged, .reason = "|z| > 1000", .sim_time = 3.5}),
            R"({"metrics":{},"reason":"|z| > 1000","status":"diverged","t":3.5,"type":"end"})");
}

TEST_F(JsonStreamEncoderTest, ACompletedEndHasItsMetricsAndNoReason) {
  sim::Metrics m;
  m.steps = 4000;
  m.wall_time_s = 0.5;
  const std::string text =
      *encoder_.end({.status = RunStatus::completed, .reason = "done", .metrics = m, .sim_time = 4.0});
  EXPECT_EQ(text, R"({"metrics":)" + engine::metrics_to_json(m).dump() +
                      R"(,"status":"completed","t":4.0,"type":"end"})");
  EXPECT_EQ(json::parse(text)["metrics"]["steps"], 4000);
}

TEST_F(JsonStreamEncoderTest, InvalidUtf8IsReplacedNotThrown) {
  EXPECT_NO_THROW(encoder_.event({0.0, "note", std::string("bad \xff byte")}));
}

}  // namespace
}  // namespace octosim::http
