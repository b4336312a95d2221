#pragma once
/// The JSON a client sees of sweeps (GET /api/sweeps, /api/sweeps/{id}, its cases, POST
/// /api/sweeps, the progress stream), built from the sweep service's values.

#include <nlohmann/json.hpp>
#include <string>

#include "service/sweep_service.hpp"

namespace octosim::http {

nlohmann::json sweep_links(const std::string& id);
/// {status, flights_done, flights_total, fraction, cases_done, cases_total, completed,
///  diverged, grounded, crashed, rate_flights_per_s, elapsed_s, eta_s, queue_position}.
nlohmann::json sweep_progress_json(const service::SweepProgressView& p);
/// A sweep in a list: the stored record without its spec, its progress, links.
nlohmann::json sweep_summary_json(const service::SweepView& v);
/// A sweep whole: the record with its normalised spec, progress, controllers (labels),
/// metrics, params (the pointers a case sets), aggregates unless they were left out, links.
nlohmann::json sweep_detail_json(const service::SweepDetail& d);
/// {total, offset, cases: [flight...]}; a flight is its case, controller (index and label),
/// params, status, success, sim_time, metrics {path: value|null}, error, run_id.
nlohmann::json flight_page_json(const service::FlightPageView& v, std::int64_t offset);
/// One flight with its run config (POST it to /api/runs to fly it again with full telemetry).
nlohmann::json flight_json(const service::FlightView& v);

}  // namespace octosim::http
