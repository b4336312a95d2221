#pragma once
/// Second-order IIR sections (biquads) as flight controllers run them on the gyro and the D-term:
/// the analog prototype mapped to discrete time by the bilinear transform with the cutoff
/// prewarped, so the digital filter's −3 dB point (low-pass) or null (notch) falls exactly on
/// the frequency asked for (docs/model.md §11; PX4 math::LowPassFilter2p and math::NotchFilter,
/// Betaflight biquadFilterInitLPF / biquadFilterInitNotch).

namespace octosim::control {

class Biquad {
 public:
  /// The pass-through filter (y = x): what a filter switched off is.
  Biquad() = default;

  /// A second-order low-pass: Butterworth for the default q = 1/√2. cutoff_hz in (0, fs/2).
  /// @throws std::invalid_argument on a cutoff outside (0, Nyquist) or a non-positive q or rate.
  static Biquad lowpass(double cutoff_hz, double sample_hz, double q = 0.70710678118654752);
  /// A second-order notch centred on centre_hz with a −3 dB width of bandwidth_hz (Q = f0 / BW).
  /// @throws std::invalid_argument on a centre outside (0, Nyquist) or a non-positive width.
  static Biquad notch(double centre_hz, double bandwidth_hz, double sample_hz);

  /// Sets the state as if x had been the input for ever, so a filter started on a measurement
  /// does not ring from zero.
  void reset(double x);
  double apply(double x) {
    // Direct form II transposed: two state variables, the best-conditioned of the direct forms.
    const double y = b0_ * x + z1_;
    z1_ = b1_ * x - a1_ * y + z2_;
    z2_ = b2_ * x - a2_ * y;
    return y;
  }

  double b0() const { return b0_; }
  double b1() const { return b1_; }
  double b2() const { return b2_; }
  double a1() const { return a1_; }
  double a2() const { return a2_; }

 private:
  Biquad(double b0, double b1, double b2, double a1, double a2)
      : b0_(b0), b1_(b1), b2_(b2), a1_(a1), a2_(a2) {}
  double b0_ = 1.0, b1_ = 0.0, b2_ = 0.0, a1_ = 0.0, a2_ = 0.0;
  double z1_ = 0.0, z2_ = 0.0;
};

}  // namespace octosim::control
