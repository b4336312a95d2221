#include "service/run_service.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <future>
#include <mutex>
#include <thread>

#include "config/presets.hpp"
#include "store/run_id.hpp"

namespace octosim::service {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

/// Messages as their kind's name: what reached a viewer, in order.
struct NameEncoder final : engine::StreamEncoder {
  Text hello(const engine::HelloData&) const override { return std::make_shared<const std::string>("hello"); }
  Text frame(const engine::FrameData&) const override { return std::make_shared<const std::string>("frame"); }
  Text event(const engine::FlightEvent&) const override {
    return std::make_shared<const std::string>("event");
  }
  Text reply(const engine::CommandReply&) const override {
    return std::make_shared<const std::string>("reply");
  }
  Text end(const engine::RunEnd&) const override { return std::make_shared<const std::string>("end"); }
  Text internals(const engine::InternalsSnapshot&) const override {
    return std::make_shared<const std::string>("internals");
  }
};

struct Collector final : engine::StreamSubscriber {
  std::mutex mu;
  std::vector<std::string> got;
  void deliver(engine::StreamMessage m) override {
    std::lock_guard lock(mu);
    got.push_back(*m.text);
  }
};

/// Waits for a callback's value.
template <class T>
struct Wait {
  std::promise<Outcome<T>> p;
  std::function<void(Outcome<T>)> cb() {
    return [this](Outcome<T> o) { p.set_value(std::move(o)); };
  }
  Outcome<T> get() {
    auto f = p.get_future();
    EXPECT_EQ(f.wait_for(30s), std::future_status::ready);
    return f.get();
  }
};

class RunServiceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("octosim_service_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    store_ = std::make_unique<store::Store>(dir_ / "test.db");
    recorder_ = std::make_unique<RunRecorder>(store_->writer());
    engine::EngineOptions eo;
    eo.workers = 2;
    engine_ = std::make_unique<engine::RunManager>(eo, encoder_, recorder_.get());
    service_ = std::make_unique<RunService>(ServiceOptions{}, *engine_, *store_, *recorder_);
  }
  void TearDown() override {
    engine_->shutdown();
    service_.reset();
    engine_.reset();
    store_.reset();
    fs::remove_all(dir_);
  }
  config::RunConfig short_hover(double duration = 1.0, double pace = 0.0) {
    config::RunConfig c = *config::preset("hover");
    c.duration = duration;
    c.pace = pace;
    c.record_every = 1;
    return c;
  }
  std::string create(const config::RunConfig& c) {
    Wait<CreatedRun> w;
    service_->create(c, w.cb());
    auto o = w.get();
    EXPECT_TRUE(o.ok()) << o.problem().detail;
    return o.ok() ? o.value().id : "";
  }
  RunStatus wait_finished(const std::string& id) {
    const auto deadline = std::chrono::steady_clock::now() + 60s;
    for (;;) {
      Wait<RunDetail> w;
      service_->get(id, w.cb());
      auto d = w.get();
      if (d.ok() && is_finished(d.value().run.record.status)) return d.value().run.record.status;
      if (std::chrono::steady_clock::now() > deadline) return RunStatus::running;
      std::this_thread::sleep_for(10ms);
    }
  }

  fs::path dir_;
  NameEncoder encoder_;
  std::unique_ptr<store::Store> store_;
  std::unique_ptr<RunRecorder> recorder_;
  std::unique_ptr<engine::RunManager> engine_;
  std::unique_ptr<RunService> service_;
};

TEST_F(RunServiceTest, CreatedRunIsStoredAtOnceAndCompletes) {
  const std::string id = create(short_hover());
  ASSERT_TRUE(store::is_valid_run_id(id));
  // Stored before create answered: get finds it at once.
  Wait<RunDetail> w;
  service_->get(id, w.cb());
  auto d = w.get();
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d.value().run.record.scenario, "hover");
  EXPECT_EQ(wait_finished(id), RunStatus::completed);
}

