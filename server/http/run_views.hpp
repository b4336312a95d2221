#pragma once
/// The JSON a client sees of runs (GET /api/runs, /api/runs/{id}, /api/compare, POST
/// /api/runs), built from the service's values. While a run is live its status, progress,
/// simulated time and pace are the engine's; once finished, the store's.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "service/run_service.hpp"

namespace octosim::http {

nlohmann::json run_links(const std::string& id);
nlohmann::json event_json(const store::EventRecord& e);
/// A run's or a sweep's "owner": {"id", "name"} of the student who created it, or null.
nlohmann::json owner_json(const std::string& id, const std::string& name);
/// A run in a list: id, name, scenario, controller, times, status, headline metrics,
/// event_counts ({"gust": 1, ...}: only the kinds it had).
nlohmann::json run_summary_json(const service::RunView& run);
/// A run whole: config, metrics, timings, columns, events and their event_counts, links.
nlohmann::json run_detail_json(const service::RunDetail& detail);
/// GET /api/compare: {ids, runs: [...], metrics: {"rmse/x": [value per run]}}.
nlohmann::json compare_json(const std::vector<std::string>& ids, const std::vector<store::RunRecord>& runs);
/// The compact JSON text of a value (invalid UTF-8 replaced).
std::string dump_json(const nlohmann::json& j);

}  // namespace octosim::http
