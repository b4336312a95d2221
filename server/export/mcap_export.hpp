#pragma once
/// A run as an MCAP file: its record, rows, events and metrics through FoxgloveMessages into
/// an McapWriter, one batch of rows at a time (bounded memory, whatever the run's length).
///
/// Times: every message's log_time is the run's wall-clock start plus its simulated time t, in
/// nanoseconds since the Unix epoch: log_time = round(start · 1e9) + round(t · 1e9), where start is the
/// run's started_at (else created_at) on the server and the moment `octosim run` began flying
/// on the command line. publish_time is the same (the simulation publishes as it steps), and
/// the foxglove.* messages' `timestamp` fields carry it too. So a viewer's clock shows when the
/// run flew, and subtracting the first message's time gives the simulated time (also the `t`
/// field of the octosim.* messages). /metrics is stamped with the last row's time.

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "export/foxglove_messages.hpp"
#include "export/mcap_writer.hpp"
#include "store/records.hpp"

namespace octosim::export_ {

/// What the export needs to know of the run, besides its rows.
struct McapRunInfo {
  std::string id, name, scenario, controller;
  double start_unix_s = 0.0;         // the wall-clock start [s since the epoch]
  std::vector<std::string> columns;  // the telemetry columns, in row order
  sim::PlantParams plant;            // arm and thrust_max draw the vehicle
};

/// The run's start, plant and columns from its stored record.
McapRunInfo run_info(const store::RunRecord& record);
RunEvent run_event(const store::EventRecord& event);

/// round(start_unix_s · 1e9) + round(t · 1e9) [ns] (each term 0 if negative): summed in
/// integers, so the simulated time keeps its nanoseconds (a double of the sum would keep
/// 256 ns steps) and the live Foxglove feed, which adds the same two terms, agrees exactly.
std::uint64_t log_time_ns(double start_unix_s, double t);

struct McapExportOptions {
  McapCompression compression = McapCompression::none;
  std::size_t chunk_size = std::size_t{1} << 20;
  std::string profile;  // the Header's: "" or "foxglove" (mcap_profile_valid)
};

/// The Header profiles an export may name: "" (none) and "foxglove" (Foxglove's JSON schemas).
bool mcap_profile_valid(std::string_view profile);

class McapRunExport {
 public:
  McapRunExport(McapRunInfo info, const McapExportOptions& options, ByteSink sink);

  /// Events (any order) to write among the rows, each before the first row at or after its t;
  /// those left at finish() are written then.
  void add_events(std::vector<RunEvent> events);
  void row(std::span<const double> row);
  void rows(const store::TelemetryChunk& chunk);
  /// Writes the remaining events and /metrics ({"run": ..., "metrics": metrics or null}), then
  /// ends the file.
  void finish(const std::string& status, const nlohmann::json& metrics);

  const McapWriter& writer() const { return writer_; }
  std::uint64_t rows_written() const { return rows_; }

 private:
  void write_events_until(double t);

  McapRunInfo info_;
  McapWriter writer_;
  FoxgloveMessages messages_;
  std::vector<std::uint16_t> channel_;  // by Topic
  std::vector<RunEvent> events_;        // sorted by t, from next_event_
  std::size_t next_event_ = 0;
  double last_t_ = 0.0;
  std::uint64_t rows_ = 0;
};

}  // namespace octosim::export_
