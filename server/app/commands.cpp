#include "app/commands.hpp"

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "config/presets.hpp"
#include "config/run_config_json.hpp"
#include "engine/internals.hpp"
#include "engine/internals_json.hpp"
#include "engine/labels.hpp"
#include "engine/run_report.hpp"
#include "engine/telemetry.hpp"
#include "export/mcap_export.hpp"

namespace octosim::app {

using nlohmann::json;

namespace {

/// Thrown for a bad config or argument: exit 2 with one line.
struct BadConfig {
  std::string message;
};

/// A file that cannot be read or written is an I/O failure (exit 1, through main): the message
/// names the path and the system's reason, read from errno right after the failing call.
std::runtime_error io_error(const std::string& path, const char* what, int err) {
  return std::runtime_error(path + ": cannot " + what + ": " + std::strerror(err));
}

}  // namespace

std::string read_text_file(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw io_error(path, "read", errno);
  std::string text;
  char buf[1 << 16];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
  const int err = std::ferror(f) ? errno : 0;  // a folder opens, then fails to read (EISDIR)
  std::fclose(f);
  if (err) throw io_error(path, "read", err);
  return text;
}

namespace {

/// Buffers CSV rows and writes them in large blocks.
class CsvFileSink final : public engine::TelemetrySink {
 public:
  CsvFileSink(const std::string& path, const std::vector<std::string>& columns)
      : out_(path, std::ios::binary) {
    if (!out_) throw io_error(path, "write", errno);
    buf_ = engine::csv_header(columns);
    buf_.reserve(kFlushAt + 4096);
  }
  ~CsvFileSink() override { flush(); }
  void row(const engine::TelemetryRow& r) override {
    engine::append_csv_row(buf_, r);
    if (buf_.size() >= kFlushAt) flush();
  }
  void flush() {
    out_.write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
    buf_.clear();
    out_.flush();
  }

 private:
  static constexpr std::size_t kFlushAt = 1 << 20;
  std::ofstream out_;
  std::string buf_;
};

/// Streams the recorded rows into an MCAP file (export/mcap_export.hpp) as they come.
class McapFileSink final : public engine::TelemetrySink {
 public:
  McapFileSink(const std::string& path, export_::McapRunInfo info, const export_::McapExportOptions& options)
      : out_(path, std::ios::binary),
        export_(std::move(info), options,
                [this](std::string_view bytes) {
                  out_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
                }),
        path_(path) {
    if (!out_) throw io_error(path, "write", errno);
  }
  void row(const engine::TelemetryRow& r) override {
    export_.row(std::span<const double>(r.v.data(), static_cast<std::size_t>(r.size)));
  }
  void finish(const engine::HeadlessResult& r) {
    export_.add_events(r.events);
    export_.finish(octosim::to_string(r.outcome.status), engine::metrics_to_json(r.metrics));
    out_.flush();
    if (!out_) throw io_error(path_, "write", errno);
  }

 private:
  std::ofstream out_;
  export_::McapRunExport export_;
  std::string path_;
};

/// Hands every row to each sink.
class TeeSink final : public engine::TelemetrySink {
 public:
  explicit TeeSink(std::vector<engine::TelemetrySink*> sinks) : sinks_(std::move(sinks)) {}
  void row(const engine::TelemetryRow& r) override {
    for (auto* s : sinks_) s->row(r);
  }

