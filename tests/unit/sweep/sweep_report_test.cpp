#include "sweep/sweep_report.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "store/database.hpp"
#include "sweep/sweep_runner.hpp"

namespace octosim::sweep {
namespace {

using nlohmann::json;

/// A sweep of 4 cases × 2 controllers whose flights are written by hand, so every aggregate
/// can be computed by hand.
class SweepReportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    json doc = {{"base", {{"scenario", "hover"}, {"duration", 1.0}}},
                {"controllers", {"pid", "smc"}},
                {"grid", {{"/plant/mass", {1.0, 1.5, 2.0, 2.5}}}},
                {"metrics", {"rmse/z", "max_tilt"}}};
    plan_.emplace(std::move(*load_sweep(doc).plan));
    SweepRepository repo(db_);
    SweepRecord s;
    s.spec = to_json(plan_->spec());
    s.n_cases = 4;
    s.n_flights = 8;
    s.shard_flights = 8;
    id_ = repo.create_sweep(s);
    // pid: rmse/z 1, 2, 3, 4 (all completed, success on cases 0-2); max_tilt 0.1 × case.
    // smc: rmse/z 0.5, 2.5, -, 3 (case 2 diverged), success on 0 and 3.
    add(0, 0, FlightStatus::completed, true, 1.0, 0.0);
    add(1, 0, FlightStatus::completed, true, 2.0, 0.1);
    add(2, 0, FlightStatus::completed, true, 3.0, 0.2);
    add(3, 0, FlightStatus::completed, false, 4.0, 0.3);
    add(0, 1, FlightStatus::completed, true, 0.5, 0.0);
    add(1, 1, FlightStatus::completed, false, 2.5, 0.1);
    add(2, 1, FlightStatus::diverged, false, 9.0, 0.9, 0.4);
    add(3, 1, FlightStatus::completed, true, 3.0, 0.3);
  }

  void add(std::int64_t k, int c, FlightStatus status, bool success, double rmse, double tilt,
           double sim_time = 1.0) {
    FlightRecord f;
    f.case_index = k;
    f.controller_index = c;
    f.params = plan_->params(k);
    f.status = status;
    f.success = success;
    f.sim_time = sim_time;
    f.metrics = {rmse, tilt};
    if (status == FlightStatus::diverged) f.error = "tilt exceeded 80 deg";
    ASSERT_TRUE(SweepRepository(db_).insert_flight(id_, f, plan_->spec().metrics));
  }

  SweepRecord sweep() { return *SweepRepository(db_).get_sweep(id_); }

  store::Database db_ = store::Database::open(":memory:", store::source_migrations_dir());
  std::optional<SweepPlan> plan_;
  std::string id_;
};

TEST_F(SweepReportTest, PerControllerAggregatesByHand) {
  SweepRepository repo(db_);
  const SweepAggregates a = aggregate_sweep(repo, sweep(), *plan_);
  EXPECT_EQ(a.flights_recorded, 8);
  ASSERT_EQ(a.controllers.size(), 2u);
  const ControllerAggregate& pid = a.controllers[0];
  EXPECT_EQ(pid.label, "pid");
  EXPECT_EQ(pid.flights, 4);
  EXPECT_EQ(pid.completed, 4);
  EXPECT_EQ(pid.successes, 3);
  EXPECT_DOUBLE_EQ(pid.success_rate, 0.75);
  const Interval ci = wilson_interval(3, 4);
  EXPECT_EQ(pid.success_ci.lo, ci.lo);
  EXPECT_EQ(pid.success_ci.hi, ci.hi);
  EXPECT_EQ(pid.metrics[0].n, 4u);
  EXPECT_DOUBLE_EQ(pid.metrics[0].mean, 2.5);
  EXPECT_DOUBLE_EQ(pid.metrics[0].sd, std::sqrt(5.0 / 3.0));  // Σ(x − 2.5)² = 5
  EXPECT_DOUBLE_EQ(pid.metrics[0].p50, 2.5);
  EXPECT_DOUBLE_EQ(pid.metrics[0].p95, 3.85);  // h = 2.85: 3 + 0.85
  const ControllerAggregate& smc = a.controllers[1];
  EXPECT_EQ(smc.diverged, 1);
  EXPECT_EQ(smc.completed, 3);
  EXPECT_EQ(smc.metrics[0].n, 3u);  // the diverged flight's metrics are left out
  EXPECT_DOUBLE_EQ(smc.metrics[0].mean, 2.0);
  EXPECT_EQ(smc.successes, 2);
}

