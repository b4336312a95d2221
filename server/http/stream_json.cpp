#include "http/stream_json.hpp"

#include <nlohmann/json.hpp>

#include "config/run_config_json.hpp"
#include "engine/internals_json.hpp"
#include "engine/run_report.hpp"

namespace octosim::http {

using nlohmann::json;

namespace {

json rows_json(const engine::RowsView& rows) {
  json out = json::array();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto r = rows.row(i);
    out.push_back(std::vector<double>(r.begin(), r.end()));
  }
  return out;
}

engine::StreamEncoder::Text text(const json& j) {
  return std::make_shared<const std::string>(j.dump(-1, ' ', false, json::error_handler_t::replace));
}

}  // namespace

json hello_message(const engine::HelloData& hello) {
  json run = config::to_json(hello.config);
  run["id"] = hello.id;
  run["status"] = hello.paused && hello.status == RunStatus::running ? "paused" : to_string(hello.status);
  run["progress"] = hello.progress;
  run["t"] = hello.t;
  run["queue_position"] = hello.queue_position ? json(*hello.queue_position) : json(nullptr);
  json events = json::array();
  for (const auto& e : hello.events) events.push_back(event_message(e));
  return json{{"type", "hello"},
              {"run", std::move(run)},
              {"columns", hello.columns},
              {"history", rows_json(hello.history)},
              {"events", std::move(events)}};
}

json frame_message(const engine::FrameData& frame) {
  json f{{"type", "frame"}, {"t", frame.t}, {"progress", frame.progress}, {"rows", rows_json(frame.rows)}};
  // Only a queued run's frames say where it stands: a flying run's thirty frames a second per
  // viewer need not carry a null.
  if (frame.queue_position) f["queue_position"] = *frame.queue_position;
  return f;
}

json event_message(const engine::FlightEvent& e) {
  return json{{"type", "event"}, {"t", e.t}, {"kind", e.kind}, {"detail", e.detail}};
}

json reply_message(const engine::CommandReply& r) {
  if (r.ok) return json{{"type", "ack"}, {"id", r.id}, {"command", r.command}, {"t", r.t}};
  return json{{"type", "error"}, {"id", r.id}, {"detail", r.detail}};
}

json end_message(const engine::RunEnd& end) {
  json e = {{"type", "end"},
            {"status", to_string(end.status)},
            {"metrics", end.metrics ? engine::metrics_to_json(*end.metrics) : json::object()},
            {"t", end.sim_time}};
  if (!end.reason.empty() && end.status != RunStatus::completed) e["reason"] = end.reason;
  return e;
}

json internals_message(const engine::InternalsSnapshot& snapshot) {
  json m = engine::internals_to_json(snapshot);
  m["type"] = "internals";
  return m;
}

engine::StreamEncoder::Text JsonStreamEncoder::internals(const engine::InternalsSnapshot& s) const {
  return text(internals_message(s));
}
engine::StreamEncoder::Text JsonStreamEncoder::hello(const engine::HelloData& h) const {
  return text(hello_message(h));
}
engine::StreamEncoder::Text JsonStreamEncoder::frame(const engine::FrameData& f) const {
  return text(frame_message(f));
}
engine::StreamEncoder::Text JsonStreamEncoder::event(const engine::FlightEvent& e) const {
  return text(event_message(e));
}
engine::StreamEncoder::Text JsonStreamEncoder::reply(const engine::CommandReply& r) const {
  return text(reply_message(r));
}
engine::StreamEncoder::Text JsonStreamEncoder::end(const engine::RunEnd& e) const {
  return text(end_message(e));
}

}  // namespace octosim::http
