#pragma once
/// Reference trajectories: position, velocity and acceleration of x, y, z, ψ at any t
/// (docs/model.md §4). Every type is C² (quintic blends, smooth envelopes), so the
/// controllers' ÿ_d exists everywhere.

#include <array>
#include <optional>
#include <vector>

namespace octosim::sim {

enum class ReferenceType { steps, hover, helix, figure8, waypoints };
/// The four tracked channels, in the order of every array here.
enum RefAxis : int { kRefX = 0, kRefY, kRefZ, kRefPsi, kRefAxes };

struct ReferenceStep {
  double t = 0.0;         // start of the blend [s]
  int axis = kRefZ;       // RefAxis
  double to = 0.0;        // value reached [m or rad]
  double duration = 8.0;  // quintic blend [s]
};

struct Waypoint {
  double t = 0.0;  // arrival time [s]
  std::array<double, kRefAxes> pos{0, 0, 0, 0};
};

/// Every type's parameters; only those of `type` are read (and shown in the normalised config).
struct ReferenceConfig {
  ReferenceType type = ReferenceType::steps;
  // steps: the paper's reference (§4 [choice])
  std::vector<ReferenceStep> steps = {
      {0.0, kRefZ, 2.0, 8.0}, {10.0, kRefX, 2.0, 8.0}, {20.0, kRefY, 2.0, 8.0}, {30.0, kRefPsi, 0.3, 8.0}};
  // hover: blend from the initial position to `target` over `climb` seconds from `t_start`
  std::array<double, kRefAxes> target{0, 0, 1.5, 0};
  double t_start = 0.0;  // [s]
  double climb = 4.0;    // [s]
  // helix and figure8: a periodic path faded in by a quintic envelope over `ramp` seconds
  double radius = 1.0;       // helix radius; figure8 x amplitude [m]
  double width = 0.5;        // figure8 y amplitude [m]
  double omega = 0.5;        // angular rate of the path [rad/s]
  double altitude = 1.5;     // [m]
  double climb_rate = 0.05;  // helix vertical speed [m/s]
  double ramp = 4.0;         // [s]
  // waypoints: rest-to-rest quintic segments, arriving at each waypoint at its time
  std::vector<Waypoint> waypoints = {
      {8.0, {0, 0, 1.5, 0}}, {16.0, {1.5, 0, 1.5, 0}}, {24.0, {1.5, 1.5, 2.0, 0.5}}, {32.0, {0, 0, 1.5, 0}}};
};

struct ReferenceSample {
  std::array<double, kRefAxes> pos{}, vel{}, acc{};
};

/// The last blend of a channel, for the settling time and overshoot metrics.
struct StepInfo {
  double t_start, t_end, from, to;
};

/// Quintic rest-to-rest blend s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ over [t0, t0 + T]: value, rate, accel.
struct Blend {
  double s, ds, dds;
};
Blend quintic_blend(double t, double t0, double duration);

class Reference {
 public:
  /// `start` is the initial x, y, z, ψ of the vehicle.
  Reference(const ReferenceConfig& config, const std::array<double, kRefAxes>& start);

  ReferenceSample at(double t) const;

  /// The last step of a channel, when the reference type has steps.
  std::optional<StepInfo> last_step(int axis) const;

  /// A live setpoint: from t0, blend from where the reference then is to `target` over `blend` s.
  /// Not for the inner loop (it copies the current sample).
  void move_to(double t0, const std::array<double, kRefAxes>& target, double blend);

 private:
  ReferenceSample base(double t) const;

  ReferenceConfig config_;
  std::array<double, kRefAxes> start_;
  struct Override {
    double t0, duration;
    ReferenceSample from;  // the reference at t0 (its motion is faded out by the blend)
    std::array<double, kRefAxes> to;
  };
  std::optional<Override> override_;
};

}  // namespace octosim::sim
