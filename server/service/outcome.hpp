#pragma once
/// service: what the API offers (runs, their telemetry, events and streams) over the engine and
/// the store, with no HTTP types. An answer is an Outcome: a value, or a Problem that says what
/// kind of refusal it is (the HTTP layer maps kinds to status codes) and why.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "config/run_config_json.hpp"

namespace octosim::service {

enum class Refusal {
  invalid,      // the request is wrong (a field, a parameter): 400
  not_found,    // no such run: 404
  conflict,     // the run's state forbids it (not live, still live, already finished): 409
  unavailable,  // full or stopping: retry later (retry_after_s): 503
  internal,     // a failure of ours: 500
};

struct Problem {
  Refusal kind = Refusal::internal;
  std::string code;                        // a short stable name: "run-not-found", "queue-full", ...
  std::string detail;                      // for people
  std::vector<config::FieldError> fields;  // which fields or parameters, for `invalid`
  int retry_after_s = 0;                   // for `unavailable`
};

inline Problem run_not_found() {
  return {Refusal::not_found, "run-not-found", "no run with this id", {}, 0};
}

template <class T>
class Outcome {
 public:
  Outcome(T value) : value_(std::move(value)) {}              // NOLINT: implicit, as std::optional's
  Outcome(Problem problem) : problem_(std::move(problem)) {}  // NOLINT
  bool ok() const { return value_.has_value(); }
  T& value() { return *value_; }
  const T& value() const { return *value_; }
  const Problem& problem() const { return problem_; }

 private:
  std::optional<T> value_;
  Problem problem_;
};

}  // namespace octosim::service
