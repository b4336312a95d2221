#pragma once
/// A sweep's streamed bodies: its results as CSV (GET /api/sweeps/{id}/results.csv, one row per
/// flight in (case, controller) order, read a thousand flights at a time) and its progress as a
/// server-sent event stream (GET /api/sweeps/{id}/progress: `event: progress` with the progress
/// JSON whenever it changes, a comment every 10 s while nothing does, and `event: end` once the
/// sweep is over). Both are produced on the sweep service's executor, one piece per pull.

#include <chrono>
#include <memory>
#include <string>

#include "http/http_types.hpp"
#include "service/sweep_service.hpp"

namespace octosim::http {

class SweepCsvBody final : public BodySource, public std::enable_shared_from_this<SweepCsvBody> {
 public:
  SweepCsvBody(service::SweepService& sweeps, std::shared_ptr<service::SweepCsvPull> pull)
      : sweeps_(sweeps), pull_(std::move(pull)) {}
  void pull(Piece piece) override;

 private:
  service::SweepService& sweeps_;
  std::shared_ptr<service::SweepCsvPull> pull_;
};

class SweepProgressBody final : public BodySource, public std::enable_shared_from_this<SweepProgressBody> {
 public:
  SweepProgressBody(service::SweepService& sweeps, std::string id, std::chrono::milliseconds interval)
      : sweeps_(sweeps), id_(std::move(id)), interval_(interval) {}
  void pull(Piece piece) override;

 private:
  void look(Piece piece, std::chrono::steady_clock::time_point since);

  service::SweepService& sweeps_;
  std::string id_;
  std::chrono::milliseconds interval_;
  std::string last_;  // the last progress sent
  bool first_ = true;
  bool ended_ = false;
};

}  // namespace octosim::http