 private:
  std::vector<engine::TelemetrySink*> sinks_;
};

json load_document(const RunOptions& o) {
  json doc = json::object();
  if (!o.config_path.empty()) {
    if (auto err = config::parse_json_text(read_text_file(o.config_path), 32, doc))
      throw BadConfig{o.config_path + ": " + err->message()};
    // The same words as the server's 400 for the same document: one parser says it.
    if (!doc.is_object())
      throw BadConfig{o.config_path + ": " + config::parse_run_config(doc).errors.front().message()};
  }
  if (!o.scenario.empty()) doc["scenario"] = o.scenario;
  if (!o.controller.empty()) {
    if (!doc.contains("controller") || !doc["controller"].is_object()) doc["controller"] = json::object();
    doc["controller"]["type"] = o.controller;
  }
  if (o.record_every) doc["record_every"] = *o.record_every;
  for (const auto& s : o.sets)
    if (auto err = config::apply_override(doc, s)) throw BadConfig{err->message()};
  return doc;
}

config::RunConfig parse_or_throw(const json& doc) {
  config::ParseResult r = config::parse_run_config(doc);
  if (!r.ok()) {
    std::string line;
    for (const auto& e : r.errors) line += (line.empty() ? "" : "; ") + e.message();
    throw BadConfig{line};
  }
  return *r.config;
}

int bad_config(const BadConfig& e) {
  std::fprintf(stderr, "octosim: bad config: %s\n", e.message.c_str());
  return kExitBadConfig;
}

json result_json(const config::RunConfig& cfg, const engine::HeadlessResult& r) {
  return engine::run_result_json(cfg, r);
}

/// "diverged at t = 2.08 s: tilt exceeded 80 deg; unstable: ...", for stderr.
std::string outcome_line(const engine::RunOutcome& o) {
  return std::string(octosim::to_string(o.status)) + " at t = " + config::shortest(o.t) + " s: " + o.reason;
}

/// `run --internals AXIS --at T`: flies to the control step at T and prints that step's
/// internals of AXIS (engine/internals_json.hpp), one JSON object.
int run_internals(const RunOptions& opts, const config::RunConfig& cfg) {
  if (opts.internals_axis.empty()) return bad_config({"--at: needs --internals AXIS"});
  const auto axis = engine::axis_from_name(opts.internals_axis);
  if (!axis)
    return bad_config({"--internals: must be x, y, z, phi, theta or psi, got " + opts.internals_axis});
  if (opts.internals_at.empty())
    return bad_config({"--at: --internals needs the time T [s] of the step shown"});
  if (!opts.csv_path.empty() || !opts.mcap_path.empty() || !opts.metrics_path.empty())
    return bad_config({"--internals: prints the internals only; leave out --csv, --mcap and --metrics"});
  double t = 0.0;
  try {
    std::size_t used = 0;
    t = std::stod(opts.internals_at, &used);
    if (used != opts.internals_at.size()) throw std::invalid_argument("trailing characters");
  } catch (const std::exception&) {
    return bad_config({"--at: must be a number of seconds, got " + opts.internals_at});
  }
  const long long total = std::llround(cfg.duration / cfg.dt_control);
  if (!(t >= 0.0 && t <= cfg.duration + 0.5 * cfg.dt_control) || total < 1)
    return bad_config({"--at: must be in [0, " + config::shortest(cfg.duration) +
                       "] s, the run's duration, got " + opts.internals_at});
  const long long step = std::min(engine::step_at(cfg, t), total - 1);
  const engine::Reflight r = engine::fly_to_step(cfg, step, *axis);
  if (!r.reached) {
    std::fprintf(stderr, "octosim: before --at, %s\n", outcome_line(r.outcome).c_str());
    return kExitDiverged;
  }
  if (!r.has_snapshot) throw std::runtime_error("the controller shows no internals");
  std::cout << engine::internals_to_json(r.snapshot).dump(2) << "\n";
  return kExitOk;
}

}  // namespace

int cmd_run(const RunOptions& opts) {
  config::RunConfig cfg;
  try {
    cfg = parse_or_throw(load_document(opts));
  } catch (const BadConfig& e) {
    return bad_config(e);
  }
  if (!opts.internals_axis.empty() || !opts.internals_at.empty()) return run_internals(opts, cfg);
  export_::McapCompression compression = export_::default_compression();
  if (opts.mcap_compression == "none") {
    compression = export_::McapCompression::none;
  } else if (opts.mcap_compression == "zstd") {
    if (!export_::zstd_available()) return bad_config({"--mcap-compression: this build has no zstd"});
    compression = export_::McapCompression::zstd;
  } else if (!opts.mcap_compression.empty()) {
    return bad_config({"--mcap-compression: must be zstd or none, got " + opts.mcap_compression});
  }
  if (!export_::mcap_profile_valid(opts.mcap_profile))
    return bad_config({"--mcap-profile: must be foxglove or empty, got " + opts.mcap_profile});
  const export_::McapExportOptions mcap_options{compression, export_::McapExportOptions{}.chunk_size,
                                                opts.mcap_profile};
  engine::HeadlessResult r;
  const std::vector<std::string> columns = engine::run_telemetry_columns(cfg);
  std::unique_ptr<CsvFileSink> csv;
  std::unique_ptr<McapFileSink> mcap;
  std::vector<engine::TelemetrySink*> sinks;
  if (!opts.csv_path.empty())
    sinks.push_back((csv = std::make_unique<CsvFileSink>(opts.csv_path, columns)).get());
  if (!opts.mcap_path.empty()) {
    export_::McapRunInfo info;
    info.name = cfg.name;
    info.scenario = cfg.scenario;
    info.controller = config::to_json(cfg)["controller"]["type"].get<std::string>();
    // The wall-clock moment the flight starts: log_time = this + t (export/mcap_export.hpp).
    info.start_unix_s =
        std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
    info.columns = columns;
    info.plant = cfg.plant;
    info.grid = {cfg.dt_control, cfg.record_every};
    sinks.push_back(
        (mcap = std::make_unique<McapFileSink>(opts.mcap_path, std::move(info), mcap_options)).get());
  }
  TeeSink tee(sinks);
  r = engine::run_headless(cfg, sinks.empty() ? nullptr : sinks.size() == 1 ? sinks[0] : &tee);
  if (mcap) mcap->finish(r);
  const json out = result_json(cfg, r);
  std::cout << out.dump(2) << "\n";
  if (!opts.metrics_path.empty()) {
    std::ofstream m(opts.metrics_path);
    if (!m) throw io_error(opts.metrics_path, "write", errno);
    m << out.dump(2) << "\n";
    m.flush();
    if (!m) throw io_error(opts.metrics_path, "write", errno);
  }
  if (r.outcome.status == RunStatus::diverged || r.outcome.status == RunStatus::grounded) {
    std::fprintf(stderr, "octosim: %s\n", outcome_line(r.outcome).c_str());
    return r.outcome.status == RunStatus::diverged ? kExitDiverged : kExitGrounded;
  }
  return kExitOk;
}

int cmd_compare(const CompareOptions& opts) {
  std::vector<std::pair<config::RunConfig, engine::HeadlessResult>> results;
  std::vector<config::RunConfig> configs;
  try {
    const json base = load_document(opts.run);
    for (const auto& c : opts.controllers) {
      json doc = base;
      if (!doc.contains("controller") || !doc["controller"].is_object()) doc["controller"] = json::object();
      doc["controller"]["type"] = c;
      configs.push_back(parse_or_throw(doc));
    }
  } catch (const BadConfig& e) {
    return bad_config(e);
  }
  for (const auto& cfg : configs) results.emplace_back(cfg, engine::run_headless(cfg, nullptr));
  // Exit 3 (or 6) as `run` does, once the comparison is out: every diverged or grounded run named
  // on stderr; a divergence outranks a grounding.
  int code = kExitOk;
  for (std::size_t i = 0; i < results.size(); ++i) {
    const engine::RunOutcome& o = results[i].second.outcome;
    if (o.status != RunStatus::diverged && o.status != RunStatus::grounded) continue;
    std::fprintf(stderr, "octosim: %s %s\n", opts.controllers[i].c_str(), outcome_line(o).c_str());
    if (o.status == RunStatus::diverged)
      code = kExitDiverged;
    else if (code == kExitOk)
      code = kExitGrounded;
  }

  if (opts.json) {
    json out = json::object();
    for (std::size_t i = 0; i < results.size(); ++i)
      out[opts.controllers[i]] = result_json(results[i].first, results[i].second);
    std::cout << out.dump(2) << "\n";
    return code;
  }
  struct Row {
    const char* label;
    double (*get)(const sim::Metrics&);
  };
  static const Row rows[] = {
      {"rmse x [m]", [](const sim::Metrics& m) { return m.rmse[sim::kMx]; }},
      {"rmse y [m]", [](const sim::Metrics& m) { return m.rmse[sim::kMy]; }},
      {"rmse z [m]", [](const sim::Metrics& m) { return m.rmse[sim::kMz]; }},
      {"rmse psi [rad]", [](const sim::Metrics& m) { return m.rmse[sim::kMpsi]; }},
      {"max |e| x, t>=5 s [m]", [](const sim::Metrics& m) { return m.max_abs_error[sim::kMx]; }},
      {"max |e| y, t>=5 s [m]", [](const sim::Metrics& m) { return m.max_abs_error[sim::kMy]; }},
      {"max |e| z, t>=5 s [m]", [](const sim::Metrics& m) { return m.max_abs_error[sim::kMz]; }},
      {"max tilt [rad]", [](const sim::Metrics& m) { return m.max_tilt; }},
      {"min thrust, t>=1 s [N]", [](const sim::Metrics& m) { return m.min_thrust; }},
      {"max thrust, t>=1 s [N]", [](const sim::Metrics& m) { return m.max_thrust; }},
      {"chattering [N/step]", [](const sim::Metrics& m) { return m.chattering; }},
      {"chattering cmd [N/step]", [](const sim::Metrics& m) { return m.chattering_commanded; }},
      {"chattering appl [N/step]", [](const sim::Metrics& m) { return m.chattering_applied; }},
      {"thrust rms hover [N]", [](const sim::Metrics& m) { return m.thrust_rms_from_hover; }},
      {"saturation fraction", [](const sim::Metrics& m) { return m.saturation_fraction; }},
      {"effort [N^2 s]", [](const sim::Metrics& m) { return m.effort; }},
      {"realtime factor [x]", [](const sim::Metrics& m) { return m.realtime_factor; }},
  };
  std::printf("%-24s", ("scenario " + configs.front().scenario).c_str());
  for (const auto& c : opts.controllers) std::printf(" %14s", c.c_str());
  std::printf("\n%-24s", "status");
  for (const auto& [cfg, r] : results) std::printf(" %14s", octosim::to_string(r.outcome.status));
  // The judge's cause of a diverged or grounded flight (true plant); "-" for one that completed.
  std::printf("\n%-24s", "verdict cause");
  for (const auto& [cfg, r] : results) {
    const sim::VerdictCause c = r.metrics.verdict ? r.metrics.verdict->cause : sim::VerdictCause::none;
    std::printf(" %14s", c == sim::VerdictCause::none ? "-" : sim::to_string(c));
  }
  std::printf("\n");
  for (const Row& row : rows) {
    std::printf("%-24s", row.label);
    for (const auto& [cfg, r] : results) {
      const double v = row.get(r.metrics);
      if (std::isnan(v))
        std::printf(" %14s", "-");  // a window the run ended before
      else
        std::printf(" %14.6g", v);
    }
    std::printf("\n");
  }
  for (std::size_t i = 0; i < results.size(); ++i)
    if (!results[i].second.outcome.reason.empty())
      std::printf("%s: %s\n", opts.controllers[i].c_str(), outcome_line(results[i].second.outcome).c_str());
  return code;
}

std::string preset_names() {
  std::string names;
  for (const auto& p : config::preset_list()) {
    if (!names.empty()) names += ", ";
    names += p.name;
  }
  return names;
}

int cmd_scenarios() {
  json out = json::array();
  for (const auto& p : config::preset_list())
    out.push_back({{"name", p.name},
                   {"description", p.description},
                   {"config", config::to_json(*config::preset(p.name))}});
  std::cout << out.dump(2) << "\n";
  return kExitOk;
}

int cmd_labels() {
  std::cout << engine::labels_json().dump(2) << "\n";
  return kExitOk;
}

}  // namespace octosim::app
