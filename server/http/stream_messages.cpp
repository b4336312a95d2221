#include "http/stream_messages.hpp"

#include <nlohmann/json.hpp>

#include "http/text_util.hpp"

namespace octosim::http {

using nlohmann::json;

std::string stored_hello(const store::RunRecord& run, const store::TelemetryChunk& history) {
  json r = run.config.is_object() ? run.config : json::object();
  r["id"] = run.id;
  r["status"] = store::to_string(run.status);
  std::string out = "{\"type\":\"hello\",\"run\":";
  out += r.dump(-1, ' ', false, json::error_handler_t::replace);
  out += ",\"columns\":";
  out += json(run.columns).dump();
  out += ",\"history\":";
  append_rows_json(out, history.data, history.n_cols);
  out += '}';
  return out;
}

std::string stored_end(const store::RunRecord& run) {
  json e = {{"type", "end"},
            {"status", store::to_string(run.status)},
            {"metrics", run.metrics ? *run.metrics : json(nullptr)}};
  if (run.error) e["reason"] = *run.error;
  return e.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::optional<StoredStream> load_stored_stream(store::ReaderPool& readers, const std::string& id,
                                               int max_rows) {
  return readers.with([&](store::RunRepository& repo) -> std::optional<StoredStream> {
    auto run = repo.get_run(id);
    if (!run) return std::nullopt;
    store::TelemetryQuery q;
    const std::int64_t limit = std::max(1, max_rows);
    q.every = static_cast<std::size_t>(std::max<std::int64_t>(1, (run->telemetry_rows + limit - 1) / limit));
    const store::TelemetryChunk rows = repo.read_telemetry(id, q);
    StoredStream s{run->status, stored_hello(*run, rows), {}};
    if (store::is_finished(run->status)) s.end = stored_end(*run);
    return s;
  });
}

}  // namespace octosim::http
