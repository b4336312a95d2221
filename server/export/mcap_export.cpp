#include "export/mcap_export.hpp"

#include <algorithm>
#include <cmath>

#ifndef OCTOSIM_VERSION
#define OCTOSIM_VERSION "0"
#endif

namespace octosim::export_ {

McapRunInfo run_info(const store::RunRecord& record) {
  McapRunInfo info;
  info.id = record.id;
  info.name = record.name;
  info.scenario = record.scenario;
  info.controller = record.controller;
  info.start_unix_s = record.started_at.value_or(record.created_at);
  info.columns = record.columns;
  if (record.config.is_object() && record.config.contains("plant") && record.config["plant"].is_object()) {
    const auto& p = record.config["plant"];
    info.plant.arm = p.value("arm", info.plant.arm);
    info.plant.thrust_max = p.value("thrust_max", info.plant.thrust_max);
  }
  return info;
}

RunEvent run_event(const store::EventRecord& event) {
  RunEvent e;
  e.t = event.t;
  e.kind = event.kind;
  e.detail = event.detail.is_string()
                 ? event.detail.get<std::string>()
                 : event.detail.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return e;
}

namespace {
std::uint64_t to_ns(double s) {
  const double ns = std::round(s * 1e9);
  return ns > 0 && std::isfinite(ns) ? static_cast<std::uint64_t>(ns) : 0;
}
}  // namespace

bool mcap_profile_valid(std::string_view profile) {
  return profile.empty() || profile == "foxglove";
}

std::uint64_t log_time_ns(double start_unix_s, double t) {
  return to_ns(start_unix_s) + to_ns(t);
}

namespace {
McapWriterOptions writer_options(const McapExportOptions& o) {
  McapWriterOptions w;
  w.library = std::string("octosim ") + OCTOSIM_VERSION;
  w.compression = o.compression;
  w.chunk_size = o.chunk_size;
  w.profile = o.profile;
  return w;
}
}  // namespace

McapRunExport::McapRunExport(McapRunInfo info, const McapExportOptions& options, ByteSink sink)
    : info_(std::move(info)),
      writer_(writer_options(options), std::move(sink)),
      messages_(info_.columns, info_.plant) {
  for (const TopicSpec& t : messages_.topics()) {
    const auto schema = writer_.add_schema(t.schema_name, "jsonschema", t.schema);
    const auto idx = static_cast<std::size_t>(t.topic);
    if (channel_.size() <= idx) channel_.resize(idx + 1);
    channel_[idx] = writer_.add_channel(schema, t.name, "json");
  }
}

void McapRunExport::add_events(std::vector<RunEvent> events) {
  events_.erase(events_.begin(), events_.begin() + static_cast<std::ptrdiff_t>(next_event_));
  next_event_ = 0;
  for (auto& e : events) events_.push_back(std::move(e));
  std::stable_sort(events_.begin(), events_.end(),
                   [](const RunEvent& a, const RunEvent& b) { return a.t < b.t; });
}

void McapRunExport::write_events_until(double t) {
  for (; next_event_ < events_.size() && events_[next_event_].t <= t; ++next_event_) {
    const RunEvent& e = events_[next_event_];
    const auto ns = log_time_ns(info_.start_unix_s, e.t);
    writer_.write_message(channel_[static_cast<std::size_t>(Topic::events)], ns, ns, messages_.event(e, ns));
  }
}

void McapRunExport::row(std::span<const double> row) {
  const double t = row[0];
  write_events_until(t);
  const auto ns = log_time_ns(info_.start_unix_s, t);
  messages_.row(row, ns, [&](Topic topic, std::string_view json) {
    writer_.write_message(channel_[static_cast<std::size_t>(topic)], ns, ns, json);
  });
  last_t_ = t;
  ++rows_;
}

void McapRunExport::rows(const store::TelemetryChunk& chunk) {
  for (std::size_t i = 0; i < chunk.n_rows(); ++i) row(chunk.row(i));
}

void McapRunExport::finish(const std::string& status, const nlohmann::json& metrics) {
  write_events_until(std::numeric_limits<double>::infinity());
  const nlohmann::json run{{"id", info_.id},
                           {"name", info_.name},
                           {"scenario", info_.scenario},
                           {"controller", info_.controller},
                           {"status", status}};
  const auto ns = log_time_ns(info_.start_unix_s, last_t_);
  writer_.write_message(channel_[static_cast<std::size_t>(Topic::metrics)], ns, ns,
                        messages_.metrics(run, metrics));
  writer_.finish();
}

}  // namespace octosim::export_
