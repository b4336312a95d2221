// FoxgloveMessages fed as a file is fed (every row) and as a live feed is fed (from any row on,
// or thinned): every message of the live builder is the file's at the same log time, byte for
// byte, and with every row after joining it sends all the file holds from its first scene row.
#include "export/foxglove_messages.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <tuple>
#include <vector>

#include "config/run_config.hpp"
#include "engine/telemetry.hpp"

namespace octosim::export_ {
namespace {

using Message = std::tuple<Topic, std::uint64_t, std::string>;

constexpr RowGrid kGrid{0.001, 10};  // 100 rows/s

struct Rows {
  std::vector<std::string> columns = engine::run_telemetry_columns(config::RunConfig{});
  std::vector<std::vector<double>> rows;
  explicit Rows(int n) {
    for (int k = 0; k < n; ++k) {
      std::vector<double> r(columns.size());
      for (std::size_t c = 0; c < r.size(); ++c) r[c] = std::sin(0.01 * k + static_cast<double>(c));
      r[0] = static_cast<double>(k * kGrid.record_every) * kGrid.dt_control;  // as the simulation forms t
      rows.push_back(std::move(r));
    }
  }
  std::uint64_t ns(double t) const {
    return 1'700'000'000'000'000'000u + static_cast<std::uint64_t>(std::llround(t * 1e9));
  }
  // The messages of the rows k with keep(k), through one builder.
  template <class Keep>
  std::vector<Message> feed(RowFeed mode, Keep keep) const {
    FoxgloveMessages m(columns, sim::PlantParams{}, kGrid, mode);
    std::vector<Message> out;
    for (std::size_t k = 0; k < rows.size(); ++k) {
      if (!keep(k)) continue;
      const auto t = ns(rows[k][0]);
      m.row(rows[k], t,
            [&](Topic topic, std::string_view json) { out.emplace_back(topic, t, std::string(json)); });
    }
    return out;
  }
};

std::size_t count(const std::vector<Message>& ms, Topic topic) {
  std::size_t n = 0;
  for (const auto& m : ms) n += std::get<0>(m) == topic;
  return n;
}

// Each of `part` found in `whole` (as a multiset): the number not found.
std::size_t not_in(const std::vector<Message>& part, const std::vector<Message>& whole) {
  std::map<Message, int> left;
  for (const auto& m : whole) ++left[m];
  std::size_t missing = 0;
  for (const auto& m : part)
    if (left[m]-- <= 0) ++missing;
  return missing;
}

TEST(FoxgloveMessagesTest, FileHasASceneRowEveryTenthRowWithRotorTransforms) {
  const Rows run(301);
  const auto file = run.feed(RowFeed::file, [](std::size_t) { return true; });
  EXPECT_EQ(count(file, Topic::state), 301u);
  EXPECT_EQ(count(file, Topic::tf), 301u);
  std::size_t vehicles = 0, pieces = 0, rotor_tfs = 0;
  for (const auto& [topic, t, text] : file) {
    const auto j = nlohmann::json::parse(text);
    const double s = static_cast<double>(t - run.ns(0)) / 1e9;
    if (topic == Topic::tf && j["transforms"].size() == 9) {
      ++rotor_tfs;
      EXPECT_NEAR(std::remainder(s, 0.1), 0.0, 1e-9) << s;
    }
    if (topic == Topic::scene) (j["entities"][0]["id"] == "vehicle" ? vehicles : pieces)++;
  }
  EXPECT_EQ(vehicles, 31u);  // t = 0, 0.1, ..., 3.0
  EXPECT_EQ(rotor_tfs, 31u);
  EXPECT_EQ(pieces, 30u);  // the first scene row has no piece behind it
}

TEST(FoxgloveMessagesTest, LiveFromAnyRowSendsWhatTheFileHoldsFromItsFirstSceneRow) {
  const Rows run(301);
  const auto file = run.feed(RowFeed::file, [](std::size_t) { return true; });
  for (std::size_t join : {0u, 1u, 37u, 140u}) {
    const auto live = run.feed(RowFeed::live, [&](std::size_t k) { return k >= join; });
    EXPECT_EQ(not_in(live, file), 0u) << "joined at row " << join;
    // After the first scene row the feed saw, all the file holds.
    const std::uint64_t first_scene = run.ns(run.rows[(join + 9) / 10 * 10][0]);
    std::vector<Message> after;
    for (const auto& m : file)
      if (std::get<1>(m) > first_scene) after.push_back(m);
    EXPECT_EQ(not_in(after, live), 0u) << "joined at row " << join;
  }
}

TEST(FoxgloveMessagesTest, LiveThinnedSendsOnlyTheFilesMessages) {
  const Rows run(301);
  const auto file = run.feed(RowFeed::file, [](std::size_t) { return true; });
  // The dashboard's stream at 30 Hz keeps every 4th row of 100 rows/s.
  const auto live = run.feed(RowFeed::live, [](std::size_t k) { return k % 4 == 0; });
  EXPECT_EQ(not_in(live, file), 0u);
  EXPECT_EQ(count(live, Topic::state), 76u);
  // The vehicle at the scene rows that came (every 20th row); no piece of the paths, whose
  // rows did not all come.
  EXPECT_EQ(count(live, Topic::scene), 16u);
}

TEST(FoxgloveMessagesTest, EventMessageIsTheEventsText) {
  const Rows run(1);
  FoxgloveMessages m(run.columns, sim::PlantParams{}, kGrid);
  const auto j = nlohmann::json::parse(m.event({1.5, "fault", "rotor 3 at 60 %"}, run.ns(1.5)));
  EXPECT_EQ(j["message"], "rotor 3 at 60 %");
  EXPECT_EQ(j["name"], "fault");
  EXPECT_EQ(j["level"], 3);
}

TEST(RowGridTest, LastRowIsTheLastRecordedStep) {
  EXPECT_EQ(kGrid.last_row_t(3.0), static_cast<double>(2990) * 0.001);  // steps 0..2999
  EXPECT_EQ(kGrid.last_row_t(2.995), static_cast<double>(2990) * 0.001);
  EXPECT_EQ(kGrid.last_row_t(2.991), static_cast<double>(2990) * 0.001);
  EXPECT_EQ(kGrid.last_row_t(2.990), static_cast<double>(2980) * 0.001);
  EXPECT_EQ(kGrid.last_row_t(0.001), 0.0);
  EXPECT_EQ(kGrid.last_row_t(0.0), 0.0);
  EXPECT_EQ(kGrid.index(static_cast<double>(2990) * 0.001), 299);
}

}  // namespace
}  // namespace octosim::export_