TEST_F(RunServiceTest, OwnerIsStoredWithTheRunAndListedByOwner) {
  Wait<CreatedRun> w;
  service_->create(short_hover(0.05), Owner{"0123456789abcdef0123456789abcdef", "Ada"}, w.cb());
  auto c = w.get();
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c.value().owner.name, "Ada");
  const std::string theirs = c.value().id;
  const std::string nobodys = create(short_hover(0.05));
  Wait<Owner> o;
  service_->owner(theirs, o.cb());
  auto owner = o.get();
  ASSERT_TRUE(owner.ok());
  EXPECT_EQ(owner.value().id, "0123456789abcdef0123456789abcdef");
  EXPECT_EQ(owner.value().name, "Ada");
  Wait<Owner> none;
  service_->owner(nobodys, none.cb());
  ASSERT_TRUE(none.get().ok());
  Wait<Owner> missing;
  service_->owner(store::new_run_id(), missing.cb());
  EXPECT_EQ(missing.get().problem().kind, Refusal::not_found);
  // The list of one owner's runs holds theirs only, with every status filter and cursor.
  store::ListQuery q;
  q.owner = "0123456789abcdef0123456789abcdef";
  Wait<RunPage> page;
  service_->list(q, page.cb());
  auto p = page.get();
  ASSERT_TRUE(p.ok());
  ASSERT_EQ(p.value().runs.size(), 1u);
  EXPECT_EQ(p.value().runs[0].record.id, theirs);
  EXPECT_EQ(p.value().runs[0].record.owner_name, "Ada");
  q.owner = "ffffffffffffffffffffffffffffffff";
  Wait<RunPage> empty;
  service_->list(q, empty.cb());
  EXPECT_TRUE(empty.get().value().runs.empty());
  wait_finished(theirs);
  wait_finished(nobodys);
}

TEST_F(RunServiceTest, TelemetryPullsGiveTheStoredRowsBitForBit) {
  const std::string id = create(short_hover(2.0));
  ASSERT_EQ(wait_finished(id), RunStatus::completed);
  const auto whole =
      store_->readers().with([&](store::RunRepository& r) { return r.read_telemetry(id, {.every = 3}); });
  ASSERT_EQ(whole.n_rows(), 667u);  // 2001 rows (t = 0 .. 2 s at 1 kHz), every third
  Wait<std::shared_ptr<TelemetryPull>> w;
  service_->open_telemetry(id, {.every = 3}, w.cb());
  auto pull = w.get();
  ASSERT_TRUE(pull.ok());
  EXPECT_EQ(pull.value()->columns().front(), "t");
  std::vector<double> got;
  int batches = 0;
  for (bool last = false; !last; ++batches) {
    std::promise<std::pair<Outcome<store::TelemetryChunk>, bool>> p;
    service_->pull(pull.value(), [&](Outcome<store::TelemetryChunk> rows, bool l) {
      p.set_value({std::move(rows), l});
    });
    auto [rows, l] = p.get_future().get();
    ASSERT_TRUE(rows.ok());
    got.insert(got.end(), rows.value().data.begin(), rows.value().data.end());
    last = l;
    ASSERT_LT(batches, 100);
  }
  EXPECT_EQ(got, whole.data);
}

TEST_F(RunServiceTest, NoSuchRunIsNotFoundEverywhere) {
  const std::string missing = store::new_run_id();
  Wait<RunDetail> g;
  service_->get(missing, g.cb());
  EXPECT_EQ(g.get().problem().kind, Refusal::not_found);
  Wait<std::shared_ptr<TelemetryPull>> t;
  service_->open_telemetry(missing, {}, t.cb());
  EXPECT_EQ(t.get().problem().kind, Refusal::not_found);
  Wait<OpenedStream> s;
  service_->open_stream(missing, std::make_shared<Collector>(), s.cb());
  EXPECT_EQ(s.get().problem().kind, Refusal::not_found);
  Wait<RunStatus> c;
  service_->cancel(missing, c.cb());
  EXPECT_EQ(c.get().problem().kind, Refusal::not_found);
  Wait<bool> r;
  service_->remove(missing, r.cb());
  EXPECT_EQ(r.get().problem().kind, Refusal::not_found);
  Wait<engine::CommandReply> cmd;
  service_->command(missing, engine::Command{"c1", engine::PauseCommand{}}, cmd.cb());
  EXPECT_EQ(cmd.get().problem().kind, Refusal::not_found);
}

TEST_F(RunServiceTest, ACursorItDidNotIssueIsInvalid) {
  Wait<RunPage> w;
  store::ListQuery q;
  q.cursor = "garbage";
  service_->list(q, w.cb());
  auto page = w.get();
  ASSERT_FALSE(page.ok());
  EXPECT_EQ(page.problem().kind, Refusal::invalid);
  ASSERT_EQ(page.problem().fields.size(), 1u);
  EXPECT_NE(page.problem().fields[0].detail.find("cursor"), std::string::npos);
}

