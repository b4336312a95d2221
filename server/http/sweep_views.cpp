#include "http/sweep_views.hpp"

#include "http/run_views.hpp"

namespace octosim::http {

using nlohmann::json;

namespace {

json plan_parts(const sweep::SweepPlan& plan, json out) {
  json controllers = json::array();
  for (int c = 0; c < plan.n_controllers(); ++c) controllers.push_back(plan.controller_label(c));
  out["controllers"] = std::move(controllers);
  out["metrics"] = plan.spec().metrics;
  out["params"] = plan.param_pointers();
  return out;
}

}  // namespace

json sweep_links(const std::string& id) {
  const std::string base = "/api/sweeps/" + id;
  return {{"self", base},
          {"cases", base + "/cases"},
          {"results_csv", base + "/results.csv"},
          {"progress", base + "/progress"},
          {"cancel", base + "/cancel"}};
}

json sweep_progress_json(const service::SweepProgressView& p) {
  const double fraction =
      p.flights_total > 0 ? static_cast<double>(p.flights_done) / static_cast<double>(p.flights_total) : 0.0;
  return {{"status", octosim::to_string(p.status)},
          {"flights_done", p.flights_done},
          {"flights_total", p.flights_total},
          {"fraction", std::min(1.0, fraction)},
          {"cases_done", p.cases_done},
          {"cases_total", p.cases_total},
          {"completed", p.completed},
          {"diverged", p.diverged},
          {"grounded", p.grounded},
          {"crashed", p.crashed},
          {"rate_flights_per_s", p.rate},
          {"elapsed_s", p.elapsed_s},
          {"eta_s", p.eta_s ? json(*p.eta_s) : json(nullptr)},
          {"queue_position", p.queue_position}};
}

json sweep_summary_json(const service::SweepView& v) {
  json j = sweep::to_json(v.record);
  j.erase("spec");
  j["owner"] = owner_json(v.record.owner_id, v.record.owner_name);
  j["status"] = octosim::to_string(v.progress.status);
  j["progress"] = sweep_progress_json(v.progress);
  j["links"] = sweep_links(v.record.id);
  return j;
}

json sweep_detail_json(const service::SweepDetail& d) {
  json j = sweep::to_json(d.sweep.record);
  j["owner"] = owner_json(d.sweep.record.owner_id, d.sweep.record.owner_name);
  j["status"] = octosim::to_string(d.sweep.progress.status);
  j["progress"] = sweep_progress_json(d.sweep.progress);
  if (d.plan) j = plan_parts(*d.plan, std::move(j));
  if (d.aggregates && d.plan) j["aggregates"] = sweep::to_json(*d.aggregates, *d.plan);  // unless left out
  j["links"] = sweep_links(d.sweep.record.id);
  return j;
}

json flight_page_json(const service::FlightPageView& v, std::int64_t offset) {
  json cases = json::array();
  for (const auto& f : v.page.flights) cases.push_back(sweep::to_json(f, *v.plan));
  return {{"total", v.page.total}, {"offset", offset}, {"cases", std::move(cases)}};
}

json flight_json(const service::FlightView& v) {
  return sweep::to_json(v.flight, *v.plan);  // with its config, read with the flight
}

}  // namespace octosim::http
