#pragma once
/// The telemetry row of PRODUCT.md: its columns, and where recorded rows go.

#include <array>
#include <string>
#include <vector>

namespace octosim::engine {

/// t, the 12 states, x_d y_d z_d psi_d phi_d theta_d, u1..u6, F1..F8, W1..W3, d1..d3, m Ix Iy Iz.
inline constexpr int kBaseColumns = 43;
/// s_<axis>, Fhat_<axis>, ghat_<axis> for x, y, z, phi, theta, psi.
inline constexpr int kEstimateColumns = 18;
inline constexpr int kMaxColumns = kBaseColumns + kEstimateColumns;

struct TelemetryRow {
  std::array<double, kMaxColumns> v{};
  int size = kBaseColumns;
};

std::vector<std::string> telemetry_columns(bool with_estimates);

class TelemetrySink {
 public:
  virtual ~TelemetrySink() = default;
  /// Called for every recorded row, from the simulation loop: must not block for long.
  virtual void row(const TelemetryRow& r) = 0;
};

/// Appends a row as CSV with round-trip (shortest exact) number formatting.
void append_csv_row(std::string& out, const TelemetryRow& r);
std::string csv_header(bool with_estimates);

}  // namespace octosim::engine
