#include "service/sweep_service.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <future>
#include <sstream>
#include <thread>

#include "service/run_recorder.hpp"
#include "sweep/sweep_repository.hpp"
#include "unit/sweep/sweep_test_util.hpp"

namespace octosim::service {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using nlohmann::json;

struct NullEncoder final : engine::StreamEncoder {
  Text hello(const engine::HelloData&) const override { return std::make_shared<const std::string>(); }
  Text frame(const engine::FrameData&) const override { return std::make_shared<const std::string>(); }
  Text event(const engine::FlightEvent&) const override { return std::make_shared<const std::string>(); }
  Text reply(const engine::CommandReply&) const override { return std::make_shared<const std::string>(); }
  Text end(const engine::RunEnd&) const override { return std::make_shared<const std::string>(); }
  Text internals(const engine::InternalsSnapshot&) const override {
    return std::make_shared<const std::string>();
  }
};

template <class T>
Outcome<T> wait(const std::function<void(std::function<void(Outcome<T>)>)>& call) {
  auto p = std::make_shared<std::promise<Outcome<T>>>();
  auto f = p->get_future();
  call([p](Outcome<T> o) { p->set_value(std::move(o)); });
  EXPECT_EQ(f.wait_for(60s), std::future_status::ready);
  return f.get();
}

/// hover, 0.5 s: 2 × 6 = 12 cases, 2 controllers, 24 flights.
json small_spec(int n = 6) {
  return json{{"base", {{"scenario", "hover"}, {"duration", 0.5}}},
              {"controllers", {"it2_adaptive", "pid"}},
              {"grid", {{"/plant/mass", {1.4, 1.8}}}},
              {"random",
               {{"n", n},
                {"seed", 4},
                {"draws", {{"/plant/Ix", {{"dist", "uniform"}, {"min", 0.03}, {"max", 0.06}}}}}}},
              {"metrics", {"rmse/z", "effort"}}};
}

class SweepServiceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("octosim_sweep_service_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    open();
  }
  void TearDown() override {
    close();
    fs::remove_all(dir_);
  }
  void open() {
    store_ = std::make_unique<store::Store>(dir_ / "test.db");
    recorder_ = std::make_unique<RunRecorder>(store_->writer());
    engine::EngineOptions eo;
    eo.workers = 2;
    engine_ = std::make_unique<engine::RunManager>(eo, encoder_, recorder_.get());
    SweepServiceOptions so;
    so.workers = 2;
    so.max_cases = 1000;
    sweeps_ = std::make_unique<SweepService>(so, *engine_, *store_);
    sweeps_->start();
  }
  void close() {
    sweeps_->stop();
    engine_->shutdown();
    sweeps_.reset();
    engine_.reset();
    recorder_.reset();
    store_.reset();
  }
  std::string create(const json& spec) {
    auto c = wait<CreatedSweep>([&](auto cb) { sweeps_->create(spec, cb); });
    EXPECT_TRUE(c.ok()) << c.problem().detail;
    return c.ok() ? c.value().sweep.record.id : "";
  }
  SweepProgressView progress(const std::string& id) {
    auto p = wait<SweepProgressView>([&](auto cb) { sweeps_->progress(id, cb); });
    EXPECT_TRUE(p.ok());
    return p.ok() ? p.value() : SweepProgressView{};
  }
  /// Polls until the sweep's status is final (or 60 s pass).
  SweepProgressView wait_done(const std::string& id) {
    for (int i = 0; i < 6000; ++i) {
      SweepProgressView p = progress(id);
      if (is_finished(p.status)) return p;
      std::this_thread::sleep_for(10ms);
    }
    ADD_FAILURE() << "sweep " << id << " never finished";
    return progress(id);
  }
  std::string csv(const std::string& id) {
    auto pull = wait<std::shared_ptr<SweepCsvPull>>([&](auto cb) { sweeps_->open_csv(id, cb); });
    EXPECT_TRUE(pull.ok());
    std::string out;
    for (bool last = false; !last;) {
      std::promise<std::pair<std::string, bool>> p;
      sweeps_->pull_csv(pull.value(), [&](Outcome<std::string> piece, bool l) {
        p.set_value({piece.ok() ? piece.value() : "<failed>", l});
      });
      auto [text, l] = p.get_future().get();
      out += text;
      last = l;
    }
    return out;
  }

  fs::path dir_;
  NullEncoder encoder_;
  std::unique_ptr<store::Store> store_;
  std::unique_ptr<RunRecorder> recorder_;
  std::unique_ptr<engine::RunManager> engine_;
  std::unique_ptr<SweepService> sweeps_;
};

