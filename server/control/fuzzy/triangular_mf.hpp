#pragma once
/// Triangular membership function with optional shoulders, for the hitting FLC of (8)-(13).

namespace octosim::control {

/// μ(x) rises linearly from 0 at `left` to 1 at `peak`, then falls to 0 at `right`.
/// A left shoulder is 1 for every x ≤ peak; a right shoulder is 1 for every x ≥ peak.
class TriangularMf {
 public:
  enum class Shoulder { none, left, right };

  /// @throws std::invalid_argument unless left < peak < right (the side a shoulder replaces
  /// is not used and need not be ordered) and all are finite.
  TriangularMf(double left, double peak, double right, Shoulder shoulder = Shoulder::none);

  double membership(double x) const;

 private:
  double left_, peak_, right_;
  Shoulder shoulder_;
};

}  // namespace octosim::control
