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
  if (record.config.is_object()) {
    info.grid.dt_control = record.config.value("dt_control", info.grid.dt_control);
    info.grid.record_every = record.config.value("record_every", info.grid.record_every);
  }
  return info;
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
      t_from_(options.t_from),
      t_to_(options.t_to),
      writer_(writer_options(options), std::move(sink)),
      messages_(info_.columns, info_.plant, info_.grid) {
  for (const TopicSpec& t : messages_.topics()) {
    const auto schema = writer_.add_schema(t.schema_name, "jsonschema", t.schema);
    const auto idx = static_cast<std::size_t>(t.topic);
    if (channel_.size() <= idx) channel_.resize(idx + 1);
    channel_[idx] = writer_.add_channel(schema, t.name, "json");
  }
}

void McapRunExport::add_events(const std::vector<engine::FlightEvent>& events) {
  events_.erase(events_.begin(), events_.begin() + static_cast<std::ptrdiff_t>(next_event_));
  next_event_ = 0;
  for (const auto& e : events)
    if (e.t >= t_from_ && e.t <= t_to_) events_.push_back(e);
  std::stable_sort(events_.begin(), events_.end(),
                   [](const engine::FlightEvent& a, const engine::FlightEvent& b) { return a.t < b.t; });
}

void McapRunExport::write_events_until(double t) {
  for (; next_event_ < events_.size() && events_[next_event_].t <= t; ++next_event_) {
    const engine::FlightEvent& e = events_[next_event_];
    const auto ns = log_time_ns(info_.start_unix_s, e.t);
    writer_.write_message(channel_[static_cast<std::size_t>(Topic::events)], ns, ns, messages_.event(e, ns));
    last_t_ = std::max(last_t_.value_or(e.t), e.t);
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
  const double t = last_t_.value_or(std::max(t_from_, 0.0));
  const auto ns = log_time_ns(info_.start_unix_s, t);
  writer_.write_message(channel_[static_cast<std::size_t>(Topic::metrics)], ns, ns,
                        messages_.metrics(run, metrics));
  writer_.finish();
}

}  // namespace octosim::export_