TEST_F(SweepServiceTest, ASweepFliesToCompletedOnTheEnginesWorkers) {
  const std::string id = create(small_spec());
  const SweepProgressView p = wait_done(id);
  EXPECT_EQ(p.status, RunStatus::completed);
  EXPECT_EQ(p.flights_done, 24);
  EXPECT_EQ(p.cases_done, 12);
  EXPECT_EQ(p.completed, 24);
  // The engine's pool flew them as chains of steps: at least one per flight, and one more per
  // chain finding none left.
  EXPECT_GE(engine_->stats().background_tasks, 24u + 2u);

  auto d = wait<SweepDetail>([&](auto cb) { sweeps_->get(id, true, "effort", 3, cb); });
  ASSERT_TRUE(d.ok());
  ASSERT_TRUE(d.value().aggregates.has_value());
  EXPECT_EQ(d.value().aggregates->controllers.size(), 2u);
  EXPECT_EQ(d.value().aggregates->worst.size(), 3u);
  EXPECT_EQ(d.value().aggregates->worst_metric, 1);

  // A page sorted by a metric is in its order; an unknown metric is refused by name.
  sweep::FlightQuery q;
  q.limit = 1000;
  auto page = wait<FlightPageView>([&](auto cb) { sweeps_->flights(id, q, "effort", "", cb); });
  ASSERT_TRUE(page.ok());
  ASSERT_EQ(page.value().page.flights.size(), 24u);
  for (std::size_t i = 1; i < 24; ++i)
    EXPECT_LE(*page.value().page.flights[i - 1].metrics[1], *page.value().page.flights[i].metrics[1]);
  auto bad = wait<FlightPageView>([&](auto cb) { sweeps_->flights(id, q, "nope", "", cb); });
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.problem().kind, Refusal::invalid);
  EXPECT_NE(bad.problem().detail.find("effort"), std::string::npos);

  // The CSV, read a piece at a time, has every flight once, in order.
  const std::string text = csv(id);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 25);
}

TEST_F(SweepServiceTest, AControllerIsNamedByItsLabelOrItsIndex) {
  const std::string id = create(small_spec());
  wait_done(id);
  sweep::FlightQuery q;
  q.limit = 1000;
  for (const char* name : {"pid", "1"}) {
    auto page = wait<FlightPageView>([&](auto cb) { sweeps_->flights(id, q, "", name, cb); });
    ASSERT_TRUE(page.ok()) << page.problem().detail;
    EXPECT_EQ(page.value().page.total, 12) << name;
    for (const auto& f : page.value().page.flights) EXPECT_EQ(f.controller_index, 1) << name;
    auto one = wait<FlightView>([&](auto cb) { sweeps_->flight(id, 3, name, cb); });
    ASSERT_TRUE(one.ok()) << one.problem().detail;
    EXPECT_EQ(one.value().flight.controller_index, 1);
  }
  for (const char* bad : {"smc", "2", "pid#1"}) {
    auto page = wait<FlightPageView>([&](auto cb) { sweeps_->flights(id, q, "", bad, cb); });
    ASSERT_FALSE(page.ok()) << bad;
    EXPECT_EQ(page.problem().code, "invalid-parameter");
    ASSERT_EQ(page.problem().fields.size(), 1u);
    EXPECT_EQ(page.problem().fields[0].pointer, "controller");
    EXPECT_NE(page.problem().detail.find("it2_adaptive (0), pid (1)"), std::string::npos)
        << page.problem().detail;
    auto one = wait<FlightView>([&](auto cb) { sweeps_->flight(id, 3, bad, cb); });
    ASSERT_FALSE(one.ok());
    EXPECT_EQ(one.problem().kind, Refusal::not_found);
  }
}

TEST_F(SweepServiceTest, AnImportThatAddsNoFlightLeavesTheSweepsTimesAndPace) {
  json spec = small_spec();
  spec["max_cases"] = 1000;  // as this server's cap makes it: the same spec, the same hash
  const std::string id = create(spec);
  const SweepProgressView flown = wait_done(id);
  ASSERT_GT(flown.elapsed_s, 0.0);
  ASSERT_GT(flown.rate, 0.0);
  // The same spec flown by the command line, then imported (twice) into the server that flew it.
  sweep::testing::fly(dir_ / "cli.db", sweep::testing::plan_of(spec));
  std::ifstream in(dir_ / "cli.db", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::this_thread::sleep_for(50ms);
  for (int i = 0; i < 2; ++i) {
    auto imported = wait<ImportedSweep>([&](auto cb) { sweeps_->import(bytes, cb); });
    ASSERT_TRUE(imported.ok()) << imported.problem().detail;
    EXPECT_EQ(imported.value().ids, std::vector<std::string>{id});
    EXPECT_EQ(imported.value().flights_added, 0);
  }
  const SweepProgressView after = progress(id);
  EXPECT_EQ(after.status, RunStatus::completed);
  EXPECT_EQ(after.elapsed_s, flown.elapsed_s);
  EXPECT_EQ(after.rate, flown.rate);
}

TEST_F(SweepServiceTest, ACsvReadInPiecesNeverSplitsACase) {
  // 600 cases × 2 controllers = 1200 flights: the first piece of 1000 flights ends inside no case.
  const std::string id =
      create(json{{"base", {{"scenario", "hover"}, {"duration", 0.01}}},
                  {"controllers", {"pid", "smc"}},
                  {"random",
                   {{"n", 600},
                    {"seed", 1},
                    {"draws", {{"/plant/mass", {{"dist", "uniform"}, {"min", 1.4}, {"max", 1.8}}}}}}},
                  {"metrics", {"effort"}}});
  ASSERT_EQ(wait_done(id).status, RunStatus::completed);
  const std::string text = csv(id);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1201);
  // Every case has its two lines, pid then smc, exactly once.
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  for (int k = 0; k < 600; ++k)
    for (const char* c : {"pid", "smc"}) {
      ASSERT_TRUE(std::getline(in, line));
      EXPECT_EQ(line.rfind(std::to_string(k) + "," + c + ",", 0), 0u) << line;
    }
}

