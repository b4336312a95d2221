#include "http/stream_messages.hpp"

#include <nlohmann/json.hpp>

#include "http/run_views.hpp"
#include "http/stream_json.hpp"
#include "http/text_util.hpp"

namespace octosim::http {

using nlohmann::json;

std::string stored_hello(const service::StoredStream& s) {
  const store::RunRecord& run = s.record;
  json r = run.config.is_object() ? run.config : json::object();
  r["id"] = run.id;
  r["status"] = to_string(run.status);
  std::string out = "{\"type\":\"hello\",\"run\":";
  out += dump_json(r);
  out += ",\"columns\":";
  out += json(run.columns).dump();
  out += ",\"history\":";
  append_rows_json(out, s.history.data, s.history.n_cols);
  json events = json::array();
  for (const auto& e : s.events) events.push_back(event_message(service::to_flight_event(e)));
  out += ",\"events\":";
  out += dump_json(events);
  out += '}';
  return out;
}

std::string stored_end(const store::RunRecord& run) {
  json e = {{"type", "end"},
            {"status", to_string(run.status)},
            {"metrics", run.metrics ? *run.metrics : json(nullptr)}};
  if (run.error) e["reason"] = *run.error;
  return dump_json(e);
}

}  // namespace octosim::http