TEST_F(RunServiceTest, ListCountsEventsLiveFromTheEngineAndFinishedFromTheStore) {
  const std::string quiet = create(short_hover(0.2));
  ASSERT_EQ(wait_finished(quiet), RunStatus::completed);
  const std::string id = create(short_hover(30.0, 1.0));  // paced: live for a while
  Wait<engine::CommandReply> cmd;
  service_->command(id, engine::Command{"g1", engine::GustCommand{{1.0, 0.0, 0.0}, 0.5}}, cmd.cb());
  ASSERT_TRUE(cmd.get().ok());
  auto counts_of = [&](const std::string& run) {
    Wait<RunPage> w;
    service_->list({}, w.cb());
    auto page = w.get();
    EXPECT_TRUE(page.ok());
    for (const auto& v : page.value().runs)
      if (v.record.id == run) return v.record.event_counts;
    ADD_FAILURE() << run << " not listed";
    return std::map<std::string, std::int64_t>{};
  };
  // Applied: the engine's snapshot counts it at once, whether or not the store has it yet.
  EXPECT_EQ(counts_of(id), (std::map<std::string, std::int64_t>{{"gust", 1}}));
  EXPECT_TRUE(counts_of(quiet).empty());
  Wait<RunStatus> c;
  service_->cancel(id, c.cb());
  ASSERT_TRUE(c.get().ok());
  EXPECT_EQ(wait_finished(id), RunStatus::cancelled);
  EXPECT_EQ(counts_of(id), (std::map<std::string, std::int64_t>{{"gust", 1}}));  // now the store's
}

TEST_F(RunServiceTest, LiveRunStreamsFromTheEngineAndFinishedOneFromTheStore) {
  const std::string id = create(short_hover(30.0, 1.0));  // paced: live for a while
  auto live_viewer = std::make_shared<Collector>();
  Wait<OpenedStream> w;
  service_->open_stream(id, live_viewer, w.cb());
  auto opened = w.get();
  ASSERT_TRUE(opened.ok());
  EXPECT_TRUE(opened.value().live);
  EXPECT_FALSE(opened.value().stored);
  // A live run cannot be removed; a command reaches it.
  Wait<bool> rm;
  service_->remove(id, rm.cb());
  EXPECT_EQ(rm.get().problem().kind, Refusal::conflict);
  Wait<engine::CommandReply> cmd;
  service_->command(id, engine::Command{"c9", engine::PaceCommand{0.0}}, cmd.cb());
  auto ack = cmd.get();
  ASSERT_TRUE(ack.ok());
  EXPECT_EQ(ack.value().id, "c9");
  EXPECT_EQ(wait_finished(id), RunStatus::completed);
  {
    std::lock_guard lock(live_viewer->mu);
    ASSERT_FALSE(live_viewer->got.empty());
    EXPECT_EQ(live_viewer->got.front(), "hello");
  }
  // Finished: from the store, with its final status and its history.
  Wait<OpenedStream> w2;
  service_->open_stream(id, std::make_shared<Collector>(), w2.cb());
  auto stored = w2.get();
  ASSERT_TRUE(stored.ok());
  EXPECT_FALSE(stored.value().live);
  ASSERT_TRUE(stored.value().stored);
  EXPECT_EQ(stored.value().stored->record.status, RunStatus::completed);
  EXPECT_GT(stored.value().stored->history.n_rows(), 0u);
  EXPECT_LE(stored.value().stored->history.n_rows(), static_cast<std::size_t>(ServiceOptions{}.history_rows));
  // Finished runs refuse commands as not live, and can be removed.
  Wait<engine::CommandReply> late;
  service_->command(id, engine::Command{"c10", engine::PauseCommand{}}, late.cb());
  EXPECT_EQ(late.get().problem().kind, Refusal::conflict);
  Wait<bool> rm2;
  service_->remove(id, rm2.cb());
  EXPECT_TRUE(rm2.get().ok());
}

TEST_F(RunServiceTest, AStreamOpenedAsTheRunEndsSeesTheFinalStatus) {
  // Many short runs, each opened the moment it is seen finished by the engine: whatever the
  // interleaving, the answer is the live stream or the stored run with its final status.
  for (int i = 0; i < 20; ++i) {
    const std::string id = create(short_hover(0.05));
    for (int k = 0; k < 200; ++k) {
      Wait<OpenedStream> w;
      service_->open_stream(id, std::make_shared<Collector>(), w.cb());
      auto o = w.get();
      ASSERT_TRUE(o.ok());
      if (o.value().stored) {
        EXPECT_TRUE(is_finished(o.value().stored->record.status))
            << to_string(o.value().stored->record.status);
        break;
      }
    }
  }
}

}  // namespace
}  // namespace octosim::service
