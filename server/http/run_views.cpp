#include "http/run_views.hpp"

#include <map>

namespace octosim::http {

using nlohmann::json;

namespace {

json optional_json(const std::optional<double>& v) {
  return v ? json(*v) : json(nullptr);
}
json optional_json(const std::optional<std::string>& v) {
  return v ? json(*v) : json(nullptr);
}

/// The headline metrics shown in lists.
json summary_metrics(const std::optional<json>& m) {
  if (!m || !m->is_object()) return nullptr;
  json s = json::object();
  for (const char* k : {"rmse", "max_abs_error", "max_tilt", "saturation_fraction", "effort", "energy",
                        "steps", "wall_time_s", "realtime_factor"})
    if (auto it = m->find(k); it != m->end()) s[k] = *it;
  return s;
}

json counts_json(const std::map<std::string, std::int64_t>& counts) {
  json out = json::object();
  for (const auto& [kind, n] : counts) out[kind] = n;
  return out;
}

/// The status to show: the engine's while it is live, else the store's.
void overlay_live(json& out, const service::RunView& v) {
  const store::RunRecord& rec = v.record;
  out["status"] = to_string(rec.status);
  out["progress"] = rec.progress;
  out["sim_time"] = rec.sim_time;
  out["paused"] = false;
  if (v.live && !is_finished(rec.status) && !is_finished(v.live->status)) {
    out["status"] = to_string(v.live->status);
    out["paused"] = v.live->paused;
    out["progress"] = v.live->progress;
    out["sim_time"] = v.live->sim_time;
    out["pace"] = v.live->pace;
  }
}

}  // namespace

std::string dump_json(const json& j) {
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

json run_links(const std::string& id) {
  const std::string base = "/api/runs/" + id;
  return {{"self", base},
          {"telemetry", base + "/telemetry"},
          {"stream", base + "/stream"},
          {"commands", base + "/commands"},
          {"cancel", base + "/cancel"}};
}

json event_json(const store::EventRecord& e) {
  json out = {{"t", e.t}, {"kind", e.kind}};
  if (e.detail.is_object())
    for (auto it = e.detail.begin(); it != e.detail.end(); ++it)
      if (it.key() != "t" && it.key() != "kind") out[it.key()] = it.value();
  return out;
}

json owner_json(const std::string& id, const std::string& name) {
  if (id.empty()) return nullptr;
  return {{"id", id}, {"name", name}};
}

json run_summary_json(const service::RunView& v) {
  const store::RunRecord& r = v.record;
  json out = {{"id", r.id},
              {"name", r.name},
              {"scenario", r.scenario},
              {"controller", r.controller},
              {"owner", owner_json(r.owner_id, r.owner_name)},
              {"created_at", r.created_at},
              {"started_at", optional_json(r.started_at)},
              {"finished_at", optional_json(r.finished_at)},
              {"error", optional_json(r.error)},
              {"metrics", r.metrics || !r.metrics_text
                              ? summary_metrics(r.metrics)
                              : summary_metrics(json::parse(*r.metrics_text, nullptr, false))},
              {"event_counts", counts_json(r.event_counts)}};
  overlay_live(out, v);
  return out;
}

json run_detail_json(const service::RunDetail& d) {
  const store::RunRecord& r = d.run.record;
  json out = {{"id", r.id},
              {"name", r.name},
              {"scenario", r.scenario},
              {"controller", r.controller},
              {"owner", owner_json(r.owner_id, r.owner_name)},
              {"config", r.config},
              {"metrics", r.metrics ? *r.metrics : json(nullptr)},
              {"error", optional_json(r.error)},
              {"version", r.version},
              {"git_commit", r.git_commit},
              {"config_hash", r.config_hash},
              {"columns", r.columns},
              {"telemetry_rows", r.telemetry_rows},
              {"links", run_links(r.id)}};
  json timings = {{"created_at", r.created_at},
                  {"started_at", optional_json(r.started_at)},
                  {"finished_at", optional_json(r.finished_at)},
                  {"wall_s", nullptr}};
  // One figure, one value: a run that flew has its wall clock in its metrics (measured by the
  // engine, sim/metrics.hpp), which the store's two timestamps only approach.
  if (r.metrics && r.metrics->contains("wall_time_s"))
    timings["wall_s"] = (*r.metrics)["wall_time_s"];
  else if (r.started_at && r.finished_at)
    timings["wall_s"] = *r.finished_at - *r.started_at;
  out["timings"] = timings;
  overlay_live(out, d.run);
  json events = json::array();
  std::map<std::string, std::int64_t> counts;  // of the events shown: the live run's while it has more
  for (const auto& e : d.events) {
    events.push_back(event_json(e));
    ++counts[e.kind];
  }
  out["events"] = events;
  out["event_counts"] = counts_json(counts);
  return out;
}

json compare_json(const std::vector<std::string>& ids, const std::vector<store::RunRecord>& records) {
  json runs = json::array();
  json table = json::object();  // "rmse/x": [v per run]
  for (std::size_t i = 0; i < records.size(); ++i) {
    const auto& r = records[i];
    runs.push_back({{"id", r.id},
                    {"name", r.name},
                    {"scenario", r.scenario},
                    {"controller", r.controller},
                    {"status", to_string(r.status)},
                    {"metrics", r.metrics ? *r.metrics : json(nullptr)}});
    if (!r.metrics) continue;
    const json flat = r.metrics->flatten();
    for (auto it = flat.begin(); it != flat.end(); ++it) {
      json& col = table[it.key().substr(1)];
      if (!col.is_array()) col = json::array();
      while (col.size() < i) col.push_back(nullptr);
      col.push_back(*it);
    }
  }
  for (auto it = table.begin(); it != table.end(); ++it)
    while (it->size() < records.size()) it->push_back(nullptr);
  return {{"ids", ids}, {"runs", runs}, {"metrics", table}};
}

}  // namespace octosim::http
