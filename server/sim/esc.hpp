#pragma once
/// The ESC's update rate (`plant.esc_rate_hz`): the rotors see the allocator's command only at
/// the ESC's ticks t = k / rate, and hold it in between. A tick falls on the plant grid: the
/// command is taken at the first plant step that starts at or after it (so a rate that divides
/// the plant rate, e.g. 400 Hz on 0.5 ms plant steps, is exact).

#include "sim/state.hpp"

namespace octosim::sim {

class Esc {
 public:
  /// rate_hz 0: no hold, every plant step passes the command through.
  explicit Esc(double rate_hz) : rate_(rate_hz) {}

  bool holds() const { return rate_ > 0.0; }

  /// The command the rotors see over the plant step starting at t: `commanded` if a tick has come
  /// since the last one taken (or none was taken yet), the held command otherwise.
  const Thrusts& update(double t, const Thrusts& commanded);

  const Thrusts& held() const { return held_; }

 private:
  double rate_;
  long long tick_ = -1;  // the last tick taken
  Thrusts held_ = Thrusts::Zero();
};

}  // namespace octosim::sim
