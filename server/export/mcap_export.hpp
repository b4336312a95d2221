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
/// field of the octosim.* messages).
///
/// /metrics is the file's last message, stamped with the latest time before it: the last row's
/// t, or a later event's (a run that diverged between two recorded rows). A slice (from, to)
/// holds the rows and the events within [from, to] only, so its /metrics is stamped at the end
/// of what the slice holds (its last row's t, or a later event's), never outside [from, to]; a
/// slice with no row and no event stamps it at max(from, 0). Every log time in a file is then
/// in order: each event before the first row at or after its t, /metrics last.

#include <cstdint>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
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
  RowGrid grid;                      // dt_control and record_every: where the scene rows are
};

/// The run's start, plant, row grid and columns from its stored record.
McapRunInfo run_info(const store::RunRecord& record);

/// round(start_unix_s · 1e9) + round(t · 1e9) [ns] (each term 0 if negative): summed in
/// integers, so the simulated time keeps its nanoseconds (a double of the sum would keep
/// 256 ns steps) and the live Foxglove feed, which adds the same two terms, agrees exactly.
std::uint64_t log_time_ns(double start_unix_s, double t);

struct McapExportOptions {
  McapCompression compression = McapCompression::none;
  std::size_t chunk_size = std::size_t{1} << 20;
  std::string profile;  // the Header's: "" or "foxglove" (mcap_profile_valid)
  /// The slice of simulated time the rows given come from [s]: events outside it are left out.
  double t_from = -std::numeric_limits<double>::infinity();
  double t_to = std::numeric_limits<double>::infinity();
};

/// The Header profiles an export may name: "" (none) and "foxglove" (Foxglove's JSON schemas).
bool mcap_profile_valid(std::string_view profile);

class McapRunExport {
 public:
  McapRunExport(McapRunInfo info, const McapExportOptions& options, ByteSink sink);

  /// Events (any order) to write among the rows, each before the first row at or after its t;
  /// those left at finish() are written then. Those outside [t_from, t_to] are left out.
  void add_events(const std::vector<engine::FlightEvent>& events);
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
  double t_from_, t_to_;
  McapWriter writer_;
  FoxgloveMessages messages_;
  std::vector<std::uint16_t> channel_;       // by Topic
  std::vector<engine::FlightEvent> events_;  // sorted by t, from next_event_
  std::size_t next_event_ = 0;
  std::optional<double> last_t_;  // of the last message written
  std::uint64_t rows_ = 0;
};

}  // namespace octosim::export_
