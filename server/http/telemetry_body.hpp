#pragma once
/// A run's telemetry as a streamed body: CSV (a header line, then one line a row) or JSON
/// ({"columns": [...], "rows": [[...], ...]}), optionally gzip-compressed, produced one batch
/// of rows at a time from the run service. Batches are read and formatted (and compressed) on
/// the service's executor; the session asks for the next one only when the last is written,
/// so memory stays at about one batch per download whatever the run's length.

#include <memory>
#include <string>

#include "export/mcap_export.hpp"
#include "http/gzip.hpp"
#include "http/http_types.hpp"
#include "service/run_service.hpp"

namespace octosim::http {

enum class TelemetryFormat { csv, json };

class TelemetryBody final : public BodySource, public std::enable_shared_from_this<TelemetryBody> {
 public:
  TelemetryBody(service::RunService& service, std::shared_ptr<service::TelemetryPull> pull,
                TelemetryFormat format, bool gzip);
  void pull(Piece piece) override;

  /// Appends the rows as CSV lines / as JSON arrays (with a leading comma unless `first`).
  static void append_csv(std::string& out, const store::TelemetryChunk& rows);
  static void append_json(std::string& out, const store::TelemetryChunk& rows, bool first);

 private:
  void deliver(std::string text, bool last, Piece& piece);

  service::RunService& service_;
  std::shared_ptr<service::TelemetryPull> pull_;
  TelemetryFormat format_;
  std::unique_ptr<GzipEncoder> gzip_;
  bool started_ = false;    // the header (CSV line, JSON prefix) is out
  bool first_rows_ = true;  // no row is out yet
};

/// A run's telemetry as an MCAP file (export/mcap_export.hpp), produced as its rows are read:
/// each batch of rows from the run service becomes the MCAP bytes it completes (whole chunks of
/// about 1 MiB and their indexes), and the last adds the events left, /metrics and the summary.
/// The run's record (start time, plant, status, metrics) and events come from RunService::get.
class McapTelemetryBody final : public BodySource, public std::enable_shared_from_this<McapTelemetryBody> {
 public:
  McapTelemetryBody(service::RunService& service, std::shared_ptr<service::TelemetryPull> pull,
                    const service::RunDetail& run, const export_::McapExportOptions& options);
  void pull(Piece piece) override;

 private:
  service::RunService& service_;
  std::shared_ptr<service::TelemetryPull> pull_;
  std::string out_;  // the bytes the writer has produced since the last piece
  export_::McapRunExport export_;
  std::string status_;
  nlohmann::json metrics_;
};

}  // namespace octosim::http
