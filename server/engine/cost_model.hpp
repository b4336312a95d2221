#pragma once
/// What a paced run costs the workers: CPU-seconds per simulated second, learned per kind of
/// run from the runs the server flies. A run's chunks are measured whole (stepping, frame
/// encoding and fan-out, the store hand-over), on the worker's thread CPU clock.
///
/// The kind is what drives the cost: the controller type, the estimator, the sensor suite,
/// whether fault detection runs, and dt_control (cost_kind()). Each kind's cost is an
/// exponentially weighted mean of its measurements (weight kAlpha for the newest); before a
/// kind's first measurement it is the prior, given at dt_control = 1 ms and scaled by the
/// control steps per simulated second (1 ms / dt_control).
///
/// Pure bookkeeping, no lock: RunManager calls it under its own mutex.

#include <map>
#include <string>

#include "config/run_config.hpp"

namespace octosim::engine {

/// "controller/estimator/sensors[/fdi] @ dt_control s", e.g. "it2_adaptive/none/ideal @ 0.001 s".
std::string cost_kind(const config::RunConfig& config);

class CostModel {
 public:
  static constexpr double kAlpha = 0.25;  // the newest measurement's weight
  /// A measurement covering less simulated time than this is too noisy to learn from [s].
  static constexpr double kMinSimSeconds = 1.0;

  /// `prior`: CPU-seconds per simulated second at dt_control = 1 ms (> 0).
  /// @throws std::invalid_argument if prior is not positive and finite.
  explicit CostModel(double prior);

  /// CPU-seconds per simulated second of this kind: learned, else the prior.
  double cost(const std::string& kind, double dt_control) const;
  /// A measurement: `cpu_s` CPU-seconds spent for `sim_s` simulated seconds. Ignored when sim_s
  /// is below kMinSimSeconds or the numbers are not finite and positive.
  void observe(const std::string& kind, double cpu_s, double sim_s);

  struct Learned {
    double cost = 0.0;  // CPU-seconds per simulated second
    long long samples = 0;
  };
  const std::map<std::string, Learned>& learned() const { return learned_; }
  double prior() const { return prior_; }

 private:
  double prior_;
  std::map<std::string, Learned> learned_;
};

/// A paced run's claim on the budget [cores]: pace × cost per simulated second, at most one
/// worker (a run advances on one strand, never on two threads at once).
double paced_cost(double pace, double cost_per_sim_second);

}  // namespace octosim::engine
