#pragma once
/// Wind, gusts and torque disturbances as functions of time (MODEL_AND_CONTROL.md §3, §4).

#include <array>
#include <vector>

#include "sim/octorotor_plant.hpp"

namespace octosim::sim {

enum class WindModel { none, paper, constant };
enum class TorqueModel { none, paper };
enum class WindAs { acceleration, force };

struct Gust {
  double t = 0.0;                        // start [s]
  double duration = 1.0;                 // [s], window [t, t + duration)
  std::array<double, 3> accel{0, 0, 0};  // [m/s²], added to ẍ, ÿ, z̈
};

struct DisturbanceConfig {
  WindModel wind = WindModel::none;
  TorqueModel torque = TorqueModel::none;
  WindAs wind_as = WindAs::acceleration;
  std::array<double, 3> wind_accel{0, 0, 0};  // constant wind [m/s² or N]
  double wind_start = 0.0;                    // constant wind blows from this time [s]
  double torque_ratio = 0.1;                  // d_i = ratio × W_i (§4 [choice])
  std::vector<Gust> gusts;
};

/// The paper's wind (88): 0.5 sin(τ/31) + 0.3 sin(τ/7) + 0.08 sin(τ/2) + 0.056 sin(τ/11)
/// with τ = t − 30 on [15, 45) and τ = t − 65 on [65, 85), zero elsewhere.
double paper_wind(double t);

class Disturbances final : public DisturbanceSource {
 public:
  explicit Disturbances(const DisturbanceConfig& config);
  DisturbanceSample at(double t) const override;
  /// A gust added in flight (a live command). Not for the inner loop: it may allocate.
  void add_gust(const Gust& g) { config_.gusts.push_back(g); }

 private:
  DisturbanceConfig config_;
};

}  // namespace octosim::sim
