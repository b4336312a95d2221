#include "http/telemetry_body.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "http/text_util.hpp"
#include "service/run_recorder.hpp"

namespace octosim::http {

// zlib's fastest level: CSV digits still shrink ~3x, at several times level 6's speed, so a
// compressed download is not held back by its compression.
constexpr int kTelemetryGzipLevel = 1;

TelemetryBody::TelemetryBody(service::RunService& service, std::shared_ptr<service::TelemetryPull> pull,
                             TelemetryFormat format, bool gzip)
    : service_(service),
      pull_(std::move(pull)),
      format_(format),
      gzip_(gzip ? std::make_unique<GzipEncoder>(kTelemetryGzipLevel) : nullptr) {}

void TelemetryBody::append_csv(std::string& out, const store::TelemetryChunk& rows) {
  out.reserve(out.size() + rows.data.size() * 20);
  for (std::size_t i = 0; i < rows.n_rows(); ++i) {
    const auto row = rows.row(i);
    for (std::size_t j = 0; j < row.size(); ++j) {
      if (j) out += ',';
      append_number(out, row[j], std::isnan(row[j]) ? "nan" : (row[j] > 0 ? "inf" : "-inf"));
    }
    out += '\n';
  }
}

void TelemetryBody::append_json(std::string& out, const store::TelemetryChunk& rows, bool first) {
  out.reserve(out.size() + rows.data.size() * 20);
  for (std::size_t i = 0; i < rows.n_rows(); ++i) {
    if (!(first && i == 0)) out += ',';
    out += '[';
    const auto row = rows.row(i);
    for (std::size_t j = 0; j < row.size(); ++j) {
      if (j) out += ',';
      append_number(out, row[j]);
    }
    out += ']';
  }
}

void TelemetryBody::deliver(std::string text, bool last, Piece& piece) {
  if (gzip_) {
    std::string z;
    gzip_->write(text, z);
    if (last) gzip_->finish(z);
    text = std::move(z);
  }
  piece(std::move(text), last ? State::last : State::more);
}

void TelemetryBody::pull(Piece piece) {
  auto self = shared_from_this();
  service_.pull(pull_, [self, piece = std::move(piece)](service::Outcome<store::TelemetryChunk> rows,
                                                        bool last) mutable {
    if (!rows.ok()) return piece({}, State::failed);
    std::string text;
    if (!self->started_) {
      self->started_ = true;
      const auto& cols = self->pull_->columns();
      if (self->format_ == TelemetryFormat::csv) {
        for (std::size_t i = 0; i < cols.size(); ++i) text += (i ? "," : "") + cols[i];
        text += '\n';
      } else {
        text = "{\"columns\":" + nlohmann::json(cols).dump() + ",\"rows\":[";
      }
    }
    if (self->format_ == TelemetryFormat::csv) {
      append_csv(text, rows.value());
    } else {
      append_json(text, rows.value(), self->first_rows_);
      if (last) text += "]}";
    }
    if (!rows.value().empty()) self->first_rows_ = false;
    try {
      self->deliver(std::move(text), last, piece);
    } catch (const std::exception&) {
      piece({}, State::failed);
    }
  });
}

McapTelemetryBody::McapTelemetryBody(service::RunService& service,
                                     std::shared_ptr<service::TelemetryPull> pull,
                                     const service::RunDetail& run, const export_::McapExportOptions& options)
    : service_(service),
      pull_(std::move(pull)),
      export_(
          [&] {
            auto info = export_::run_info(run.run.record);
            info.columns = pull_->columns();
            return info;
          }(),
          options, [this](std::string_view bytes) { out_.append(bytes); }),
      status_(to_string(run.run.record.status)),
      metrics_(run.run.record.metrics.value_or(nlohmann::json())) {
  std::vector<engine::FlightEvent> events;
  for (const auto& e : run.events) events.push_back(service::to_flight_event(e));
  export_.add_events(events);
}

void McapTelemetryBody::pull(Piece piece) {
  auto self = shared_from_this();
  service_.pull(pull_, [self, piece = std::move(piece)](service::Outcome<store::TelemetryChunk> rows,
                                                        bool last) mutable {
    if (!rows.ok()) return piece({}, State::failed);
    try {
      self->export_.rows(rows.value());
      if (last) self->export_.finish(self->status_, self->metrics_);
    } catch (const std::exception&) {
      return piece({}, State::failed);
    }
    std::string text = std::move(self->out_);
    self->out_.clear();
    piece(std::move(text), last ? State::last : State::more);
  });
}

}  // namespace octosim::http
