#include "http/sweep_bodies.hpp"

#include "http/run_views.hpp"
#include "http/sweep_views.hpp"

namespace octosim::http {

namespace {
constexpr auto kKeepAlive = std::chrono::seconds(10);  // under the session's 30 s write timeout
}  // namespace

void SweepCsvBody::pull(Piece piece) {
  auto self = shared_from_this();
  sweeps_.pull_csv(pull_, [self, piece = std::move(piece)](service::Outcome<std::string> text, bool last) {
    if (!text.ok()) return piece({}, State::failed);
    piece(std::move(text.value()), last ? State::last : State::more);
  });
}

void SweepProgressBody::pull(Piece piece) {
  if (ended_) return piece({}, State::last);
  if (first_) {
    first_ = false;
    return look(std::move(piece), std::chrono::steady_clock::now());
  }
  auto self = shared_from_this();
  const auto since = std::chrono::steady_clock::now();
  sweeps_.after(interval_,
                [self, piece = std::move(piece), since]() mutable { self->look(std::move(piece), since); });
}

void SweepProgressBody::look(Piece piece, std::chrono::steady_clock::time_point since) {
  auto self = shared_from_this();
  sweeps_.progress(
      id_, [self, piece = std::move(piece), since](service::Outcome<service::SweepProgressView> p) mutable {
        if (!p.ok()) {
          // Deleted while watched: say so and end.
          self->ended_ = true;
          return piece("event: end\ndata: {\"status\":\"deleted\"}\n\n", State::more);
        }
        std::string text = dump_json(sweep_progress_json(p.value()));
        const bool over = is_finished(p.value().status) || p.value().status == RunStatus::interrupted;
        if (text != self->last_ || over) {
          self->last_ = text;
          std::string out = "event: progress\ndata: " + text + "\n\n";
          if (over) {
            out += "event: end\ndata: {\"status\":\"" + std::string(octosim::to_string(p.value().status)) +
                   "\"}\n\n";
            self->ended_ = true;
          }
          return piece(std::move(out), State::more);
        }
        if (std::chrono::steady_clock::now() - since >= kKeepAlive)
          return piece(": waiting\n\n", State::more);
        self->sweeps_.after(self->interval_, [self, piece = std::move(piece), since]() mutable {
          self->look(std::move(piece), since);
        });
      });
}

}  // namespace octosim::http