TEST_F(SweepReportTest, LostFlightsAreCountedByTheJudgesCausePerController) {
  SweepRepository repo(db_);
  EXPECT_EQ(aggregate_sweep(repo, sweep(), *plan_).controllers[1].causes.unknown, 1);  // no cause named
  SweepRecord s = sweep();
  s.id.clear();
  const std::string other = repo.create_sweep(s);
  const auto put = [&](std::int64_t k, int c, FlightStatus status, const char* error) {
    FlightRecord f;
    f.case_index = k;
    f.controller_index = c;
    f.params = plan_->params(k);
    f.status = status;
    f.metrics = {1.0, 0.1};
    if (error) f.error = error;
    ASSERT_TRUE(repo.insert_flight(other, f, plan_->spec().metrics));
  };
  put(0, 0, FlightStatus::diverged, "tilt exceeded 80 deg; saturated: feasible throughout");
  put(1, 0, FlightStatus::grounded, "resting on the ground at the end; infeasible: from t = 0 s");
  put(2, 0, FlightStatus::diverged, "crashed: touched the ground at 3 m/s; infeasible: from t = 61 s");
  put(3, 0, FlightStatus::completed, nullptr);
  put(0, 1, FlightStatus::grounded, "resting on the ground at the end; grounded: feasible throughout");
  put(1, 1, FlightStatus::diverged, "tilt exceeded 80 deg; unstable: feasible throughout");
  put(2, 1, FlightStatus::completed, nullptr);
  put(3, 1, FlightStatus::completed, nullptr);
  const SweepRecord rec = *repo.get_sweep(other);
  const SweepAggregates a = aggregate_sweep(repo, rec, *plan_);
  const CauseCounts& pid = a.controllers[0].causes;
  EXPECT_EQ(a.controllers[0].diverged, 2);
  EXPECT_EQ(a.controllers[0].grounded, 1);
  EXPECT_EQ(a.controllers[0].completed, 1);
  EXPECT_EQ(pid.infeasible, 2);
  EXPECT_EQ(pid.saturated, 1);
  EXPECT_EQ(pid.grounded + pid.unstable + pid.unknown, 0);
  const CauseCounts& smc = a.controllers[1].causes;
  EXPECT_EQ(smc.grounded, 1);
  EXPECT_EQ(smc.unstable, 1);
  EXPECT_EQ(smc.infeasible + smc.saturated + smc.unknown, 0);
  const json j = to_json(a, *plan_);
  EXPECT_EQ(j["controllers"][0]["causes"],
            (json{{"infeasible", 2}, {"saturated", 1}, {"grounded", 0}, {"unstable", 0}}));
  EXPECT_EQ(j["controllers"][1]["grounded"], 1);
  const std::string text = format_report(rec, *plan_, a);
  EXPECT_NE(text.find("pid: 4 flights, 1 completed, 2 diverged, 1 grounded, 0 crashed"), std::string::npos)
      << text;
  EXPECT_NE(text.find("why the 3 diverged or grounded were lost (judged on the true plant): 2 infeasible, 1 "
                      "saturated, 0 grounded, 0 unstable"),
            std::string::npos)
      << text;
  EXPECT_EQ(repo.count_outcomes(other).grounded, 2);
  EXPECT_EQ(repo.count_by_status(other).at(FlightStatus::grounded), 2);
}