TEST_F(SweepServiceTest, BadSpecsAreRefusedWithTheirPointerAndNothingIsCreated) {
  json s = small_spec();
  s["grid"]["/plant/mass"] = json::array({1.4, -1.0});
  auto c = wait<CreatedSweep>([&](auto cb) { sweeps_->create(s, cb); });
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.problem().kind, Refusal::invalid);
  ASSERT_FALSE(c.problem().fields.empty());
  EXPECT_EQ(c.problem().fields.front().pointer, "/grid/~1plant~1mass/1");
  auto big = wait<CreatedSweep>([&](auto cb) { sweeps_->create(small_spec(501), cb); });  // 1002 > 1000
  ASSERT_FALSE(big.ok());
  EXPECT_EQ(big.problem().kind, Refusal::invalid);
  auto list = wait<std::vector<SweepView>>([&](auto cb) { sweeps_->list(cb); });
  ASSERT_TRUE(list.ok());
  EXPECT_TRUE(list.value().empty());
}

TEST_F(SweepServiceTest, SweepsQueueCancelAndDelete) {
  const std::string first = create(small_spec(200));  // 800 flights: still flying below
  const std::string second = create(small_spec());
  EXPECT_EQ(progress(second).status, RunStatus::queued);
  EXPECT_EQ(progress(second).queue_position, 1);

  auto del = wait<bool>([&](auto cb) { sweeps_->remove(first, cb); });
  ASSERT_FALSE(del.ok());
  EXPECT_EQ(del.problem().kind, Refusal::conflict);

  auto was = wait<RunStatus>([&](auto cb) { sweeps_->cancel(second, cb); });
  ASSERT_TRUE(was.ok());
  EXPECT_EQ(was.value(), RunStatus::queued);
  EXPECT_EQ(progress(second).status, RunStatus::cancelled);
  EXPECT_EQ(progress(second).flights_done, 0);

  was = wait<RunStatus>([&](auto cb) { sweeps_->cancel(first, cb); });
  ASSERT_TRUE(was.ok());
  const SweepProgressView p = wait_done(first);
  EXPECT_EQ(p.status, RunStatus::cancelled);
  EXPECT_LT(p.flights_done, 800);
  auto again = wait<RunStatus>([&](auto cb) { sweeps_->cancel(first, cb); });
  ASSERT_FALSE(again.ok());
  EXPECT_EQ(again.problem().kind, Refusal::conflict);

  del = wait<bool>([&](auto cb) { sweeps_->remove(first, cb); });
  ASSERT_TRUE(del.ok());
  auto gone = wait<SweepProgressView>([&](auto cb) { sweeps_->progress(first, cb); });
  ASSERT_FALSE(gone.ok());
  EXPECT_EQ(gone.problem().kind, Refusal::not_found);
}

TEST_F(SweepServiceTest, AStoppedServiceResumesItsSweepToTheSameResults) {
  // Flown once uninterrupted, for reference.
  const std::string ref = create(small_spec(150));
  ASSERT_EQ(wait_done(ref).status, RunStatus::completed);
  const std::string expected = csv(ref);

  const std::string id = create(small_spec(150));
  for (int i = 0; i < 6000 && progress(id).flights_done < 20; ++i) std::this_thread::sleep_for(5ms);
  close();  // mid-sweep: it goes back to queued
  {
    store::Database db = store::Database::open_reader(dir_ / "test.db");
    auto rec = sweep::SweepRepository(db).get_sweep(id);
    ASSERT_TRUE(rec.has_value());
    EXPECT_EQ(rec->status, RunStatus::queued);
    EXPECT_GT(rec->flights_recorded, 0);
    EXPECT_LT(rec->flights_recorded, 600);
  }
  open();  // resumes it
  const SweepProgressView p = wait_done(id);
  EXPECT_EQ(p.status, RunStatus::completed);
  EXPECT_EQ(p.flights_done, 600);
  EXPECT_EQ(csv(id), expected);
}

}  // namespace
}  // namespace octosim::service