TEST_F(SweepReportTest, PairedDifferencesOverCasesBothCompleted) {
  SweepRepository repo(db_);
  const SweepAggregates a = aggregate_sweep(repo, sweep(), *plan_);
  ASSERT_EQ(a.pairs.size(), 1u);
  const PairedDifference& d = a.pairs[0].metrics[0];
  // Cases 0, 1, 3: pid − smc = 0.5, −0.5, 1: mean 1/3, sd √(Σ(d − 1/3)²/2).
  EXPECT_EQ(d.n, 3u);
  EXPECT_NEAR(d.mean, 1.0 / 3.0, 1e-15);
  const double ss = std::pow(0.5 - 1.0 / 3, 2) + std::pow(-0.5 - 1.0 / 3, 2) + std::pow(1.0 - 1.0 / 3, 2);
  EXPECT_NEAR(d.sd, std::sqrt(ss / 2.0), 1e-15);
  const double half = 4.302652729749464 * d.sd / std::sqrt(3.0);
  EXPECT_NEAR(d.ci.lo, d.mean - half, 1e-9);
  EXPECT_NEAR(d.ci.hi, d.mean + half, 1e-9);
}

TEST_F(SweepReportTest, WorstFlightsFailuresFirstThenByTheMetric) {
  SweepRepository repo(db_);
  AggregateOptions o;
  o.worst_metric = 0;
  o.worst_n = 3;
  const SweepAggregates a = aggregate_sweep(repo, sweep(), *plan_, o);
  ASSERT_EQ(a.worst.size(), 3u);
  EXPECT_EQ(a.worst[0].status, FlightStatus::diverged);
  EXPECT_EQ(a.worst[0].case_index, 2);
  EXPECT_EQ(a.worst[1].case_index, 3);  // pid, 4
  EXPECT_EQ(a.worst[1].controller_index, 0);
  EXPECT_EQ(a.worst[2].value, 3.0);  // case 2 pid, 3 (before case 3 smc, 3: by case)
  EXPECT_EQ(a.worst[2].case_index, 2);
  EXPECT_EQ(a.worst[0].params, plan_->params(2));
}

TEST_F(SweepReportTest, CsvIsOneRowPerFlight) {
  SweepRepository repo(db_);
  std::ostringstream out;
  write_csv(repo, sweep(), *plan_, out);
  std::istringstream lines(out.str());
  std::string header, first, diverged;
  std::getline(lines, header);
  std::getline(lines, first);
  EXPECT_EQ(header, "case,controller,/plant/mass,status,success,rmse/z,max_tilt,error");
  EXPECT_EQ(first, "0,pid,1.0,completed,1,1,0,");
  for (int i = 0; i < 5; ++i) std::getline(lines, diverged);
  EXPECT_EQ(diverged, "2,smc,2.0,diverged,0,9,0.9,tilt exceeded 80 deg");
  // JSON: the aggregates, then every case.
  std::ostringstream js;
  write_json(repo, sweep(), *plan_, aggregate_sweep(repo, sweep(), *plan_), js);
  const json doc = json::parse(js.str());
  EXPECT_EQ(doc["cases"].size(), 8u);
  EXPECT_EQ(doc["aggregates"]["controllers"][0]["success_rate"], 0.75);
  EXPECT_EQ(doc["aggregates"]["paired"][0]["metrics"]["rmse/z"]["n"], 3);
  EXPECT_EQ(doc["sweep"]["n_cases"], 4);
  const std::string text = format_report(sweep(), *plan_, aggregate_sweep(repo, sweep(), *plan_));
  EXPECT_NE(text.find("pid: 4 flights, 4 completed"), std::string::npos) << text;
  EXPECT_NE(text.find("paired differences pid - smc"), std::string::npos) << text;
}

TEST_F(SweepReportTest, IncompleteCasesAndStatusCounts) {
  SweepRepository repo(db_);
  EXPECT_TRUE(repo.incomplete_cases(id_, 4, 2).empty());
  EXPECT_EQ(repo.incomplete_cases(id_, 6, 2), (std::vector<std::int64_t>{4, 5}));
  const auto counts = repo.count_by_status(id_);
  EXPECT_EQ(counts.at(FlightStatus::completed), 7);
  EXPECT_EQ(counts.at(FlightStatus::diverged), 1);
  EXPECT_EQ(counts.at(FlightStatus::crashed), 0);
  FlightRecord again;
  again.case_index = 0;
  EXPECT_FALSE(repo.insert_flight(id_, again, plan_->spec().metrics));  // already there
  FlightQuery q;
  q.controller = 1;
  q.status = FlightStatus::completed;
  EXPECT_EQ(repo.page_flights(id_, plan_->spec().metrics, q).total, 3);
}

}  // namespace
}  // namespace octosim::sweep
